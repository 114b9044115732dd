"""Benchmark: a generated fixed-function pass (compositor.ffp, shaders/FFP)
against the hand-written GLSL of the same look, the plain scene otherwise.

The project's Cornell box drawn with the project's ``BaseWhite`` (GLSL,
materials/Builtin: ambient plus one light, lit per vertex, back faces culled) and with
``FFP/BaseWhite`` (tests/data/ogre-ffp: OGRE's built-in BaseWhite, an empty
pass, whose programs are generated; back faces culled, as OGRE's default).
Frames alternate between the two (compositor.bench's interleaved rounds),
each finished and timed by the wall clock (llvmpipe's timer queries are
wrong). Printed: median ms per frame of each and the ratio.

    .venv/bin/python tools/bench_ffp.py [--size 800x600] [--frames 41] [--json]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--frames", type=int, default=41)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    from compositor.api import Resources
    from compositor.argtypes import parse_size
    from compositor.bench.clock import finished_ms
    from compositor.bench.output import print_json
    from compositor.bench.runs import interleave, medians
    from compositor.gl.context import shared_context
    from compositor.resource_groups import ResourceConfig
    from compositor.scene.presets import load_sample

    w, h = parse_size(args.size)
    glctx = shared_context()
    cfg = ResourceConfig.parse(ROOT / "resources.cfg")
    cfg.groups["General"].add_location("FileSystem", ROOT / "tests" / "data" / "ogre-ffp")
    res = Resources(cfg, context=glctx)
    scenes = {}
    for kind, material in (("glsl", "BaseWhite"), ("generated", "FFP/BaseWhite")):
        scene = load_sample("cornell")
        for m in scene.meshes:
            m.material = material
        scenes[kind] = scene
    with res.compile([], (w, h), timing="off") as g:
        for _ in range(3):                       # warm-up: compile, first-touch
            for scene in scenes.values():
                g.render(scene)
        times = interleave({kind: (lambda s=scene: finished_ms(
                                glctx.ctx, lambda: g.render(s, finish=False)))
                            for kind, scene in scenes.items()}, args.frames, alternate=False)
    res.release()
    med = medians(times)
    out = {"size": [w, h], "frames": args.frames,
           "renderer": glctx.ctx.info.get("GL_RENDERER", "?"),
           "glsl_ms": round(med["glsl"], 3), "generated_ms": round(med["generated"], 3),
           "generated_over_glsl": round(med["generated"] / med["glsl"], 3)}
    if args.json:
        print_json(out, indent=2)
    else:
        print(f"the Cornell box at {w}x{h}, median of {args.frames} frames on "
              f"{out['renderer']}:")
        print(f"  BaseWhite (GLSL)             {out['glsl_ms']:.2f} ms")
        print(f"  FFP/BaseWhite (generated)    {out['generated_ms']:.2f} ms")
        print(f"  generated / GLSL             {out['generated_over_glsl']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
