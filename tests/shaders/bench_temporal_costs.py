"""What SSAO/Post/Temporal costs a frame, and what a change to it bought.

    LP_NUM_THREADS=0 .venv/bin/python tests/shaders/bench_temporal_costs.py \\
        [--before REV] [--sample cornell] [--size 400x300] [--frames 21]

Renders, interleaved round by round (each round every graph one frame, so the
machine's load hits them alike), GTAO 1 x 8 on the shared sequence with its
spatio-temporal noise into NoFilter with and without SSAO/Post/Temporal
between them: the difference is the temporal passes' cost (the accumulation,
its background mask and its two copies). With ``--before REV`` the temporal
chain of that revision's scripts and shaders (read with git show, as
tests/ssao/compare_revisions.py does) renders beside this tree's. Prints
medians of the frames' process CPU time (with ``LP_NUM_THREADS=0`` llvmpipe
rasterises on the calling thread: the frame's work, which other processes'
load moves less than a wall clock) and the wall clock. A figure script, not
a test.

With ``--chains 'A;B;...'`` it times those chains instead, as declared (no
parameters set), each at this tree and at ``--before``, all interleaved, and
prints each one's CPU time against the first (a baseline such as
HemisphereMC/CrossBilateralFilter's chain) at both revisions; with
``--copying`` beside the same chains compiled with their history copies run
(``COMPOSITOR_COPY_ELISION=0``) instead: what copy elision alone buys.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests" / "ssao"))

PLAIN = "SSAO/GBuffer,SSAO/GTAO,SSAO/Post/NoFilter"
TEMPORAL = "SSAO/GBuffer,SSAO/GTAO,SSAO/Post/Temporal,SSAO/Post/NoFilter"
PARAMS = {"cSequence": 1.0, "cTemporalNoise": 1.0, "cSliceCount": 1.0,
          "cSampleInScreenspace": 0.0, "cSampleLengthWorldSpace": 1.0}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", metavar="REV")
    ap.add_argument("--sample", default="cornell")
    ap.add_argument("--size", default="400x300")
    ap.add_argument("--frames", type=int, default=21)
    ap.add_argument("--chains", default="", metavar="CHAIN;CHAIN",
                    help="whole chains (';'-separated) rendered as they are declared, "
                         "this tree's and --before's side by side, each frame against the "
                         "first's (the issue's declared temporal chains, a baseline first)")
    ap.add_argument("--copying", action="store_true",
                    help="with --chains: each chain also compiled with its history copies "
                         "run (COMPOSITOR_COPY_ELISION=0) beside the elided one, instead of "
                         "--before's")
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))

    from compositor.api import Resources
    from compositor.bench.output import load_average
    from compositor.scene.presets import load_sample
    from compare_revisions import export_revision

    scene = load_sample(args.sample)
    with tempfile.TemporaryDirectory() as tmp:
        new = Resources.from_cfg()
        sources = [("GTAO 1x8 + NoFilter", new, PLAIN), ("+ Temporal", new, TEMPORAL)]
        old = None
        if args.before:
            export_revision(args.before, Path(tmp))
            old = Resources.from_cfg(Path(tmp) / "resources.cfg", context=new.context)
            sources.append((f"+ Temporal at {args.before}", old, TEMPORAL))
        declared = [c for c in args.chains.split(";") if c]
        if declared:
            sources = [(c, new, c) for c in declared]
            if args.copying:
                sources += [(f"{c} copying", new, c) for c in declared]
            elif old is not None:
                sources += [(f"{c} at {args.before}", old, c) for c in declared]
        graphs = []
        for label, res, chain in sources:
            copying = declared and args.copying and label.endswith(" copying")
            os.environ["COMPOSITOR_COPY_ELISION"] = "0" if copying else "1"
            g = res.compile(chain, (w, h), timing="off", output_format="PF_BYTE_RGBA")
            if not declared:
                for k, v in PARAMS.items():
                    g.set_param(k, v)
            graphs.append(g)
        cpu: list[list[float]] = [[] for _ in graphs]
        wall: list[list[float]] = [[] for _ in graphs]
        load0 = load_average()
        for rep in range(args.frames + 2):
            order = list(enumerate(graphs))
            if rep % 2:
                order.reverse()
            for i, g in order:
                t0 = time.process_time()
                ms = g.render(scene).frame_ms
                if rep >= 2:
                    cpu[i].append((time.process_time() - t0) * 1e3)
                    wall[i].append(ms)
        for g in graphs:
            g.release()
        if old is not None:
            old.release()
        new.release()
    med_cpu = [statistics.median(c) for c in cpu]
    med_wall = [statistics.median(c) for c in wall]
    print(f"{args.sample}, {w}x{h}, medians of {args.frames} interleaved rounds; load average "
          f"{load0:.1f} -> {load_average():.1f}")
    print(f"{'chain':40s} {'cpu ms':>8s} {'wall ms':>8s} {'cpu - #1':>9s}")
    for (label, _, _), c, m in zip(sources, med_cpu, med_wall):
        print(f"{label:40s} {c:8.2f} {m:8.2f} {c - med_cpu[0]:9.2f}")
    if declared:
        n = len(declared)
        for i, c in enumerate(declared):
            line = f"{c}: {med_cpu[i] / med_cpu[0]:.2f}x the first (CPU)"
            if old is not None or args.copying:
                what = "copying" if args.copying else f"at {args.before}"
                line += (f"; {what} {med_cpu[n + i] / med_cpu[n]:.2f}x; now / {what} "
                         f"{med_cpu[i] / med_cpu[n + i]:.2f}")
            print(line)
        return 0
    if args.before:
        print(f"temporal passes now / at {args.before}: "
              f"{(med_cpu[1] - med_cpu[0]) / (med_cpu[2] - med_cpu[0]):.2f} (CPU)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
