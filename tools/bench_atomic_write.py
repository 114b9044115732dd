"""Benchmark: what writing an output whole or not at all costs.

Writes one float32 image as ``.npy`` in place (``np.save`` to the path) and
through :func:`compositor.cachedir.atomic_write` with ``output=True`` (a
temporary file in the same folder, fsync, rename), alternating, and prints
the medians and their ratio.

    .venv/bin/python tools/bench_atomic_write.py [--size 800x600] [--runs 15] [--dir DIR]
"""
from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

from compositor.argtypes import parse_size
from compositor.bench.clock import elapsed_ms
from compositor.bench.runs import interleave, median
from compositor.cachedir import atomic_write


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", default="800x600", help="image size WxH (RGBA float32)")
    p.add_argument("--runs", type=int, default=15)
    p.add_argument("--dir", type=Path, default=None,
                   help="folder to write in (default: a temporary one)")
    args = p.parse_args(argv)
    w, h = parse_size(args.size)
    img = np.random.default_rng(0).random((h, w, 4)).astype(np.float32)
    with tempfile.TemporaryDirectory() as tmp:
        folder = args.dir or Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)
        times = interleave({
            "plain": lambda: elapsed_ms(lambda: np.save(folder / "in_place.npy", img)),
            "atomic": lambda: elapsed_ms(lambda: atomic_write(
                folder / "atomic.npy", lambda f: np.save(f, img), output=True))},
            args.runs, alternate=False)
    a, b = median(times["plain"]), median(times["atomic"])
    print(f"{w}x{h} RGBA float32 .npy ({img.nbytes / 1e6:.1f} MB), medians of {args.runs} "
          f"runs, alternating: in place {a:.1f} ms, atomic (fsync + rename) "
          f"{b:.1f} ms, ratio {b / a:.2f}")


if __name__ == "__main__":
    main()
