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
* ``address``: 13 taps of R32F and of RG32F, clamp against border
  addressing (the edge-aware filters bind the occlusion with border 0).
* ``red``: what an RG32F occlusion costs the filters that read red only
  (NoFilter's 1 fetch, BoxFilter's 25), written to RGBA8 as the output.
* ``compute``: the bilateral's 13 taps in a fragment pass against compute
  dispatches: fetching every tap, reading a tile from shared memory, and
  8 pixels per invocation from a window in registers (issue 14).

Not a test: nothing here asserts a speed.
"""
from __future__ import annotations

import argparse
import json
import re
import sys

import moderngl
import numpy as np

from compositor.bench.clock import finished_ms
from compositor.bench.runs import interleave, medians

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


# Each question gives its cases as name -> (fragment source, {sampler:
# (components, linear[, address])}, target components): a random float32
# texture per sampler, NEAREST unless linear, address "clamp" (the default)
# or "border" (border colour 0); a target of 4 components is RGBA8 (the
# chain's output), others float32.
Cases = dict[str, tuple[str, dict, int]]


def cases_pair() -> Cases:
    """The bilateral's taps: two R32F textures against one RG32F."""
    ks = range(-6, 7)
    two = [f"acc += textureLod(sA, uv0 + vec2({k}.0, 0.0) * cInv, 0.0).r"
           f" * textureLod(sB, uv0 + vec2({k}.0, 0.0) * cInv, 0.0).r;" for k in ks]
    one = [f"{{ vec2 t = textureLod(sA, uv0 + vec2({k}.0, 0.0) * cInv, 0.0).rg;"
           f" acc += t.x * t.y; }}" for k in ks]
    write1 = ["acc = textureLod(sA, uv0, 0.0).r;"]
    return {
        "13 taps: R32F + R32F (26 fetches)": (_shader(two), {"sA": (1, False),
                                                             "sB": (1, False)}, 1),
        "13 taps: RG32F (13 fetches)": (_shader(one), {"sA": (2, False)}, 1),
        # as the filters bind them: the accessibility clamp-addressed and the
        # depth with border 0 (before), the pair with border 0 (after)
        "13 taps: R32F clamp + R32F border": (_shader(two), {"sA": (1, False, "clamp"),
                                                             "sB": (1, False, "border")}, 1),
        "13 taps: RG32F border": (_shader(one), {"sA": (2, False, "border")}, 1),
        "1 fetch, write R32F": (_shader(write1), {"sA": (1, False)}, 1),
        "1 fetch, write RG32F": (_shader(write1, "vec4(acc, acc, 0.0, 1.0)"),
                                 {"sA": (1, False)}, 2),
    }


def cases_linear() -> Cases:
    """UnsharpMask's 19-tap line: nearest taps, merged bilinear pairs, gathers."""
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


def cases_address() -> Cases:
    """13 taps of one texture, clamp against border addressing."""
    ks = range(-6, 7)
    one = [f"acc += textureLod(sA, uv0 + vec2({k}.0, 0.0) * cInv, 0.0).r;" for k in ks]
    two = [f"{{ vec2 t = textureLod(sA, uv0 + vec2({k}.0, 0.0) * cInv, 0.0).rg;"
           f" acc += t.x * t.y; }}" for k in ks]
    return {
        "13 R32F, clamp": (_shader(one), {"sA": (1, False, "clamp")}, 1),
        "13 R32F, border": (_shader(one), {"sA": (1, False, "border")}, 1),
        "13 RG32F, clamp": (_shader(two), {"sA": (2, False, "clamp")}, 1),
        "13 RG32F, border": (_shader(two), {"sA": (2, False, "border")}, 1),
    }


