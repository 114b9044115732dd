"""What a texture fetch costs on this GL, by format and filtering: the
measurements behind the SSAO filters' texture layout (docs/ssao.md, "Speed").

    .venv/bin/python tests/shaders/bench_fetch_costs.py [--size 800x600] [--repeat 9] [--json]

Each case is one full-screen pass over float textures with random contents
and taps along a line, as the filters make them (``textureLod`` at pixel
centres), summing what it fetched so that the compiler keeps every fetch.
Cases of one question run alternately, pass by pass, so that a change in the
machine's load hits them alike; figures are medians of wall-clock times
around finished passes (llvmpipe's timer queries do not measure its work).

Questions:

* ``pair``: 13 taps of an R32F occlusion plus an R32F depth (26 fetches,
  the cross-bilateral filter before) against 13 taps of one RG32F texture
  holding both (13 fetches), NEAREST; and writing R32F against RG32F.
* ``linear``: a 19-tap line (UnsharpMask's Gaussian) as 19 NEAREST R32F
  fetches against 10 LINEAR ones at the merged offsets (the linear-sampling
  trick), and against 10 ``textureGather``s (2 of the 4 texels used).

Not a test: nothing here asserts a speed.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

import moderngl
import numpy as np

_VS = """#version 330 core
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0;
    gl_Position = vec4(p, 0.0, 1.0);
}
"""

# tiny benchmark shaders: a header, then one line per tap (the taps are
# written out, as the SSAO shaders write theirs)
_HEAD = """#version 330 core
#extension GL_ARB_texture_gather : enable
uniform sampler2D sA;
uniform sampler2D sB;
uniform vec2 cInv;
out vec4 fragColour;
void main() {
    vec2 uv0 = gl_FragCoord.xy * cInv;
    float acc = 0.0;
"""


def _shader(taps: list[str], write: str = "vec4(acc)") -> str:
    return _HEAD + "".join(f"    {t}\n" for t in taps) + f"    fragColour = {write};\n}}\n"


def cases_pair() -> dict[str, tuple[str, dict, int]]:
    """name -> (fragment source, {sampler: (components, linear)}, target comps)."""
    ks = range(-6, 7)
    two = [f"acc += textureLod(sA, uv0 + vec2({k}.0, 0.0) * cInv, 0.0).r"
           f" * textureLod(sB, uv0 + vec2({k}.0, 0.0) * cInv, 0.0).r;" for k in ks]
    one = [f"{{ vec2 t = textureLod(sA, uv0 + vec2({k}.0, 0.0) * cInv, 0.0).rg;"
           f" acc += t.x * t.y; }}" for k in ks]
    write1 = ["acc = textureLod(sA, uv0, 0.0).r;"]
    return {
        "13 taps: R32F + R32F (26 fetches)": (_shader(two), {"sA": (1, False), "sB": (1, False)}, 1),
        "13 taps: RG32F (13 fetches)": (_shader(one), {"sA": (2, False)}, 1),
        "1 fetch, write R32F": (_shader(write1), {"sA": (1, False)}, 1),
        "1 fetch, write RG32F": (_shader(write1, "vec4(acc, acc, 0.0, 1.0)"),
                                 {"sA": (1, False)}, 2),
    }


def cases_linear() -> dict[str, tuple[str, dict, int]]:
    nearest = [f"acc += {1.0 + abs(k) * 0.01:.3f} * "
               f"textureLod(sA, uv0 + vec2({k}.0, 0.0) * cInv, 0.0).r;" for k in range(-9, 10)]
    # pairs (-9,-8) (-7,-6) ... (7,8) and 9 alone: 10 fetches, each between
    # two texel centres (offsets as the trick places them)
    starts = list(range(-9, 9, 2))
    merged = [f"acc += {1.0 + abs(k) * 0.01:.3f} * "
              f"textureLod(sA, uv0 + vec2({k}.0 + 0.4{abs(k)}, 0.0) * cInv, 0.0).r;"
              for k in starts]
    merged.append("acc += textureLod(sA, uv0 + vec2(9.0, 0.0) * cInv, 0.0).r;")
    # gather of the 2x2 block whose lower-left texel is (x + k, y): .w and .z
    # are (x + k, y) and (x + k + 1, y)
    gathered = [f"{{ vec4 g = textureGather(sA, uv0 + vec2({k}.0 + 0.5, 0.5) * cInv);"
                f" acc += {1.0 + abs(k) * 0.01:.3f} * g.w + 0.98 * g.z; }}" for k in starts]
    gathered.append("acc += textureLod(sA, uv0 + vec2(9.0, 0.0) * cInv, 0.0).r;")
    return {
        "19 NEAREST R32F": (_shader(nearest), {"sA": (1, False)}, 1),
        "10 LINEAR R32F (merged pairs)": (_shader(merged), {"sA": (1, True)}, 1),
        "10 textureGather R32F": (_shader(gathered), {"sA": (1, False)}, 1),
    }


QUESTIONS = {"pair": cases_pair, "linear": cases_linear}


class _Case:
    def __init__(self, ctx: moderngl.Context, size, source: str, samplers: dict,
                 target_comps: int, rng: np.random.Generator) -> None:
        w, h = size
        self.ctx = ctx
        self.prog = ctx.program(vertex_shader=_VS, fragment_shader=source)
        self.prog["cInv"].value = (1.0 / w, 1.0 / h)
        self.textures = []
        for unit, (name, (comps, linear)) in enumerate(samplers.items()):
            data = rng.random((h, w, comps), dtype=np.float32)
            tex = ctx.texture((w, h), comps, data.tobytes(), dtype="f4")
            f = moderngl.LINEAR if linear else moderngl.NEAREST
            tex.filter = (f, f)
            tex.repeat_x = tex.repeat_y = False
            self.prog[name].value = unit
            self.textures.append(tex)
        self.target = ctx.texture((w, h), target_comps, dtype="f4")
        self.fbo = ctx.framebuffer([self.target])
        self.vao = ctx.vertex_array(self.prog, [])

    def ms(self) -> float:
        ctx = self.ctx
        for unit, tex in enumerate(self.textures):
            tex.use(unit)
        self.fbo.use()
        ctx.finish()
        t = time.perf_counter()
        self.vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.finish()
        return (time.perf_counter() - t) * 1e3

    def release(self) -> None:
        for obj in [self.vao, self.fbo, self.target, self.prog] + self.textures:
            obj.release()


def measure(ctx: moderngl.Context, size, question: str, repeat: int) -> dict[str, float]:
    rng = np.random.default_rng(7)
    cases = {name: _Case(ctx, size, *spec, rng) for name, spec in QUESTIONS[question]().items()}
    try:
        times: dict[str, list[float]] = {name: [] for name in cases}
        for rep in range(repeat + 2):
            for name, case in cases.items():
                ms = case.ms()
                if rep >= 2:                  # two warm-ups: first draws compile variants
                    times[name].append(ms)
        return {name: statistics.median(v) for name, v in times.items()}
    finally:
        for case in cases.values():
            case.release()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--questions", default=",".join(QUESTIONS))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))
    from compositor.gl.context import shared_context

    ctx = shared_context().ctx
    out = {}
    for q in args.questions.split(","):
        out[q] = measure(ctx, (w, h), q, args.repeat)
        if not args.json:
            print(f"[{q}] {ctx.info['GL_RENDERER']}, {w}x{h}, median of {args.repeat}")
            for name, ms in out[q].items():
                print(f"  {name:40s} {ms:7.2f} ms")
    if args.json:
        print(json.dumps({"size": [w, h], "repeat": args.repeat, "results": out}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
