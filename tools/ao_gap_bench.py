#!/usr/bin/env python3
"""Accuracy and whole-frame speed of a few SSAO configurations, side by side.

Each configuration is a chain with parameters, ``CHAIN[:NAME=VALUE...]``
(``GTAO/EdgeAwareFilter:cSequence=1:cStepsPerSide=16``; a name with one or
two parts is a technique/filter of the sample, ``HalfResFiltered/GTAO/NoFilter``
a variant, anything with a comma a full chain). For each it prints its PSNR
against the ray-traced reference and its gap to the screen-space limit
(constant thickness, default t = r) at the given radius, and the median of
its whole frame (scene included, finished, wall clock) over interleaved
rounds (compositor.bench.runs): every configuration renders one frame per
round, forward then backward, so the machine's load hits them alike and the ratios to the first
configuration hold where absolute times do not. ``evaluate --sweep`` times
passes in its own round-robin, but over dozens of chains a loaded machine
drifts between the first and the last; this compares the few that matter.

    .venv/bin/python tools/ao_gap_bench.py --sample cornell --radius 1 \\
        HemisphereMC/NoFilter GTAO/EdgeAwareFilter GTAO/EdgeAwareFilter:cSequence=1 \\
        [--frames 15] [--size 400x300] [--rays 256] [--thickness 1] [--baselines 2] [--cpu]

``--baselines N`` prints each frame's ratio to each of the first N
configurations (HemisphereMC/NoFilter and HemisphereMC/CrossBilateralFilter,
say: the strict and the sample's default reading of "HemisphereMC's
default"). ``--cpu`` adds the frames' process CPU time (all threads): run
with ``LP_NUM_THREADS=0`` and llvmpipe rasterises on the calling thread, so
the figure is the frame's work, which other processes' load moves far less
than a wall clock on a shared machine (it is not the latency a window sees
on an idle one; the wall clock is printed beside it).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def chain_of(name: str) -> str:
    """``GTAO/EdgeAwareFilter`` -> ``SSAO/GTAO/EdgeAwareFilter``; a variant
    ``HalfResFiltered/GTAO/NoFilter`` -> its three-compositor chain."""
    if "," in name or name.startswith("SSAO/"):
        return name
    parts = name.split("/")
    if len(parts) == 3:
        return f"SSAO/GBuffer,SSAO/{parts[0]}/{parts[1]},SSAO/Post/{parts[2]}"
    return "SSAO/" + name


def parse_config(text: str) -> tuple[str, dict[str, float]]:
    """``CHAIN:NAME=VALUE:...`` -> (chain, {name: value})."""
    from compositor.errors import UsageError

    chain, *rest = text.split(":")
    params: dict[str, float] = {}
    for item in rest:
        name, eq, value = item.partition("=")
        try:
            params[name] = float(value)
        except ValueError:
            raise UsageError(f"'{text}': '{item}' is not NAME=VALUE with a number") from None
        if not eq or not name:
            raise UsageError(f"'{text}': '{item}' is not NAME=VALUE")
    return chain_of(chain), params


def main(argv: list[str] | None = None) -> int:
    from compositor import Resources
    from compositor.argtypes import parse_size
    from compositor.bench.output import load_average
    from compositor.bench.runs import interleave, medians
    from compositor.errors import CompositorError
    from compositor.eval.limit import LIMIT_CHAIN
    from compositor.eval.reference import bake_reference
    from compositor.scene.presets import load_sample

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="+", metavar="CHAIN[:NAME=VALUE...]")
    ap.add_argument("--sample", default="cornell")
    ap.add_argument("--radius", type=float, default=1.0)
    ap.add_argument("--size", default="400x300")
    ap.add_argument("--rays", type=int, default=256)
    ap.add_argument("--thickness", type=float, default=1.0, help="the limit's, of r")
    ap.add_argument("--frames", type=int, default=15)
    ap.add_argument("--baselines", type=int, default=1, metavar="N",
                    help="ratios to each of the first N configurations")
    ap.add_argument("--cpu", action="store_true",
                    help="also time frames as process CPU time (with LP_NUM_THREADS=0)")
    args = ap.parse_args(argv)
    try:
        size = parse_size(args.size)
        configs = [parse_config(c) for c in args.configs]
        scene = load_sample(args.sample)
        ref = bake_reference(scene, size, args.radius, args.rays).ao
        mask = np.isfinite(ref)

        def psnr(img: np.ndarray) -> float:
            return float(-20.0 * np.log10(np.sqrt(np.mean((img[mask] - ref[mask]) ** 2))))

        load0 = load_average()
        with Resources.from_cfg() as res:
            def compile_(chain: str, params: dict[str, float], output: str | None) -> object:
                kw = {"output_format": output} if output else {}
                g = res.compile(chain, size, timing="off", **kw)
                g.set_param("cSampleInScreenspace", 0.0)
                g.set_param("cSampleLengthWorldSpace", args.radius)
                for k, v in params.items():
                    g.set_param(k, v)
                return g

            limit_graph = compile_(LIMIT_CHAIN, {"cMarchThickness": args.thickness}, None)
            limit = psnr(limit_graph.render(scene).image[..., 0])
            limit_graph.release()
            scores = []
            for chain, params in configs:
                g = compile_(chain, params, None)
                scores.append(psnr(g.render(scene).image[..., 0]))
                g.release()
            # timed as a window's frame: 8-bit output
            graphs = [compile_(chain, params, "PF_BYTE_RGBA") for chain, params in configs]
            try:
                # two warm-up rounds: compile variants, first draws
                cpu: dict[int, list[float]] = {i: [] for i in range(len(graphs))}

                def frame(i: int, g: object) -> float:
                    t0 = time.process_time()
                    ms = g.render(scene).frame_ms
                    cpu[i].append((time.process_time() - t0) * 1e3)
                    return ms

                times = interleave({i: (lambda i=i, g=g: frame(i, g))
                                    for i, g in enumerate(graphs)}, args.frames, warmup=2)
            finally:
                for g in graphs:
                    g.release()
    except CompositorError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    med = list(medians(times).values())
    # the interleaved rounds' warm-up frames are in cpu's lists too: drop them
    cpu_med = [float(np.median(v[-args.frames:])) for v in cpu.values()]
    nb = max(1, min(args.baselines, len(med)))
    print(f"{args.sample}, r = {args.radius:g}, {size[0]}x{size[1]}, {args.rays} rays; "
          f"limit (t = {args.thickness:g}r) {limit:.2f} dB; frames: medians of {args.frames} "
          f"interleaved rounds; load average {load0:.1f} -> {load_average():.1f}")
    head = f"{'configuration':64s} {'PSNR':>6s} {'gap':>6s} {'frame ms':>9s}"
    head += "".join(f" {'/ #' + str(b + 1):>6s}" for b in range(nb))
    if args.cpu:
        head += f" {'cpu ms':>8s}" + "".join(f" {'/ #' + str(b + 1):>6s}" for b in range(nb))
    print(head)
    for text, s, m, c in zip(args.configs, scores, med, cpu_med):
        line = f"{text:64s} {s:6.2f} {s - limit:+6.2f} {m:9.2f}"
        line += "".join(f" {m / med[b]:6.2f}" for b in range(nb))
        if args.cpu:
            line += f" {c:8.2f}" + "".join(f" {c / cpu_med[b]:6.2f}" for b in range(nb))
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
