"""Benchmark: a generated fixed-function pass (compositor.ffp, shaders/FFP)
against the hand-written GLSL of the same look, the plain scene otherwise.

The project's Cornell box drawn with the project's ``BaseWhite`` (GLSL,
materials/Builtin: ambient plus one light, both faces) and with
``FFP/BaseWhite`` (tests/data/ogre-ffp: OGRE's built-in BaseWhite, an empty
pass, whose programs are generated; back faces culled, as OGRE's default).
Frames alternate between the two, each finished and timed by the wall clock
(llvmpipe's timer queries are wrong). Printed: median ms per frame of each
and the ratio.

    .venv/bin/python tools/bench_ffp.py [--size 800x600] [--frames 41]
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from compositor.api import Resources  # noqa: E402
from compositor.resource_groups import ResourceConfig  # noqa: E402
from compositor.scene.presets import load_sample  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--frames", type=int, default=41)
    args = ap.parse_args(argv)
    w, h = (int(x) for x in args.size.lower().split("x"))
    cfg = ResourceConfig.parse(ROOT / "resources.cfg")
    cfg.groups["General"].add_location("FileSystem", ROOT / "tests" / "data" / "ogre-ffp")
    res = Resources(cfg)
    scenes = {}
    for label, material in (("GLSL BaseWhite", "BaseWhite"), ("generated FFP/BaseWhite",
                                                              "FFP/BaseWhite")):
        scene = load_sample("cornell")
        for m in scene.meshes:
            m.material = material
        scenes[label] = scene
    times: dict[str, list[float]] = {k: [] for k in scenes}
    with res.compile([], (w, h)) as g:
        for scene in scenes.values():
            for _ in range(3):
                g.render(scene)
        for _ in range(args.frames):
            for label, scene in scenes.items():
                t = time.perf_counter()
                g.render(scene)
                times[label].append((time.perf_counter() - t) * 1e3)
    med = {k: statistics.median(v) for k, v in times.items()}
    for k, v in med.items():
        print(f"{k}: {v:.2f} ms (median of {args.frames})")
    first, second = med.values()
    print(f"generated / GLSL: {second / first:.3f}")
    res.release()
    return 0


if __name__ == "__main__":
    sys.exit(main())