def cases_red() -> Cases:
    """Filters that need only red (NoFilter, BoxFilter): 1 and 25 fetches of
    an R32F against an RG32F texture, writing RGBA8 as the output."""
    one = ["acc = textureLod(sA, uv0, 0.0).r;"]
    box = [f"acc += textureLod(sA, uv0 + vec2({x}.0, {y}.0) * cInv, 0.0).r;"
           for y in range(-2, 3) for x in range(-2, 3)]
    return {
        "1 fetch of R32F": (_shader(one), {"sA": (1, False)}, 4),
        "1 fetch of RG32F": (_shader(one), {"sA": (2, False)}, 4),
        "25 fetches of R32F": (_shader(box), {"sA": (1, False)}, 4),
        "25 fetches of RG32F": (_shader(box), {"sA": (2, False)}, 4),
    }


_CS_HEAD = """#version 430 core
layout(local_size_x = {lx}, local_size_y = {ly}) in;
#define BLOCK {block}
uniform sampler2D sA;
uniform vec2 cInv;
layout(binding = 0, r32f) writeonly uniform image2D img;
"""


def _compute(lx: int, ly: int, body: str, block: int = 1, shared: str = "") -> str:
    return (_CS_HEAD.format(lx=lx, ly=ly, block=block) + shared
            + "void main() {\n" + body + "}\n")


def cases_compute() -> Cases:
    """The cross-bilateral filter's 13 taps of R32F along x: a fragment pass
    against compute dispatches (64x4 invocations) fetching each tap, reading
    it from a tile loaded once into shared memory (76x4 texels, a barrier),
    and filtering 8 pixels per invocation from a 20-texel window in
    registers (20 fetches for 8 pixels)."""
    ks = range(-6, 7)
    frag = [f"acc += textureLod(sA, uv0 + vec2({k}.0, 0.0) * cInv, 0.0).r;" for k in ks]
    at = "    ivec2 p = ivec2(gl_GlobalInvocationID.xy); vec2 uv0 = (vec2(p) + 0.5) * cInv;\n"
    fetch = at + "    float acc = 0.0;\n" + "".join(
        f"    acc += textureLod(sA, uv0 + vec2({k}.0, 0.0) * cInv, 0.0).r;\n" for k in ks) \
        + "    imageStore(img, p, vec4(acc));\n"
    tile = ("    int lx = int(gl_LocalInvocationID.x), ly = int(gl_LocalInvocationID.y);\n"
            "    int x0 = int(gl_WorkGroupID.x) * 64 - 6;\n"
            "    int y = int(gl_WorkGroupID.y) * 4 + ly;\n"
            "    for (int i = lx; i < 76; i += 64)\n"
            "        sh[ly][i] = textureLod(sA, (vec2(x0 + i, y) + 0.5) * cInv, 0.0).r;\n"
            "    barrier();\n"
            "    float acc = 0.0;\n"
            + "".join(f"    acc += sh[ly][lx + 6 + ({k})];\n" for k in ks)
            + "    imageStore(img, ivec2(x0 + 6 + lx, y), vec4(acc));\n")
    loads = "".join(f"    v[{i}] = textureLod(sA, uv0 + vec2({i - 6}.0, 0.0) * cInv, 0.0).r;\n"
                    for i in range(20))
    outs = "".join("    { float acc = 0.0;" + "".join(f" acc += v[{j + 6 + k}];" for k in ks)
                   + f" imageStore(img, p + ivec2({j}, 0), vec4(acc)); }}\n" for j in range(8))
    block = ("    ivec2 p = ivec2(gl_GlobalInvocationID.xy) * ivec2(8, 1);\n"
             "    vec2 uv0 = (vec2(p) + 0.5) * cInv;\n    float v[20];\n" + loads + outs)
    return {
        "fragment: 13 taps": (_shader(frag), {"sA": (1, False)}, 1),
        "compute: 13 fetched taps": (_compute(64, 4, fetch), {"sA": (1, False)}, 1),
        "compute: 13 taps from shared memory": (
            _compute(64, 4, tile, shared="shared float sh[4][76];\n"), {"sA": (1, False)}, 1),
        "compute: blocks of 8 from registers": (_compute(8, 8, block, block=8),
                                                {"sA": (1, False)}, 1),
    }


QUESTIONS = {"pair": cases_pair, "linear": cases_linear, "address": cases_address,
             "red": cases_red, "compute": cases_compute}


