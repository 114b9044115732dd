"""Benchmark of the script compiler on a folder of scripts (default: OGRE's
sample corpus in ../shared/ogre-scripts).

    python -m tools.bench_parse [FOLDER] [--runs N]

Prints the number of files, lines and bytes, then the median (and min/max)
seconds over N runs of compiling the whole folder as one resource group:

- cold: ``load_group(group, cache=False)``: every script lexed, parsed,
  compiled and translated, in a process where the compiler is already
  imported (the grammar is loaded once, from lark's cache);
- warm: ``load_group(group)`` with every script in the on-disk cache (a
  fresh temporary cache directory, filled by one load first);
- one changed: warm, after one script's content changed (that script and
  the scripts importing it are recompiled, nothing else);
- first load in a new process: ``python -m compositor check FOLDER
  --no-cache`` wall time, interpreter start-up and imports included.

Figures from a shared 2-core machine are noisy: compare medians, and ratios
measured in the same run.
"""
from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_CORPUS = ROOT.parent / "shared" / "ogre-scripts"


def _stats(xs: list[float]) -> str:
    return (f"median {statistics.median(xs):.4f} s  (min {min(xs):.4f}, max {max(xs):.4f}, "
            f"n={len(xs)})")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", type=Path, default=DEFAULT_CORPUS)
    ap.add_argument("--runs", type=int, default=9)
    ap.add_argument("--no-process", action="store_true",
                    help="skip the new-process measurement")
    args = ap.parse_args(argv)
    if not args.folder.is_dir():
        print(f"no such folder: {args.folder}", file=sys.stderr)
        return 2

    saved = os.environ.get("COMPOSITOR_CACHE_DIR")
    try:
        return _run(args, saved)
    finally:
        if saved is None:
            os.environ.pop("COMPOSITOR_CACHE_DIR", None)
        else:
            os.environ["COMPOSITOR_CACHE_DIR"] = saved


def _run(args: argparse.Namespace, saved: str | None) -> int:
    with tempfile.TemporaryDirectory(prefix="bench-parse-") as tmp:
        os.environ["COMPOSITOR_CACHE_DIR"] = str(Path(tmp) / "cache")
        t0 = time.perf_counter()
        from compositor.resource_groups import ResourceConfig
        from compositor.library import load as loader
        from compositor.script.parser import _lark
        _lark()
        t_import = time.perf_counter() - t0

        # work on a copy so that "one changed" can edit a file
        corpus = Path(tmp) / "corpus"
        shutil.copytree(args.folder, corpus)

        def group():
            return ResourceConfig.from_paths([corpus]).groups["General"]

        g = group()
        scripts = g.script_files()
        data = [rf.read_bytes() for rf in scripts]
        lines = sum(d.count(b"\n") + (0 if d.endswith(b"\n") or not d else 1) for d in data)
        print(f"corpus: {args.folder}")
        print(f"files: {len(scripts)}  lines: {lines}  bytes: {sum(map(len, data))}")
        print(f"import + grammar load: {t_import:.4f} s")

        cold = []
        for _ in range(args.runs):
            g = group()
            t = time.perf_counter()
            lib = loader.load_group(g, cache=False)
            cold.append(time.perf_counter() - t)
        print(f"definitions: {len(lib.materials)} materials, {len(lib.compositors)} compositors, "
              f"{len(lib.programs)} programs; {len(lib.errors)} errors, "
              f"{len(lib.warnings)} warnings")
        print(f"cold (no cache):   {_stats(cold)}")

        loader.load_group(group(), cache=True)          # fill the cache
        warm = []
        for _ in range(args.runs):
            g = group()
            t = time.perf_counter()
            loader.load_group(g, cache=True)
            warm.append(time.perf_counter() - t)
        print(f"warm (cache):      {_stats(warm)}")

        # one changed file: append a comment to the largest script
        big = max(scripts, key=lambda rf: len(rf.read_bytes()))
        path = corpus / big.member
        changed = []
        for k in range(max(3, args.runs // 3)):
            with open(path, "a", encoding="utf-8") as f:
                f.write(f"\n// bench edit {k}\n")
            g = group()
            t = time.perf_counter()
            loader.load_group(g, cache=True)
            changed.append(time.perf_counter() - t)
        print(f"one changed ({big.name}): {_stats(changed)}")
        print(f"ratio cold / warm: {statistics.median(cold) / statistics.median(warm):.1f}x")

    if args.no_process:
        return 0
    env = {k: v for k, v in os.environ.items() if k != "COMPOSITOR_CACHE_DIR"}
    if saved is not None:
        env["COMPOSITOR_CACHE_DIR"] = saved
    proc = []
    for _ in range(3):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "compositor", "check", str(args.folder),
                        "--no-cache", "-q", "--no-excerpt"], cwd=ROOT, env=env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
        proc.append(time.perf_counter() - t)
    print(f"new process, check --no-cache: {_stats(proc)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
