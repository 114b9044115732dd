"""Benchmark: CPU overhead of the executor against a hand-written moderngl loop.

A chain of N trivial passes (default 20) at 64x64: each full-screen pass
copies the previous pass's texture into the next (a ping-pong pair, as the
graph allocates it), the last one into the output. The same draws are
issued by a hand-written moderngl loop (the same programs, textures,
samplers, framebuffers and vertex array, bound and drawn directly) in the
same process, alternating with the executor, frame by frame.

Printed, as medians over the frames:

- *issue*: CPU time to issue one frame's commands (no wait for the GPU);
- *frame*: issue plus ``ctx.finish()`` (the whole finished frame);
- the executor/hand-written ratios of both, and the executor's overhead per
  pass, (executor issue - hand issue) / N, and its issue time per pass.

Targets (issue 3): frame ratio <= 1.10, overhead <= 30 us per pass.

    .venv/bin/python tools/bench_executor.py [--passes 20] [--size 64] [--frames 400] [--json]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from compositor.defs.model import (CompositorDef, CompositorTechniqueDef,  # noqa: E402
                                   CompositorTextureDef, GpuProgramDef, MaterialDef, ParamDef,
                                   PassDef, ProgramRefDef, QuadInputDef, RenderQuadPassDef,
                                   TargetDef, TechniqueDef, TextureUnitDef)
from compositor.library import Library  # noqa: E402


def bench_library(passes: int) -> Library:
    """N-1 copies between two textures, then a copy to the output."""
    lib = Library("General")
    lib.programs["B/Quad_vp"] = GpuProgramDef(
        "B/Quad_vp", "vertex", ("glsl",), source="StdQuad_vp.glsl",
        default_params=[ParamDef("named_auto", "worldViewProj", auto="worldviewproj_matrix")])
    lib.programs["B/Copy_fp"] = GpuProgramDef(
        "B/Copy_fp", "fragment", ("glsl",), source="copy_fp.glsl",
        default_params=[ParamDef("named", "src", type="int", values=(0,))])
    lib.programs["B/Gradient_fp"] = GpuProgramDef("B/Gradient_fp", "fragment", ("glsl",),
                                                  source="gradient_fp.glsl")

    def mat(name: str, fp: str, units: int) -> MaterialDef:
        p = PassDef(depth_check=False, depth_write=False,
                    programs={"vertex": ProgramRefDef("vertex", "B/Quad_vp"),
                              "fragment": ProgramRefDef("fragment", fp)},
                    texture_units=[TextureUnitDef(filtering=("point", "point", "none"),
                                                  address_mode=("clamp",) * 3)] * units)
        return MaterialDef(name, [TechniqueDef(passes=[p])])
    lib.materials["B/Copy"] = mat("B/Copy", "B/Copy_fp", 1)
    lib.materials["B/Gradient"] = mat("B/Gradient", "B/Gradient_fp", 0)
    names = ["a", "b"]
    targets = [TargetDef("a", passes=[RenderQuadPassDef(material="B/Gradient")])]
    for i in range(1, passes - 1):
        src, dst = names[(i - 1) % 2], names[i % 2]
        targets.append(TargetDef(dst, passes=[RenderQuadPassDef(
            material="B/Copy", inputs=[QuadInputDef(0, src)])]))
    last = names[(passes - 2) % 2]
    targets.append(TargetDef(None, passes=[RenderQuadPassDef(
        material="B/Copy", inputs=[QuadInputDef(0, last)])]))
    tech = CompositorTechniqueDef(
        textures=[CompositorTextureDef(n, formats=("PF_BYTE_RGBA",)) for n in names],
        targets=targets)
    lib.compositors["Bench"] = CompositorDef("Bench", [tech])
    return lib


class HandWritten:
    """The same frame, issued directly with moderngl."""

    def __init__(self, ctx, executor) -> None:
        import moderngl
        self.ctx = ctx
        data = (ROOT / "shaders" / "Common" / "StdQuad_vp.glsl").read_text()
        copy = (ROOT / "tests" / "data" / "graph" / "copy_fp.glsl").read_text()
        grad = (ROOT / "tests" / "data" / "graph" / "gradient_fp.glsl").read_text()
        ident = bytes(memoryview(__import__("numpy").identity(4, "f4")))
        self.progs = []
        for fs in (grad, copy):
            p = ctx.program(vertex_shader=data, fragment_shader=fs)
            p["worldViewProj"].write(ident)
            if "src" in p:
                p["src"].value = 0
            self.progs.append(p)
        # Reuse the executor's own triangle buffer layout.
        import numpy as np
        tri = np.array([[-1, -1, -1, 1, 0, 0], [3, -1, -1, 1, 2, 0], [-1, 3, -1, 1, 0, 2]], "f4")
        self.buf = ctx.buffer(tri.tobytes())
        self.vaos = [ctx.vertex_array(p, [(self.buf, "4f 2f", "vertex", "uv0")])
                     for p in self.progs]
        size = executor.graph.size
        self.tex = [ctx.texture(size, 4) for _ in range(2)]
        self.out = ctx.texture(size, 4, dtype="f4")
        self.fbos = [ctx.framebuffer([t]) for t in self.tex]
        self.out_fbo = ctx.framebuffer([self.out])
        self.samplers = [ctx.sampler(repeat_x=False, repeat_y=False,
                                     filter=(moderngl.NEAREST, moderngl.NEAREST),
                                     compare_func="", texture=t) for t in self.tex]
        self.passes = len(executor.records)

    def frame(self) -> None:
        ctx = self.ctx
        ctx.enable_only(self.ctx.CULL_FACE)
        self.fbos[0].use()
        self.vaos[0].render()
        for i in range(1, self.passes - 1):
            self.fbos[i % 2].use()
            self.samplers[(i - 1) % 2].use(0)
            self.vaos[1].render()
        self.out_fbo.use()
        self.samplers[(self.passes - 2) % 2].use(0)
        self.vaos[1].render()

    def release(self) -> None:
        for o in [*self.progs, self.buf, *self.vaos, *self.tex, self.out, *self.fbos,
                  self.out_fbo, *self.samplers]:
            o.release()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--passes", type=int, default=20)
    ap.add_argument("--size", type=int, default=64)
    ap.add_argument("--frames", type=int, default=400)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    from compositor.api import Resources
    from compositor.bench.output import print_json
    from compositor.bench.runs import median
    from compositor.gl.context import shared_context
    glctx = shared_context()
    ctx = glctx.ctx
    res = Resources.from_library(bench_library(args.passes),
                                 [ROOT / "shaders" / "Common", ROOT / "tests" / "data" / "graph"],
                                 context=glctx)
    graph = res.compile("Bench", (args.size, args.size), timing="off")
    assert len(graph.executor.records) == args.passes, len(graph.executor.records)
    hand = HandWritten(ctx, graph.executor)
    # Same pixels from both (the loop is a faithful copy of the frame).
    graph.render()
    hand.frame()
    ctx.finish()
    import numpy as np
    same = np.array_equal(graph.render().image,
                          np.frombuffer(hand.out.read(), "f4").reshape(args.size, args.size, 4)[::-1])

    perf = time.perf_counter
    e_issue, e_frame, h_issue, h_frame = [], [], [], []
    for _ in range(20):        # warm-up: JIT, caches
        graph.render(finish=True)
        hand.frame()
        ctx.finish()
    for _ in range(args.frames):
        t0 = perf()
        graph.render(finish=False)
        t1 = perf()
        ctx.finish()
        t2 = perf()
        hand.frame()
        t3 = perf()
        ctx.finish()
        t4 = perf()
        e_issue.append(t1 - t0)
        e_frame.append(t2 - t0)
        h_issue.append(t3 - t2)
        h_frame.append(t4 - t2)
    med = median
    r = {
        "passes": args.passes, "size": args.size, "frames": args.frames,
        "renderer": glctx.renderer, "same_pixels": bool(same),
        "executor_issue_us": med(e_issue) * 1e6, "hand_issue_us": med(h_issue) * 1e6,
        "executor_frame_us": med(e_frame) * 1e6, "hand_frame_us": med(h_frame) * 1e6,
    }
    r["issue_ratio"] = r["executor_issue_us"] / r["hand_issue_us"]
    r["frame_ratio"] = r["executor_frame_us"] / r["hand_frame_us"]
    r["overhead_us_per_pass"] = (r["executor_issue_us"] - r["hand_issue_us"]) / args.passes
    r["executor_issue_us_per_pass"] = r["executor_issue_us"] / args.passes
    hand.release()
    graph.release()
    res.release()
    if args.json:
        print_json(r, indent=2)
    else:
        print(f"{args.passes} passes at {args.size}x{args.size} on {r['renderer']}, "
              f"median of {args.frames} frames (same pixels: {r['same_pixels']})")
        print(f"  issue:  executor {r['executor_issue_us']:8.1f} us   hand-written "
              f"{r['hand_issue_us']:8.1f} us   ratio {r['issue_ratio']:.3f}")
        print(f"  frame:  executor {r['executor_frame_us']:8.1f} us   hand-written "
              f"{r['hand_frame_us']:8.1f} us   ratio {r['frame_ratio']:.3f}")
        print(f"  executor overhead {r['overhead_us_per_pass']:.2f} us per pass "
              f"(issue {r['executor_issue_us_per_pass']:.2f} us per pass); "
              f"targets: frame ratio <= 1.10, <= 30 us per pass")
    return 0


if __name__ == "__main__":
    sys.exit(main())