class _Case:
    def __init__(self, ctx: moderngl.Context, size, source: str, samplers: dict,
                 target_comps: int, rng: np.random.Generator) -> None:
        w, h = size
        self.ctx = ctx
        self.compute = "local_size_x" in source
        if self.compute:
            # as many groups as cover the target, each invocation BLOCK pixels wide
            lx, ly = (int(v) for v in re.findall(r"local_size_[xy] = (\d+)", source))
            block = int(re.search(r"#define BLOCK (\d+)", source).group(1))
            self.groups = (-(-w // (lx * block)), -(-h // ly), 1)
            self.prog = ctx.compute_shader(source)
        else:
            self.prog = ctx.program(vertex_shader=_VS, fragment_shader=source)
        self.prog["cInv"].value = (1.0 / w, 1.0 / h)
        self.textures = []
        self.samplers = []
        for unit, (name, spec) in enumerate(samplers.items()):
            comps, linear, address = (spec + ("clamp",))[:3]
            data = rng.random((h, w, comps), dtype=np.float32)
            tex = ctx.texture((w, h), comps, data.tobytes(), dtype="f4")
            f = moderngl.LINEAR if linear else moderngl.NEAREST
            smp = ctx.sampler(repeat_x=False, repeat_y=False, filter=(f, f), texture=tex)
            if address == "border":
                smp.border_color = (0.0, 0.0, 0.0, 0.0)
            self.prog[name].value = unit
            self.textures.append(tex)
            self.samplers.append(smp)
        # 4 components: RGBA8, as the chain's output; else float
        self.target = ctx.texture((w, h), target_comps, dtype="f1" if target_comps == 4 else "f4")
        self.fbo = ctx.framebuffer([self.target])
        self.vao = None if self.compute else ctx.vertex_array(self.prog, [])

    def ms(self) -> float:
        ctx = self.ctx
        for unit, smp in enumerate(self.samplers):
            smp.use(unit)
        if self.compute:
            self.target.bind_to_image(0, read=False, write=True)
            return finished_ms(ctx, lambda: self.prog.run(*self.groups))
        self.fbo.use()
        return finished_ms(ctx, lambda: self.vao.render(moderngl.TRIANGLES, vertices=3))

    def release(self) -> None:
        for unit, smp in enumerate(self.samplers):
            smp.clear(unit)
        for obj in [self.vao, self.fbo, self.target, self.prog] + self.samplers + self.textures:
            if obj is not None:
                obj.release()


def measure(glctx, size, question: str, repeat: int) -> dict[str, float]:
    """Median ms of each case of ``question`` on ``glctx`` (compositor.gl.context)."""
    ctx = glctx.ctx
    rng = np.random.default_rng(7)
    cases = {name: _Case(ctx, size, *spec, rng) for name, spec in QUESTIONS[question]().items()}
    try:
        # two warm-up rounds: first draws compile variants
        times = interleave({name: case.ms for name, case in cases.items()}, repeat, warmup=2,
                           alternate=False)
        return medians(times)
    finally:
        for case in cases.values():
            case.release()
        # leave the context on its home framebuffer (moderngl rebinds the
        # current one when it makes objects: a released one would fail)
        glctx.go_home()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--questions", default=",".join(QUESTIONS),
                    help="comma-separated, of: " + ", ".join(QUESTIONS))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    unknown = [q for q in args.questions.split(",") if q not in QUESTIONS]
    if unknown:
        ap.error(f"unknown question(s) {', '.join(unknown)}; known: {', '.join(QUESTIONS)}")
    w, h = (int(v) for v in args.size.split("x"))
    from compositor.gl.context import shared_context

    glctx = shared_context()
    ctx = glctx.ctx
    out = {}
    for q in args.questions.split(","):
        out[q] = measure(glctx, (w, h), q, args.repeat)
        if not args.json:
            print(f"[{q}] {ctx.info['GL_RENDERER']}, {w}x{h}, median of {args.repeat}")
            for name, ms in out[q].items():
                print(f"  {name:40s} {ms:7.2f} ms")
    if args.json:
        print(json.dumps({"size": [w, h], "repeat": args.repeat, "results": out}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
