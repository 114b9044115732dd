"""Benchmark: where the G-buffer scene pass's time goes, and what cuts it.

    .venv/bin/python tools/bench_scene_pass.py [--sample cathedral] [--size 800x600]
        [--rounds 25] [--variants base,oct_rg16f,...] [--json]

The pass of SSAO/GBuffer (materials/SSAO/GBuffer.material: front faces, then
back faces pushed back by a depth bias) drawn with the scene's meshes, in
variants that each change one thing (shaders/Bench/ScenePass*.glsl):

- ``base``: the layout before issue 14: RGBA32F normal + |p|/far and R32F
  view depth, 8-float interleaved vertices (uv padded), 32-bit indices,
  colour and depth cleared (``oct_rg16f`` is the project's layout since)
- ``vertex_only``: the same draws with the rasteriser discarding (vertex work)
- ``depth_only``: depth and no colour output (vertex work and rasterisation)
- ``one_pass``: both faces in one draw (cull none) instead of two
- ``idx16_stride24``: 16-bit indices where a mesh fits, 6-float vertices;
  ``stride24``: 6-float vertices alone (no uv in the buffer: what the
  G-buffer draw reads), ``oct_stride24``: that with ``oct_rg16f``
- ``normal_f16``: surface 0 in RGBA16F
- ``oct_rg16f``: the normal octahedron-encoded in RG16F (4 bytes, no |p|/far);
  ``oct_rg16``: the same in RG16 unsigned normalised (PF_SHORT_GR), ``oct_rg8``:
  in RG8 (PF_RG8, 2 bytes)
- ``depth_varying``: 4 interpolated floats (depth, normal) instead of 6
- ``no_colour_clear``: only depth cleared (the scene covers the frame)
- ``prepass``: a depth-only pre-pass, then the G-buffer with depth_func <=
  and no depth writes
- ``lean``: idx16_stride24 + normal_f16 + no_colour_clear; ``lean_oct``:
  idx16_stride24 + oct_rg16f + no_colour_clear

Rounds alternate the order of the variants (forward, then backward), each
draw finished and wall-clock timed (llvmpipe's timer queries are wrong);
printed: medians and the ratio to ``base`` of the same run.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import moderngl  # noqa: E402
import numpy as np  # noqa: E402

SHADERS = ROOT / "shaders" / "Bench"


def _source(name: str, defines: dict[str, str]) -> str:
    text = (SHADERS / name).read_text()
    head, _, rest = text.partition("\n")
    return head + "\n" + "".join(f"#define {k} {v}\n" for k, v in defines.items()) + rest


class Experiment:
    def __init__(self, ctx: moderngl.Context, scene, size: tuple[int, int]) -> None:
        self.ctx = ctx
        self.size = size
        w, h = size
        cam = scene.camera
        view = cam.view_matrix().astype("f4")
        proj = cam.projection_matrix(w / h).astype("f4")
        self.uniforms = {"cWorldViewProj": (proj @ view).T.copy().tobytes(),
                         "cWorldView": view.T.copy().tobytes()}
        ty = math.tan(math.radians(cam.fovy) / 2.0)
        self.extra = {"farClipDistance": float(cam.far), "cTanHalf": (ty * w / h, ty),
                      "cInvViewport": (1.0 / w, 1.0 / h)}
        self.meshes = scene.meshes
        self.buffers = {(uv, i16): self._buffers(uv, i16) for uv in (True, False)
                        for i16 in (True, False)}
        self.targets = {fmt: self._target(*fmt) for fmt in (("f4", 4), ("f2", 4), ("f2", 2),
                                                               ("nu2", 2), ("f1", 2))}
        d = ctx.depth_texture(size)
        self.depth_target = ctx.framebuffer(depth_attachment=d)

    def program(self, defines: dict[str, str]) -> moderngl.Program:
        p = self.ctx.program(vertex_shader=_source("ScenePassVP.glsl", defines),
                             fragment_shader=_source("ScenePassFP.glsl", defines))
        for k, v in self.uniforms.items():
            if k in p:
                p[k].write(v)
        for k, v in self.extra.items():
            if k in p:
                p[k].value = v
        return p

    def _buffers(self, with_uv: bool, idx16: bool) -> list:
        out = []
        for m in self.meshes:
            n = len(m.vertices)
            d = np.zeros((n, 8 if with_uv else 6), "f4")
            d[:, :3] = m.vertices
            d[:, 3:6] = m.normals
            small = idx16 and n < 65536
            f = np.ascontiguousarray(m.faces.astype("u2" if small else "u4"))
            out.append((self.ctx.buffer(d.tobytes()), self.ctx.buffer(f.tobytes()),
                        with_uv, 2 if small else 4))
        return out

    def _target(self, dtype: str, comps: int) -> moderngl.Framebuffer:
        t0 = self.ctx.texture(self.size, comps, dtype=dtype)
        t1 = self.ctx.texture(self.size, 1, dtype="f4")
        return self.ctx.framebuffer([t0, t1], self.ctx.depth_texture(self.size))

    def vaos(self, program: moderngl.Program, with_uv: bool, idx16: bool) -> list:
        out = []
        for vb, ib, uv, es in self.buffers[(with_uv, idx16)]:
            has_n = "normal" in program
            fmt = "3f " + ("3f" if has_n else "3x4") + (" 2x4" if uv else "")
            names = ["vertex", "normal"] if has_n else ["vertex"]
            out.append(self.ctx.vertex_array(program, [(vb, fmt, *names)], index_buffer=ib,
                                             index_element_size=es))
        return out


def variants(ex: Experiment) -> dict:
    """name -> (vaos, framebuffer, mode, clear colour); mode: two, one, discard, pre."""
    base = ex.program({})
    oct_ = ex.program({"OCT_NORMALS": "1"})
    oct_unorm = ex.program({"OCT_NORMALS": "1", "OCT_UNORM": "1"})
    dv = ex.program({"DEPTH_VARYING": "1"})
    depth = ex.program({"DEPTH_ONLY": "1"})
    f32, f16, rg = ex.targets[("f4", 4)], ex.targets[("f2", 4)], ex.targets[("f2", 2)]
    v = {
        "base": (ex.vaos(base, True, False), f32, "two", True),
        "vertex_only": (ex.vaos(base, True, False), f32, "discard", True),
        "depth_only": (ex.vaos(depth, False, True), ex.depth_target, "two", False),
        "one_pass": (ex.vaos(base, True, False), f32, "one", True),
        "idx16_stride24": (ex.vaos(base, False, True), f32, "two", True),
        "stride24": (ex.vaos(base, False, False), f32, "two", True),
        "oct_stride24": (ex.vaos(oct_, False, False), rg, "two", True),
        "normal_f16": (ex.vaos(base, True, False), f16, "two", True),
        "oct_rg16f": (ex.vaos(oct_, True, False), rg, "two", True),
        "oct_rg16": (ex.vaos(oct_unorm, True, False), ex.targets[("nu2", 2)], "two", True),
        "oct_rg8": (ex.vaos(oct_unorm, True, False), ex.targets[("f1", 2)], "two", True),
        "depth_varying": (ex.vaos(dv, True, False), f32, "two", True),
        "no_colour_clear": (ex.vaos(base, True, False), f32, "two", False),
        "prepass": (ex.vaos(base, False, True), f16, "pre", False),
        "lean": (ex.vaos(base, False, True), f16, "two", False),
        "lean_oct": (ex.vaos(oct_, False, True), rg, "two", False),
    }
    pre = ex.vaos(depth, False, True)
    return {k: (*val, pre) for k, val in v.items()}


def draw(ctx: moderngl.Context, spec) -> float:
    vaos, fbo, mode, clear_colour, pre = spec
    fbo.use()
    n = len(fbo.color_attachments)
    t = time.perf_counter()
    if clear_colour or n == 0:
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
    else:
        fbo.color_mask = ((False,) * 4,) * n
        fbo.clear(depth=1.0)
        fbo.color_mask = ((True,) * 4,) * n
    ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    ctx.front_face = "ccw"

    def both_faces(arrays) -> None:
        ctx.cull_face = "back"
        for a in arrays:
            a.render()
        ctx.cull_face = "front"
        ctx.polygon_offset = (1.0, 2.0)      # GBuffer.material's depth_bias -1 -2
        for a in arrays:
            a.render()
        ctx.polygon_offset = (0.0, 0.0)

    if mode == "two":
        both_faces(vaos)
    elif mode == "one":
        ctx.disable(moderngl.CULL_FACE)
        for a in vaos:
            a.render()
    elif mode == "discard":
        ctx.enable(moderngl.RASTERIZER_DISCARD)
        both_faces(vaos)
        ctx.disable(moderngl.RASTERIZER_DISCARD)
    elif mode == "pre":
        fbo.color_mask = ((False,) * 4,) * n
        both_faces(pre)
        fbo.color_mask = ((True,) * 4,) * n
        ctx.depth_func = "<="
        fbo.depth_mask = False
        both_faces(vaos)
        ctx.depth_func = "<"
        fbo.depth_mask = True
    ctx.finish()
    return (time.perf_counter() - t) * 1e3


def main(argv: list[str] | None = None) -> int:
    from compositor.argtypes import parse_size
    from compositor.bench.output import print_json
    from compositor.bench.runs import interleave, medians, ratios
    from compositor.gl.context import shared_context
    from compositor.scene.presets import load_sample

    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sample", default="cathedral")
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--rounds", type=int, default=25)
    ap.add_argument("--variants", default=None, help="comma-separated (default: all)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    w, h = parse_size(args.size)
    ctx = shared_context().ctx
    scene = load_sample(args.sample)
    ex = Experiment(ctx, scene, (w, h))
    specs = variants(ex)
    names = list(specs) if not args.variants else ["base"] + [
        n for n in args.variants.split(",") if n and n != "base"]
    unknown = [n for n in names if n not in specs]
    if unknown:
        ap.error(f"unknown variants {', '.join(unknown)}; known: {', '.join(specs)}")
    # two warm-up rounds (compile, first draws), then alternating rounds
    times = interleave({n: (lambda n=n: draw(ctx, specs[n])) for n in names}, args.rounds,
                       warmup=2)
    med = medians(times)
    if args.json:
        print_json({"scene": scene.name, "triangles": scene.triangle_count, "size": [w, h],
                    "rounds": args.rounds, "median_ms": med,
                    "ratio": ratios(med, med["base"])})
        return 0
    print(f"{scene.name}: {scene.triangle_count} triangles, {w}x{h}, medians of "
          f"{args.rounds} alternating rounds, wall clock, finished")
    for n in names:
        print(f"  {n:16s} {med[n]:8.2f} ms  {med[n] / med['base']:5.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
