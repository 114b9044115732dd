"""Whole-frame times of the SSAO sample at two revisions, side by side.

    .venv/bin/python tests/ssao/compare_revisions.py [--rev HEAD] [--size 800x600]
        [--frames 15] [--sample cornell] [--filters NoFilter,CrossBilateralFilter] [--json]

The scripts and shaders of ``--rev`` (``materials/`` and ``shaders/``, read
with ``git show``; nothing in the repository changes) are written to a
temporary folder and compiled next to the working tree's, on the same GL
context. For every technique x filter both chains render a frame in turn,
``--frames`` times (wall clock from the first command to ``finish``, scene
included, 8-bit output as a window's), so that a change in the machine's load
hits both alike: the ratio of the medians is what the change bought, even
on a busy machine, where the absolute times are not to be trusted. A figure
script, not a test.
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def export_revision(rev: str, folder: Path) -> None:
    """``materials/`` and ``shaders/`` of ``rev`` into ``folder`` (read only in git)."""
    names = subprocess.run(["git", "ls-tree", "-r", "--name-only", rev, "materials", "shaders"],
                           cwd=REPO, capture_output=True, text=True, check=True).stdout.split()
    for name in names:
        data = subprocess.run(["git", "show", f"{rev}:{name}"], cwd=REPO, capture_output=True,
                              check=True).stdout
        out = folder / name
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_bytes(data)
    (folder / "resources.cfg").write_text(
        "[General]\nFileSystem=materials/**\nFileSystem=shaders/**\n"
        f"FileSystem={REPO / 'media' / 'textures'}\nFileSystem={REPO / 'media' / 'meshes'}\n")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rev", default="HEAD")
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--frames", type=int, default=15)
    ap.add_argument("--sample", default="cornell")
    ap.add_argument("--techniques", default="HemisphereMC,Crytek,HorizonBased,Volumetric,"
                                            "CreaseShading,UnsharpMask")
    ap.add_argument("--filters", default="NoFilter,CrossBilateralFilter")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))

    from compositor.api import Resources
    from compositor.scene.presets import load_sample

    scene = load_sample(args.sample)
    with tempfile.TemporaryDirectory() as tmp:
        export_revision(args.rev, Path(tmp))
        new = Resources.from_cfg()
        old = Resources.from_cfg(Path(tmp) / "resources.cfg", context=new.context)
        rows = []
        chains = [("scene only", "")] + [
            (f"{t}/{f}", f"SSAO/GBuffer,SSAO/{t},SSAO/Post/{f}")
            for t in args.techniques.split(",") for f in args.filters.split(",")]
        for label, chain in chains:
            graphs = [r.compile(chain, (w, h), timing="off", output_format="PF_BYTE_RGBA")
                      for r in (old, new)]
            times: list[list[float]] = [[], []]
            for rep in range(args.frames + 2):
                for i, g in enumerate(graphs):
                    ms = g.render(scene).frame_ms
                    if rep >= 2:
                        times[i].append(ms)
            for g in graphs:
                g.release()
            before, after = (statistics.median(t) for t in times)
            rows.append({"chain": label, "before_ms": round(before, 2),
                         "after_ms": round(after, 2), "ratio": round(after / before, 3)})
            if not args.json:
                print(f"{label:36s} {args.rev}: {before:7.2f} ms   now: {after:7.2f} ms   "
                      f"now/{args.rev}: {after / before:5.2f}", flush=True)
        old.release()
        new.release()
    if args.json:
        print(json.dumps({"rev": args.rev, "size": [w, h], "scene": args.sample,
                          "frames": args.frames, "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
