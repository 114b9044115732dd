"""Where SSAO/Post/EdgeAwareFilter's pass spends its time on llvmpipe: the
pass against ablations of its 25 taps, side by side.

    LP_NUM_THREADS=0 .venv/bin/python tests/shaders/bench_edge_filter_costs.py \\
        [--size 400x300] [--repeat 21] [--set cRadiusTolerance=0] [--before REV] \\
        [--separable] [--wall] [--only pass,...]

Each variant is EdgeAwareFilterFP.glsl (``--separable``: one pass of
EdgeAwareFilterSeparableFP.glsl, the horizontal) as the executor compiles it
(includes expanded) with one piece of every tap cut out, on the analytic
room with a sphere (``bench_gtao_costs.py``'s scene) filtering GTAO 2 x 8
(shared sequence, world radius 1, the material's filter options):

- ``pass``: the shader as it is;
- ``no depth fetch`` / ``no occlusion fetch`` / ``no normal fetch``: the
  tap's fetch replaced by a value made from its uv (the normal's decode goes
  with its fetch); ``no octahedral decode``: the normal fetched, its decode
  replaced by the raw pair;
- ``no plane distance``: the depth edge's weight taken as the box weight;
- ``no radius edge`` / ``no normal edge``: the edge's term dropped (the
  normal's fetch goes with it);
- ``no moments``: the gradient fit's sums left out (and the fit);
- ``no guards``: the taps' NaN selects left out;
- ``fetch floor``: the fetches (or the 2D filter's gathers) of every tap
  and a sum of them.

``--before REV`` adds the shader (and SSAOEdgeAware.glsl, SSAOBilateral.glsl,
SSAOOctahedral.glsl) of git revision REV, the other includes as they are now.
Times are the process's CPU time around a finished pass unless ``--wall``:
with ``LP_NUM_THREADS=0`` llvmpipe rasterises on this thread, so the figure
is the pass's work, which other processes' load moves far less than a wall
clock. Every round runs the variants in turn, the order alternating;
medians. Not a test: nothing here asserts a speed, and an ablation's
picture is wrong by design. An ablation whose text the shader no longer has
is reported and skipped (the bench follows the shader's text).
"""
from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from compositor.bench.runs import interleave, medians  # noqa: E402
from compositor.bench.clock import finished_ms  # noqa: E402

from bench_ssao_shaders import Pass  # noqa: E402
from ssao_harness import (QUAD_VS, REPO, SHADER_DIR, Texture, camera_uniforms,  # noqa: E402
                          cpu_ms, depth_texture, normal_texture, shader_source,
                          with_loader_defines)
from ssao_scenes import CORNELL_CAMERA, Sphere, render, room  # noqa: E402
from ssao_techniques import (FILTER_DEFAULTS, material_params, material_vector,  # noqa: E402
                             run_technique)

_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"\s*$', re.M)
_OWN = ("SSAOEdgeAware.glsl", "SSAOBilateral.glsl", "SSAOOctahedral.glsl", "SSAOSurface.glsl",
        "SSAOSurfaceDepth.glsl")

