"""Benchmark of the SSAO shaders alone: each pass against its fetch floor.

    .venv/bin/python tests/shaders/bench_ssao_shaders.py [--size 800x600] [--repeat 7] [--json]
        [--define SSAO_UNROLLED=0]

Every technique and filter pass runs on an analytic Cornell-room G-buffer
(float32, as the sample's) next to its *fetch floor*: the pass's declared
fetches (compositor.ssao.fetches) made by shaders/Bench/FetchFloorFP.glsl
from the same textures, over a similar footprint, summed with no other
arithmetic (compositor.ssao.floor). The ratio pass / floor is how much the
shader's arithmetic and control flow cost on top of its memory traffic.
`compositor bench` measures the same through the real executor, whole
frames included; this script isolates the shaders (loaded as the executor
loads them, with their programs' defines).

Times are wall clock around finished passes (``ctx.finish()``), the median
of ``--repeat`` runs after two warm-ups: llvmpipe's GL timer queries do not
measure its work (../shared/notes/environment.md). Each pass alternates run
by run with its floor, so a busy machine slows both alike.
Not a test: nothing here asserts a speed.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import moderngl
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from compositor.bench.clock import finished_ms  # noqa: E402
from compositor.bench.runs import interleave, median  # noqa: E402

from ssao_harness import (KERNEL_FILES, QUAD_VS, ShaderRunner, normal_texture,  # noqa: E402
                          Texture, camera_uniforms, depth_texture, kernel_texture,
                          shader_source)
from ssao_scenes import CORNELL_CAMERA, Sphere, render, room  # noqa: E402
from ssao_techniques import FILTER_DEFAULTS, TECHNIQUES, catalog  # noqa: E402

#: Each pass here -> the material whose fetches compositor.ssao.fetches declares.
MATERIALS = {
    "Crytek": "SSAO/Crytek", "HemisphereMC": "SSAO/HemisphereMC",
    "HorizonBased": "SSAO/HorizonBased", "Volumetric": "SSAO/Volumetric",
    "CreaseShading": "SSAO/CreaseShading",
    "UnsharpMask/BlurX": "SSAO/UnsharpMask/GaussianBlurX",
    "UnsharpMask/BlurY+Mask": "SSAO/UnsharpMask",
    "BoxFilter": "SSAO/Post/BoxFilter", "SmartBoxFilter": "SSAO/Post/SmartBoxFilter",
    "CrossBilateralFilter/X": "SSAO/HorizonBased/CrossBilateralFilter/X",
    "CrossBilateralFilter/Y": "SSAO/HorizonBased/CrossBilateralFilter/Y",
}


def time_side_by_side(ctx: moderngl.Context, a, b, repeat: int) -> tuple[float, float]:
    """Median ms of ``a`` and of ``b``, run alternately (after two warm-ups
    each: llvmpipe compiles a shader variant on its first draw), so that a
    change in machine load hits both alike."""
    times = interleave({"a": lambda: finished_ms(ctx, a), "b": lambda: finished_ms(ctx, b)},
                       repeat, warmup=2, alternate=False)
    return median(times["a"]), median(times["b"])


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
            self.textures.append((unit, self.runner.sampler(data, t)))
        for k, v in uniforms.items():
            if k in self.prog:
                self.prog[k].value = v
        self.fbo = ctx.simple_framebuffer(size, components=1, dtype="f4")
        self.vao = ctx.vertex_array(self.prog, [])

    def __call__(self) -> None:
        self.fbo.use()
        for unit, t in self.textures:
            t.use(unit)
        self.vao.render(moderngl.TRIANGLES, vertices=3)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--define", action="append", default=[], metavar="NAME=VALUE",
                    help="over the programs' own defines (SSAO_UNROLLED=0: the plain loops)")
    args = ap.parse_args(argv)
    defines = dict(d.split("=", 1) for d in args.define)
    w, h = (int(v) for v in args.size.split("x"))

    from compositor.gl.context import shared_context
    from compositor.ssao.fetches import View, filter_fetches, technique_fetches
    from compositor.ssao.floor import FloorBench
    glctx = shared_context()
    ctx = glctx.ctx
    gbuf = render(CORNELL_CAMERA, w, h, room() + [Sphere((2.0, 1.5, 1.0), 1.5)])
    cam = camera_uniforms(CORNELL_CAMERA, w, h)
    nd = normal_texture(gbuf.normal_depth)
    z = gbuf.view_depth()
    depth = depth_texture(z)
    occ = Texture(np.random.default_rng(0).random((h, w)).astype(np.float32), address="clamp")

    def technique_pass(name: str, fragment: str, textures: dict, params: dict) -> Pass:
        fs = shader_source(fragment, defines)
        return Pass(ctx, QUAD_VS, fs, (w, h), textures, {**cam, **params})

    passes: dict[str, Pass] = {}
    for name in ("Crytek", "HemisphereMC", "HorizonBased", "Volumetric", "CreaseShading"):
        tech = TECHNIQUES[name]
        tex = {"sNormalDepth": nd, "sDepth": depth}
        if tech.kernel_sampler:
            tex[tech.kernel_sampler] = kernel_texture(KERNEL_FILES[name])
        passes[name] = technique_pass(name, tech.fragment, tex, tech.params)
    um = {**TECHNIQUES["UnsharpMask"].params, "farClipDistance": CORNELL_CAMERA.far}
    blur = Texture(np.where(z > 0, z, CORNELL_CAMERA.far).astype(np.float32), address="clamp")
    clamped = Texture(z, address="clamp")
    passes["UnsharpMask/BlurX"] = technique_pass("", "GaussianBlurXFP.glsl", {"sDepth": clamped},
                                                 um)
    # the vertical blur and the darkening, one pass
    passes["UnsharpMask/BlurY+Mask"] = technique_pass("", "UnsharpMaskFP.glsl",
                                                      {"sBlurX": blur, "sDepth": clamped}, um)
    passes["BoxFilter"] = technique_pass("", "BoxFilterFP.glsl", {"sOcclusion": occ}, {})
    passes["SmartBoxFilter"] = technique_pass("", "SmartBoxFilterFP.glsl",
                                              {"sOcclusion": occ, "sNormalDepth": nd,
                                               "sDepth": depth},
                                              FILTER_DEFAULTS["SmartBoxFilter"])
    for axis, d in (("X", (1.0, 0.0)), ("Y", (0.0, 1.0))):
        passes[f"CrossBilateralFilter/{axis}"] = technique_pass(
            "", "CrossBilateralFilterFP.glsl",
            {"sAccessibility": occ, "sNormalDepth": nd, "sDepth": depth},
            {**FILTER_DEFAULTS["CrossBilateralFilter"], "cDirection": d})

    hit = z > 0
    view = View(h, CORNELL_CAMERA.fovy, float(np.median(z[hit])))
    declared = {pf.material: pf for t in ("Crytek", "HemisphereMC", "HorizonBased",
                                          "Volumetric", "CreaseShading", "UnsharpMask")
                for pf in technique_fetches(t, catalog(), view=view)}
    declared.update({pf.material: pf for f in ("BoxFilter", "SmartBoxFilter",
                                               "CrossBilateralFilter")
                     for pf in filter_fetches(f, catalog())})
    floors = FloorBench(glctx, (w, h), {"normal": nd, "depth": z, "occlusion": occ.data})
    records = []
    for name, p in passes.items():
        # the passes run here on every pixel (no background mask), so do their floors
        pf = dataclasses.replace(declared[MATERIALS[name]], masked=False)
        floor = floors.floor(pf, "PF_FLOAT32_R")
        ms, fl = time_side_by_side(ctx, p, floor.run, args.repeat)
        records.append({"pass": name, "ms": round(ms, 2), "fetch_floor_ms": round(fl, 2),
                        "fetches": pf.total, "ratio": round(ms / fl, 2)})
    floors.release()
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
