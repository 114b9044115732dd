"""Benchmark of the SSAO shaders alone: each pass against its fetch floor.

    .venv/bin/python tests/shaders/bench_ssao_shaders.py [--size 800x600] [--repeat 7] [--json]

Every technique and filter pass runs on an analytic Cornell-room G-buffer
(float32, as the sample's) next to a *fetch floor*: a pass that makes the
same texel fetches from the same textures, at offsets of the same spread,
and sums them with no other arithmetic. The ratio pass / floor is how much
the shader's arithmetic and control flow cost on top of its memory traffic.

Times are wall clock around finished passes (``ctx.finish()``), the median
of ``--repeat`` runs after two warm-ups: llvmpipe's GL timer queries do not
measure its work (../shared/notes/environment.md). Each pass alternates run
by run with its floor, so a busy machine slows both alike.
Not a test: nothing here asserts a speed.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import moderngl
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from ssao_harness import (KERNEL_FILES, QUAD_VS, SHADER_DIR, ShaderRunner,  # noqa: E402
                          Texture, camera_uniforms, kernel_texture)
from ssao_scenes import CORNELL_CAMERA, Sphere, render, room  # noqa: E402
from ssao_techniques import FILTER_DEFAULTS, TECHNIQUES  # noqa: E402

def floor_shader(g_fetches: int, k_fetches: int, spread: float) -> str:
    """A fetch floor (a tiny test shader): ``g_fetches`` fetches of the
    G-buffer at fixed offsets within ``spread`` pixels (a sunflower pattern,
    written out as literals so that nothing is computed), ``k_fetches`` of a
    small kernel texture, all summed."""
    lines = ["#version 330 core", "uniform sampler2D sBig;", "uniform sampler2D sSmall;",
             "out vec4 fragColour;", "void main() {", "    ivec2 pix = ivec2(gl_FragCoord.xy);",
             "    vec4 acc = vec4(0.0);"]
    for i in range(g_fetches):
        a = i * 2.39996
        r = spread * np.sqrt((i + 0.5) / max(g_fetches, 1))
        dx, dy = int(round(r * np.cos(a))), int(round(r * np.sin(a)))
        lines.append(f"    acc += texelFetch(sBig, pix + ivec2({dx}, {dy}), 0);")
    for i in range(k_fetches):
        lines.append(f"    acc += texelFetch(sSmall, ivec2({i & 31}, pix.y & 15), 0);")
    lines += ["    fragColour = acc;", "}"]
    return "\n".join(lines) + "\n"


#: (G-buffer-like fetches, kernel fetches, spread in pixels) per pass, counted
#: from the shaders (interior pixels; the default parameters).
FETCHES = {
    "Crytek": (33, 1, 20),
    "HemisphereMC": (33, 32, 30),
    "HorizonBased": (29, 1, 40),
    "Volumetric": (33, 32, 20),
    "CreaseShading": (25, 0, 12),
    "UnsharpMask/BlurX": (19, 0, 9),
    "UnsharpMask/BlurY": (19, 0, 9),
    "UnsharpMask/Mask": (2, 0, 0),
    "BoxFilter": (25, 0, 2),
    "SmartBoxFilter": (51, 0, 2),
    "CrossBilateralFilter/X": (27, 0, 6),
    "CrossBilateralFilter/Y": (27, 0, 6),
}


def _once(ctx: moderngl.Context, fn) -> float:
    ctx.finish()
    t = time.perf_counter()
    fn()
    ctx.finish()
    return (time.perf_counter() - t) * 1000.0


def time_side_by_side(ctx: moderngl.Context, a, b, repeat: int) -> tuple[float, float]:
    """Median ms of ``a`` and of ``b``, run alternately (after two warm-ups
    each: llvmpipe compiles a shader variant on its first draw), so that a
    change in machine load hits both alike."""
    for _ in range(2):
        _once(ctx, a)
        _once(ctx, b)
    ta, tb = [], []
    for _ in range(repeat):
        ta.append(_once(ctx, a))
        tb.append(_once(ctx, b))
    return statistics.median(ta), statistics.median(tb)


class Pass:
    """One prepared full-screen pass: program, bound textures, a target."""

    def __init__(self, ctx: moderngl.Context, vs: str, fs: str, size, textures, uniforms):
        self.ctx = ctx
        self.prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
        self.textures = []
        self.runner = ShaderRunner(ctx)
        for unit, (name, data) in enumerate(textures.items()):
            if name in self.prog:
                self.prog[name].value = unit
            t = self.runner.texture(data)
            self.textures.append((unit, t))
        for k, v in uniforms.items():
            if k in self.prog:
                self.prog[k].value = v
        self.fbo = ctx.simple_framebuffer(size, components=4, dtype="f4")
        self.vao = ctx.vertex_array(self.prog, [])

    def __call__(self) -> None:
        self.fbo.use()
        for unit, t in self.textures:
            t.use(location=unit)
        self.vao.render(moderngl.TRIANGLES, vertices=3)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))

    from compositor.gl.context import shared_context
    ctx = shared_context().ctx
    gbuf = render(CORNELL_CAMERA, w, h, room() + [Sphere((2.0, 1.5, 1.0), 1.5)])
    cam = camera_uniforms(CORNELL_CAMERA, w, h)
    nd = gbuf.normal_depth
    occ = np.repeat(np.clip(np.random.default_rng(0).random((h, w, 1)), 0, 1), 4, -1)
    occ = occ.astype(np.float32)
    small = Texture(np.zeros((16, 32, 4), dtype=np.uint8), flip=False)

    def technique_pass(name: str, fragment: str, textures: dict, params: dict) -> Pass:
        fs = (SHADER_DIR / fragment).read_text()
        return Pass(ctx, QUAD_VS, fs, (w, h), textures, {**cam, **params})

    passes: dict[str, Pass] = {}
    for name in ("Crytek", "HemisphereMC", "HorizonBased", "Volumetric", "CreaseShading"):
        tech = TECHNIQUES[name]
        tex = {"sNormalDepth": nd}
        if tech.kernel_sampler:
            tex[tech.kernel_sampler] = kernel_texture(KERNEL_FILES[name])
        passes[name] = technique_pass(name, tech.fragment, tex, tech.params)
    um = TECHNIQUES["UnsharpMask"].params
    blur = np.zeros((h, w, 2), dtype=np.float32)
    blur[..., 0] = nd[..., 3]
    blur[..., 1] = 1.0
    passes["UnsharpMask/BlurX"] = technique_pass("", "GaussianBlurXFP.glsl",
                                                 {"sNormalDepth": nd}, um)
    passes["UnsharpMask/BlurY"] = technique_pass("", "GaussianBlurYFP.glsl", {"sBlurX": blur}, um)
    passes["UnsharpMask/Mask"] = technique_pass("", "UnsharpMaskFP.glsl",
                                                {"sBlurred": blur, "sNormalDepth": nd}, um)
    passes["BoxFilter"] = technique_pass("", "BoxFilterFP.glsl", {"sOcclusion": occ}, {})
    passes["SmartBoxFilter"] = technique_pass("", "SmartBoxFilterFP.glsl",
                                              {"sOcclusion": occ, "sNormalDepth": nd},
                                              FILTER_DEFAULTS["SmartBoxFilter"])
    for axis, d in (("X", (1.0, 0.0)), ("Y", (0.0, 1.0))):
        passes[f"CrossBilateralFilter/{axis}"] = technique_pass(
            "", "CrossBilateralFilterFP.glsl",
            {"sAccessibility": np.ascontiguousarray(occ[..., :1]), "sNormalDepth": nd},
            {**FILTER_DEFAULTS["CrossBilateralFilter"], "cDirection": d})

    records = []
    for name, p in passes.items():
        g, k, spread = FETCHES[name]
        floor = Pass(ctx, QUAD_VS, floor_shader(g, k, spread), (w, h),
                     {"sBig": nd, "sSmall": small}, {})
        ms, fl = time_side_by_side(ctx, p, floor, args.repeat)
        records.append({"pass": name, "ms": round(ms, 2), "fetch_floor_ms": round(fl, 2),
                        "fetches": g + k, "ratio": round(ms / fl, 2)})
    if args.json:
        print(json.dumps({"size": [w, h], "renderer": ctx.info["GL_RENDERER"],
                          "passes": records}, indent=1))
    else:
        print(f"{ctx.info['GL_RENDERER']}, {w}x{h}, median of {args.repeat} "
              f"(wall clock, finished)")
        print(f"{'pass':26s} {'ms':>7s} {'floor ms':>9s} {'fetches':>8s} {'ratio':>6s}")
        for r in records:
            print(f"{r['pass']:26s} {r['ms']:7.2f} {r['fetch_floor_ms']:9.2f} "
                  f"{r['fetches']:8d} {r['ratio']:6.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
