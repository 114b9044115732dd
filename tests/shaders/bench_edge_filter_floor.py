"""What the edge-aware filter's fetch floor costs as its shader reads the
window (36 gathers of 9 quads, compositor/ssao/fetches.py) against the 78
fetches the floor made before the filter gathered (the same texels one by
one), on llvmpipe, side by side.

    .venv/bin/python tests/shaders/bench_edge_filter_floor.py [--size 400x300] [--repeat 15]

Both floors run through compositor.ssao.floor.FloorBench on the same random
G-buffer and occlusion images; the rounds alternate the two, so that a
change in the machine's load hits them alike; medians of fenced wall-clock
times. Also the /AnySize form's floor (25 + 25 fetches, 9 gathers). Not a
test: nothing here asserts a speed.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from compositor.bench.runs import median  # noqa: E402
from compositor.gl.context import shared_context  # noqa: E402
from compositor.ssao.fetches import Fetch, PassFetches, edge_filter_reads  # noqa: E402
from compositor.ssao.floor import FloorBench  # noqa: E402

#: The declaration before the filter gathered: each tap fetched.
FETCHED = [Fetch("normal", 1), Fetch("depth", 1), Fetch("occlusion", 1),
           Fetch("depth", 25, "box", 2.0), Fetch("occlusion", 25, "box", 2.0),
           Fetch("normal", 25, "box", 2.0)]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="400x300")
    ap.add_argument("--repeat", type=int, default=15)
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))
    rng = np.random.default_rng(0)
    # the G-buffer normal as `compositor bench` reads it back: two channels
    images = {"normal": rng.random((h, w, 2), dtype=np.float32),
              "depth": (1.0 + 10.0 * rng.random((h, w))).astype(np.float32),
              "occlusion": rng.random((h, w), dtype=np.float32)}
    forms = {"gathers (now)": edge_filter_reads(),
             "fetches (before)": FETCHED,
             "AnySize": edge_filter_reads(any_size=True)}
    ctx = shared_context()
    with FloorBench(ctx, (w, h), images) as bench:
        floors = {name: bench.floor(PassFetches("SSAO/Post/EdgeAwareFilter", f, None))
                  for name, f in forms.items()}
        for fp in floors.values():
            fp.time_ms()                               # warm-up: compile
        times: dict[str, list[float]] = {n: [] for n in floors}
        for k in range(args.repeat):
            order = list(floors) if k % 2 == 0 else list(reversed(floors))
            for name in order:
                times[name].append(floors[name].time_ms())
        bench.ctx_home()
    base = median(times["fetches (before)"])
    print(f"{w}x{h}, {args.repeat} rounds, medians (fenced wall clock):")
    for name, f in forms.items():
        pf = PassFetches("", f)
        ms = median(times[name])
        print(f"  {name:<18} {pf.total:>3} reads {pf.texels:>4} texels  {ms:7.3f} ms  "
              f"{ms / base:5.2f}x the fetched floor")
    return 0


if __name__ == "__main__":
    sys.exit(main())
