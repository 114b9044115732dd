#!/usr/bin/env python3
"""Accuracy of a few SSAO configurations at several scenes and radii: one table.

For each point ``SCENE:R`` (``cornell:0.5``) it bakes (or reads from the
cache) the ray-traced reference, scores the screen-space limit at every
constant thickness of ``--thickness`` and keeps the best (what issue 13
measures a technique's gap against), then scores each configuration
(``CHAIN[:NAME=VALUE...]`` as in tools/ao_gap_bench.py) and prints a
markdown table: per point the limit, and each configuration's PSNR with its
gap to the limit in brackets. No timing: PSNR does not depend on the load,
so a table from one tree and one from another compare as they stand
(tools/ao_gap_bench.py times frames side by side).

    .venv/bin/python tools/ao_gap_points.py \\
        --points cornell:0.5,cornell:1,cornell:2,nave:0.5,nave:1,nave:2 \\
        GTAO/EdgeAwareFilter VisibilityBitmaskBackFaces/EdgeAwareFilter \\
        [--size 400x300] [--rays 256] [--thickness 1,0.5,0.25] [--json FILE]
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def parse_points(text: str) -> list[tuple[str, float]]:
    """``cornell:0.5,nave:1`` -> [("cornell", 0.5), ("nave", 1.0)]."""
    from compositor.errors import UsageError

    out: list[tuple[str, float]] = []
    for item in text.split(","):
        item = item.strip()
        if not item:
            continue
        scene, colon, radius = item.partition(":")
        try:
            r = float(radius)
        except ValueError:
            r = float("nan")
        if not colon or not scene or not (r > 0.0 and np.isfinite(r)):
            raise UsageError(f"--points: '{item}' is not SCENE:RADIUS with a radius > 0")
        out.append((scene, r))
    if not out:
        raise UsageError("--points names no point")
    return out


def main(argv: list[str] | None = None) -> int:
    from compositor import Resources
    from compositor.argtypes import parse_size
    from compositor.errors import CompositorError, UsageError
    from compositor.eval.limit import LIMIT_CHAIN, parse_thicknesses, thickness_label
    from compositor.eval.reference import bake_reference
    from compositor.scene.presets import load_sample
    from tools.ao_gap_bench import parse_config

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="+", metavar="CHAIN[:NAME=VALUE...]")
    ap.add_argument("--points", default="cornell:0.5,cornell:1,cornell:2,nave:0.5,nave:1,nave:2")
    ap.add_argument("--size", default="400x300")
    ap.add_argument("--rays", type=int, default=256)
    ap.add_argument("--thickness", default="1,0.5,0.25",
                    help="the limit's constant thicknesses, fractions of r; the best is kept")
    ap.add_argument("--json", metavar="FILE", help="also write the scores as JSON")
    args = ap.parse_args(argv)
    try:
        size = parse_size(args.size)
        points = parse_points(args.points)
        thicknesses = [t for t in parse_thicknesses(args.thickness) if t > 0.0]
        if not thicknesses:
            raise UsageError("--thickness: the limit needs a finite thickness")
        configs = [parse_config(c) for c in args.configs]
        rows: list[dict] = []
        with Resources.from_cfg() as res:
            for scene_name, r in points:
                scene = load_sample(scene_name)
                ref = bake_reference(scene, size, r, args.rays).ao
                mask = np.isfinite(ref)

                def score(chain: str, params: dict[str, float]) -> float:
                    with res.compile(chain, size, timing="off") as g:
                        g.set_param("cSampleInScreenspace", 0.0)
                        g.set_param("cSampleLengthWorldSpace", r)
                        for k, v in params.items():
                            g.set_param(k, v)
                        img = g.render(scene).image[..., 0]
                    return float(-20.0 * np.log10(np.sqrt(np.mean((img[mask] - ref[mask]) ** 2))))

                limits = {t: score(LIMIT_CHAIN, {"cMarchThickness": t}) for t in thicknesses}
                best = max(limits, key=limits.__getitem__)
                rows.append({"scene": scene_name, "radius": r, "limit": limits[best],
                             "limit_thickness": best,
                             "scores": [score(c, p) for c, p in configs]})
    except CompositorError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"{size[0]}x{size[1]}, {args.rays} rays; PSNR dB against the reference, in brackets "
          f"the gap to the best constant-thickness limit")
    print("| scene, r | limit (t) | " + " | ".join(args.configs) + " |")
    print("|---|---:|" + "---:|" * len(configs))
    for row in rows:
        cells = [f"{s:.2f} ({s - row['limit']:+.2f})" for s in row["scores"]]
        print(f"| {row['scene']}, {row['radius']:g} | {row['limit']:.2f} "
              f"({thickness_label(row['limit_thickness'])[4:]}) | " + " | ".join(cells) + " |")
    if args.json:
        Path(args.json).write_text(json.dumps({"configs": args.configs, "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
