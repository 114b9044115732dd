"""Benchmark: the full-screen triangle against OGRE's quad (a strip of two
triangles with corners at +-1), the same chain of passes otherwise.

The chain is tools/bench_executor.py's: N full-screen copies between two
textures (default 10 at 800x600, one fetch each, so the cost is raster and
memory, which is where the two geometries differ: the quad's diagonal is
shaded twice in 2x2 blocks). The triangle runs with the project's
``StdQuad_vp`` (GL's convention); the quad with a vertex program written as
OGRE's are (``tests/data/graph/ogre_quad_vp.glsl``, no
``compositor_convention(gl)`` pragma), which is what puts a graph in OGRE's
convention. Frames alternate between the two, each finished
(``ctx.finish()``) and timed by the wall clock, as on llvmpipe GL timer
queries are wrong. Printed: median ms per frame of each and the ratio.

    .venv/bin/python tools/bench_quad.py [--passes 10] [--size 800x600] [--frames 60] [--json]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from bench_executor import bench_library  # noqa: E402

from compositor.argtypes import parse_size  # noqa: E402
from compositor.defs.model import GpuProgramDef, ParamDef  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--passes", type=int, default=10)
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    w, h = parse_size(args.size)

    from compositor.api import Resources
    from compositor.bench.clock import finished_ms
    from compositor.bench.output import print_json
    from compositor.bench.runs import interleave, medians
    from compositor.gl.context import shared_context
    glctx = shared_context()
    ctx = glctx.ctx
    locations = [ROOT / "shaders" / "Common", ROOT / "tests" / "data" / "graph"]
    graphs = {}
    for kind in ("triangle", "quad"):
        lib = bench_library(args.passes)
        if kind == "quad":
            lib.programs["B/Quad_vp"] = GpuProgramDef(
                "B/Quad_vp", "vertex", ("glsl",), source="ogre_quad_vp.glsl",
                default_params=[ParamDef("named_auto", "worldViewProj",
                                         auto="worldviewproj_matrix")])
        res = Resources.from_library(lib, locations, context=glctx)
        g = res.compile(["Bench"], (w, h), timing="off")
        assert g.executor.ogre_v == (kind == "quad")
        graphs[kind] = (res, g)
    for _ in range(3):                           # warm-up: compile, first-touch
        for _, g in graphs.values():
            g.render()
    # frames alternate between the two, always in the same order
    times = interleave({kind: (lambda g=g: finished_ms(ctx, lambda: g.render(finish=False)))
                        for kind, (_, g) in graphs.items()}, args.frames, alternate=False)
    med = medians(times)
    out = {"passes": args.passes, "size": [w, h], "frames": args.frames,
           "renderer": ctx.info.get("GL_RENDERER", "?"),
           "triangle_ms": round(med["triangle"], 3), "quad_ms": round(med["quad"], 3),
           "quad_over_triangle": round(med["quad"] / med["triangle"], 3)}
    for res, g in graphs.values():
        g.release()
        res.release()
    if args.json:
        print_json(out, indent=2)
    else:
        print(f"{args.passes} full-screen passes at {w}x{h}, median of {args.frames} frames "
              f"on {out['renderer']}:")
        print(f"  triangle {out['triangle_ms']:.2f} ms   quad {out['quad_ms']:.2f} ms   "
              f"quad/triangle {out['quad_over_triangle']:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
