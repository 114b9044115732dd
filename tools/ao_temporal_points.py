#!/usr/bin/env python3
"""Accuracy of temporal SSAO after N frames, at several scenes and radii.

tools/ao_gap_points.py scores one frame; a temporal chain
(``SSAO/Post/Temporal`` with GTAO's ``cTemporalNoise 1``) is scored after
each N of ``--frames`` (1, 4, 8, 16, 32) of a still camera, in the same way:
PSNR in dB against the ray-traced reference and the gap to the best
constant-thickness screen-space limit (compositor.eval.limit). A
configuration is ``CHAIN[:NAME=VALUE...]`` as in tools/ao_gap_bench.py; one
without SSAO/Post/Temporal is scored on its first frame only (its picture
does not change).

    .venv/bin/python tools/ao_temporal_points.py \\
        --points cornell:0.5,cornell:1,cornell:2,nave:0.5,nave:1,nave:2 \\
        [--frames 1,4,8,16,32] [--size 400x300] [--rays 256] [CONFIGS...] [--json FILE]

With no configurations: GTAO 2x8 R2 + EdgeAwareFilter (one frame, today's
best at its cost) and GTAO 1x8 and 2x8 R2 + Temporal + EdgeAwareFilter.

``--orbit DEGREES:FRAMES`` instead renders a slow orbit at the first point:
the camera turns about the scene's target by DEGREES per frame, and every
frame of every configuration is scored against that frame's own reference
(baked with ``--orbit-rays`` rays, cached): what motion costs the history.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

TEMPORAL_EAF = "SSAO/GBuffer,SSAO/GTAO,SSAO/Post/Temporal,SSAO/Post/EdgeAwareFilter"
DEFAULT_CONFIGS = [
    "GTAO/EdgeAwareFilter:cSequence=1",
    f"{TEMPORAL_EAF}:cSequence=1:cTemporalNoise=1:cSliceCount=1",
    f"{TEMPORAL_EAF}:cSequence=1:cTemporalNoise=1",
]


def is_temporal(chain: str) -> bool:
    """A chain with a temporal pass: SSAO/Post/Temporal (or a variant of it,
    SSAO/Post/Temporal/RatioOfSums) in its list, or a declared chain named
    for one (SSAO/GTAO/Temporal/EdgeAwareFilter/RatioOfSums)."""
    return any("Temporal" in c.split("/") for c in chain.split(","))


def parse_frames(text: str) -> list[int]:
    from compositor.errors import UsageError

    try:
        frames = sorted({int(x) for x in text.split(",") if x.strip()})
    except ValueError:
        raise UsageError(f"--frames: '{text}' is not a list of frame counts") from None
    if not frames or frames[0] < 1:
        raise UsageError(f"--frames: '{text}' needs counts >= 1")
    return frames


def parse_orbit(text: str) -> tuple[float, int]:
    from compositor.errors import UsageError

    deg, colon, count = text.partition(":")
    try:
        d, n = float(deg), int(count)
    except ValueError:
        d, n = float("nan"), 0
    if not colon or not math.isfinite(d) or n < 1:
        raise UsageError(f"--orbit: '{text}' is not DEGREES:FRAMES (e.g. 0.5:32)")
    return d, n


def orbit_camera(camera, degrees: float):
    """``camera`` turned by ``degrees`` about the vertical axis through its target."""
    a = math.radians(degrees)
    rel = np.subtract(camera.position, camera.target)
    rot = np.array([[math.cos(a), 0.0, math.sin(a)], [0.0, 1.0, 0.0],
                    [-math.sin(a), 0.0, math.cos(a)]])
    return camera.with_(position=tuple(np.add(camera.target, rot @ rel)))


def main(argv: list[str] | None = None) -> int:
    from compositor import Resources
    from compositor.argtypes import parse_size
    from compositor.errors import CompositorError, UsageError
    from compositor.eval.limit import LIMIT_CHAIN, parse_thicknesses, thickness_label
    from compositor.eval.reference import bake_reference
    from compositor.scene.presets import load_sample
    from tools.ao_gap_bench import parse_config
    from tools.ao_gap_points import parse_points

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="*", metavar="CHAIN[:NAME=VALUE...]")
    ap.add_argument("--points", default="cornell:0.5,cornell:1,cornell:2,nave:0.5,nave:1,nave:2")
    ap.add_argument("--frames", default="1,4,8,16,32")
    ap.add_argument("--size", default="400x300")
    ap.add_argument("--rays", type=int, default=256)
    ap.add_argument("--thickness", default="1,0.5,0.25",
                    help="the limit's constant thicknesses, fractions of r; the best is kept")
    ap.add_argument("--orbit", metavar="DEGREES:FRAMES",
                    help="score a slow orbit at the first point, frame by frame")
    ap.add_argument("--orbit-rays", type=int, default=64)
    ap.add_argument("--json", metavar="FILE", help="also write the scores as JSON")
    args = ap.parse_args(argv)
    texts = args.configs or DEFAULT_CONFIGS
    try:
        size = parse_size(args.size)
        points = parse_points(args.points)
        frames = parse_frames(args.frames)
        thicknesses = [t for t in parse_thicknesses(args.thickness) if t > 0.0]
        if not thicknesses:
            raise UsageError("--thickness: the limit needs a finite thickness")
        configs = [parse_config(c) for c in texts]
        orbit = parse_orbit(args.orbit) if args.orbit else None
        with Resources.from_cfg() as res:
            def compile_(chain: str, params: dict[str, float], r: float):
                g = res.compile(chain, size, timing="off")
                g.set_param("cSampleInScreenspace", 0.0)
                g.set_param("cSampleLengthWorldSpace", r)
                for k, v in params.items():
                    g.set_param(k, v)
                return g

            def psnr(img: np.ndarray, ref: np.ndarray) -> float:
                mask = np.isfinite(ref)
                err = np.sqrt(np.mean((img[mask] - ref[mask]) ** 2))
                return float(-20.0 * np.log10(max(err, 1e-12)))

            if orbit is not None:
                return _orbit(args, texts, configs, points[0], orbit, size, compile_, psnr,
                              load_sample, bake_reference)
            rows: list[dict] = []
            for scene_name, r in points:
                scene = load_sample(scene_name)
                ref = bake_reference(scene, size, r, args.rays).ao
                limits = {}
                for t in thicknesses:
                    with compile_(LIMIT_CHAIN, {"cMarchThickness": t}, r) as g:
                        limits[t] = psnr(g.render(scene).image[..., 0], ref)
                best = max(limits, key=limits.__getitem__)
                scores: list[dict[int, float]] = []
                for chain, params in configs:
                    got: dict[int, float] = {}
                    with compile_(chain, params, r) as g:
                        last = frames[-1] if is_temporal(chain) else 1
                        for n in range(1, last + 1):
                            frame = g.render(scene)
                            if n in frames:
                                got[n] = psnr(frame.image[..., 0], ref)
                    scores.append(got)
                rows.append({"scene": scene_name, "radius": r, "limit": limits[best],
                             "limit_thickness": best, "scores": scores})
                print(f"  {scene_name}:{r:g} done", file=sys.stderr, flush=True)
    except CompositorError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"{size[0]}x{size[1]}, {args.rays} rays, still camera; PSNR dB against the "
          f"reference after N frames, in brackets the gap to the best constant-thickness limit")
    for text, (chain, _) in zip(texts, configs):
        ns = frames if is_temporal(chain) else [1]
        print(f"\n{text}")
        print("| scene, r | limit (t) | " + " | ".join(f"N = {n}" for n in ns) + " |")
        print("|---|---:|" + "---:|" * len(ns))
        i = texts.index(text)
        for row in rows:
            cells = [f"{row['scores'][i][n]:.2f} ({row['scores'][i][n] - row['limit']:+.2f})"
                     for n in ns]
            print(f"| {row['scene']}, {row['radius']:g} | {row['limit']:.2f} "
                  f"({thickness_label(row['limit_thickness'])[4:]}) | " + " | ".join(cells) + " |")
    if args.json:
        Path(args.json).write_text(json.dumps(
            {"configs": texts, "frames": frames,
             "rows": [{**row, "scores": [{str(n): v for n, v in s.items()} for s in row["scores"]]}
                      for row in rows]}, indent=1))
    return 0


def _orbit(args, texts, configs, point, orbit, size, compile_, psnr, load_sample,
           bake_reference) -> int:
    scene_name, r = point
    deg, count = orbit
    scene = load_sample(scene_name)
    cams = [orbit_camera(scene.camera, deg * k) for k in range(count)]
    refs = [bake_reference(scene, size, r, args.orbit_rays, camera=c).ao for c in cams]
    print(f"  {count} references baked", file=sys.stderr, flush=True)
    per: list[list[float]] = []
    for chain, params in configs:
        with compile_(chain, params, r) as g:
            per.append([psnr(g.render(scene, c).image[..., 0], ref) for c, ref in zip(cams, refs)])
    print(f"{scene_name}, r = {r:g}, {size[0]}x{size[1]}; orbit of {deg:g} degrees a frame "
          f"about the target, {count} frames; PSNR dB against each frame's own reference "
          f"({args.orbit_rays} rays)")
    print("| frame | " + " | ".join(texts) + " |")
    print("|---:|" + "---:|" * len(texts))
    for k in range(count):
        print(f"| {k + 1} | " + " | ".join(f"{p[k]:.2f}" for p in per) + " |")
    tail = max(1, count // 2)
    print("| mean of the last half | " + " | ".join(f"{np.mean(p[-tail:]):.2f}" for p in per)
          + " |")
    if args.json:
        Path(args.json).write_text(json.dumps({"configs": texts, "orbit": [deg, count],
                                               "point": [scene_name, r], "psnr": per}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