#: ablation -> the (old, new) replacements in the expanded source; every
#: ``old`` must occur in the shader's text (the tap's macro) for it to run
ABLATIONS: dict[str, list[tuple[str, str]]] = {
    "no depth fetch": [("float zs = gbufferViewDepth(uv);", "float zs = 5.0 + uv.x;"),
                       ("vec4 z4 = gbufferViewDepthGather(CORNER(x0, y0));",
                        "vec4 z4 = 5.0 + CORNER(x0, y0).xyxy;")],
    "no occlusion fetch": [("float a = textureLod(sOcclusion, uv, 0.0).r;", "float a = uv.y;"),
                           ("vec4 a4 = textureGather(sOcclusion, CORNER(x0, y0));",
                            "vec4 a4 = CORNER(x0, y0).yxyx;")],
    "no normal fetch": [("vec3 ns = gbufferNormal(uv);", "vec3 ns = vec3(uv, 0.7);"),
                        ("vec3 ns = gbufferNormalUnnormalised(uv);", "vec3 ns = vec3(uv, 0.7);"),
                        ("mat4x3 n4 = gbufferNormalsGather(CORNER(x0, y0));",
                         "vec2 q4 = CORNER(x0, y0); "
                         "mat4x3 n4 = mat4x3(q4.xyx, q4.yxy, q4.xxy, q4.yyx);")],
    # the decode's arithmetic: the stored pair taken as the normal's x and y
    "no octahedral decode": [("return octDecode(", "return vec3(0.7, "),
                             ("return octDecodeUnnormalised(", "return vec3(0.7, "),
                             ("octDecodeUnnormalised(vec2(", "vec3(0.7, vec2(")],
    "no plane distance": [("clamp(1.25 - dz * invTol, 0.0, 1.0)", "1.0")],
    "no radius edge": [("if (useRadius)", "if (false)"), ("w *= useRadius ?", "w *= false ?")],
    "no normal edge": [("if (useNormals)", "if (false)"), ("(useNormals && n2", "(false && n2")],
    "no moments": [("mx += w * o.x; my += w * o.y; mxx += w * o.x * o.x; myy += w * o.y * o.y; "
                    "\\\n        mxy += w * o.x * o.y; ax += w * a * o.x; ay += w * a * o.y;", ""),
                   ("if (gc > 0.0 && validDepth(zc) && wsum > 0.0)", "if (false)"),
                   # the column and row sums: only the mean's kept
                   ("cw[int(dx) + 2] += w; cwa[int(dx) + 2] += wa; rw[int(dy) + 2] += w; "
                    "rwa[int(dy) + 2] += wa;", "cw[2] += w; cwa[2] += wa;"),
                   ("mxy += w * o.x * o.y;", ""),
                   # the separable form's
                   ("mx += w * (t); mxx += w * (t) * (t); ax += w * a * (t);", ""),
                   ("ao = fits ?", "ao = false ?")],
    "no guards": [("w = isnan(w) ? 0.0 : w;", ""), ("w *= isnan(wr) ? 0.0 : wr;", "w *= wr;"),
                  ("&& !isnan(wn)", ""), ("a = isnan(a) ? 1.0 : a;", ""),
                  ("(isnan(wr) ? 0.0 : wr)", "wr")],
}
#: the fetch floor's tap: the fetches of the tap (the 2D filter's come from
#: its quads' gathers, which stay) and a sum of them
_FLOOR_TAP = """#define TAP(ARGS) { FETCHES \\
        sum += a + 1.0e-9 * (zs + ns.x + ns.y + ns.z); wsum += 1.0; }
"""
_FLOOR_FETCHES = ("vec2 o = dir * (t); vec2 uv = uv0 + o * gInvViewport; "
                  "float zs = gbufferViewDepth(uv); vec3 ns = gbufferNormalUnnormalised(uv); "
                  "float a = textureLod(sOcclusion, uv, 0.0).r;")
_TAP = re.compile(r"^#define TAP\((.*?)\) \{(?:.*\\\n)*.*\n", re.M)


def ablate(src: str, edits: list[tuple[str, str]]) -> str | None:
    """``src`` with the edits that apply; None when none of them does."""
    hit = False
    for old, new in edits:
        if old in src:
            src, hit = src.replace(old, new), True
    return src if hit else None


def variants(src: str) -> dict[str, str]:
    out = {"pass": src}
    for name, edits in ABLATIONS.items():
        v = ablate(src, edits)
        if v is None:
            print(f"bench_edge_filter_costs: '{name}' does not apply to this shader's text",
                  file=sys.stderr)
        else:
            out[name] = v
    m = _TAP.search(src)
    if m:
        args = m.group(1)
        fetches = "" if "zs" in args else _FLOOR_FETCHES
        floor = _FLOOR_TAP.replace("ARGS", args).replace("FETCHES", fetches)
        if "cw[int(dx) + 2]" in src:
            # the 2D filter's sums are its column sums
            floor = floor.replace("wsum += ", "cw[2] += ").replace(" sum += ", " cwa[2] += ")
        out["fetch floor"] = src[:m.start()] + floor + src[m.end():]
    return out


def source_at(rev: str, file: str) -> str:
    """``file`` with its own includes (_OWN) of git revision ``rev``, the
    others from today's files, through today's define insertion."""
    def at(name: str) -> str:
        return subprocess.run(["git", "-C", str(REPO), "show", f"{rev}:shaders/SSAO/{name}"],
                              capture_output=True, text=True, check=True).stdout
    old = {name: at(name) for name in (file,) + _OWN}
    text = old[file]
    for _ in range(4):
        text = _INCLUDE.sub(lambda m: old.get(m.group(1)) or (SHADER_DIR / m.group(1)).read_text(),
                            text)
    # the defines as today's loader inserts them
    return with_loader_defines(text, shader_source(file))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="400x300")
    ap.add_argument("--repeat", type=int, default=21)
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="a filter uniform over the material's (cRadiusTolerance=0, ...)")
    ap.add_argument("--before", action="append", default=[], metavar="REV",
                    help="also time the filter as it was at git revision REV")
    ap.add_argument("--separable", action="store_true",
                    help="the separable form's horizontal pass instead of the 2D filter")
    ap.add_argument("--only", help="comma-separated variants to run (default: all)")
    ap.add_argument("--wall", action="store_true", help="wall clock instead of CPU time")
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))

    from compositor.gl.context import shared_context
    from ssao_harness import ShaderRunner
    ctx = shared_context().ctx
    gbuf = render(CORNELL_CAMERA, w, h, room() + [Sphere((2.0, 1.5, 1.0), 1.5)])
    ao = run_technique(ShaderRunner(ctx), "GTAO", gbuf, cSequence=1.0,
                       cSampleInScreenspace=0.0, cSampleLengthWorldSpace=1.0)
    tex = {"sOcclusion": Texture(ao.astype("float32"), address="clamp"),
           "sNormalDepth": normal_texture(gbuf.normal_depth),
           "sDepth": depth_texture(gbuf.view_depth())}
    if args.separable:
        file, name = "EdgeAwareFilterSeparableFP.glsl", "SSAO/Post/EdgeAwareFilterSeparable/X"
        params = {**material_params(name), "cDirection": material_vector(name, "cDirection")}
    else:
        file, params = "EdgeAwareFilterFP.glsl", dict(FILTER_DEFAULTS["EdgeAwareFilter"])
    uniforms = {**camera_uniforms(CORNELL_CAMERA, w, h), **params,
                "cSampleInScreenspace": 0.0, "cSampleLengthWorldSpace": 1.0}
    for item in args.set:
        key, _, value = item.partition("=")
        uniforms[key] = float(value)
    sources = variants(shader_source(file))
    for rev in args.before:
        sources[f"at {rev}"] = source_at(rev, file)
    if args.only:
        keep = args.only.split(",")
        sources = {n: s for n, s in sources.items() if n in keep or n.startswith("at ")}
    passes = {n: Pass(ctx, QUAD_VS, s, (w, h), tex, uniforms) for n, s in sources.items()}
    clock = (lambda p: finished_ms(ctx, p)) if args.wall else (lambda p: cpu_ms(ctx, p))
    # two warm-up rounds (llvmpipe compiles a variant on its first draws)
    ms = medians(interleave({n: (lambda p=p: clock(p)) for n, p in passes.items()},
                            args.repeat, warmup=2))
    base = ms.get("pass") or next(iter(ms.values()))
    print(f"{ctx.info['GL_RENDERER']}, {file} {w}x{h} on GTAO 2x8, "
          f"{'wall clock' if args.wall else 'CPU time'}, median of {args.repeat} rounds; "
          f"uniforms {args.set or 'as the material'}")
    print(f"{'variant':22s} {'ms':>8s} {'/ pass':>7s}")
    for n in sources:
        print(f"{n:22s} {ms[n]:8.2f} {ms[n] / base:7.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
