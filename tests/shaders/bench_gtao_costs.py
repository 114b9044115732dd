"""Where GTAO's pass spends its time on llvmpipe: the pass against ablations of
it, side by side.

    LP_NUM_THREADS=0 .venv/bin/python tests/shaders/bench_gtao_costs.py \\
        [--size 400x300] [--repeat 21] [--set cSliceCount=1] [--before REV] [--wall]
        [--no-ablations] [--forms]

Each variant is GTAOFP.glsl as the executor compiles it (includes expanded)
with one part cut out, run on the analytic room with a sphere
(``bench_ssao_shaders.py``'s scene, world radius 1, the shared sequence):

- ``pass``: the shader as the executor compiles it: the counts (the
  material's, or ``--set``'s) compiled in, the march written out;
- ``loop path``: the shader without them (OGRE's path: run-time loops);
  the ablations below cut this one;
- ``--forms``: ``all written out`` (every slice and step) and ``constant
  loops`` (no slice written out), GTAOFP.glsl's other forms of the compiled
  counts;
- ``fetch floor``: the march keeps its step positions and both fetches per
  step (depth and normal) and drops every other operation of the step;
- ``depth fetch only`` / ``no fetch``: the same with the normal fetch, then
  both, left out (their differences are the fetches' costs);
- ``no plane edge``: without following a plane to r (sideHorizon's edge);
- ``pixel-centre points``: a step's point at its pixel centre, not on the
  step's exact ray (slicePoint's plane; the normal is still fetched);
- ``bare horizon``: horizonOf reduced to a max of the offset.

``--before REV`` adds GTAOFP.glsl and SSAOSlices.glsl of git revision REV (other
includes as they are now); REV's shaders must read the G-buffer through the
decode API (cae388e and later), or they read today's surfaces wrongly, and
cheaply. Times are the process's CPU time around a
finished pass unless ``--wall``: with ``LP_NUM_THREADS=0`` llvmpipe
rasterises on this thread, so the figure is the pass's work, which other
processes' load moves far less than a wall clock. Every round runs the
variants in turn, the order alternating; medians. Not a test: nothing here
asserts a speed, and an ablation's picture is wrong by design.
"""
from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from compositor.bench.clock import finished_ms  # noqa: E402
from compositor.bench.runs import interleave, medians  # noqa: E402

from bench_ssao_shaders import Pass  # noqa: E402
from ssao_harness import (QUAD_VS, REPO, SHADER_DIR, camera_uniforms,  # noqa: E402
                          cpu_ms, depth_texture, normal_texture, shader_source, spec_defines,
                          with_loader_defines)
from ssao_scenes import CORNELL_CAMERA, Sphere, render, room  # noqa: E402
from ssao_techniques import TECHNIQUES  # noqa: E402

_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"\s*$', re.M)

#: The march of the fetch floors: step positions and fetches as sideHorizon's.
_FLOOR_MARCH = """{
    float hc = lowCos;
    float invSteps = 1.0 / float(steps);
    for (int j = 0; j < steps; ++j) {
        float t = (float(j) + gJitter) * invSteps;
        float s = t * (1.0 - gQuad + gQuad * t);
        vec2 pos = gl_FragCoord.xy + f.dir * (side * (s * gSRadiusPx + 1.3));
        vec2 uv = (floor(pos) + 0.5) * gInvViewport;
        FETCHES
        hc = max(hc, (zq + ns.x + ns.y + ns.z) * 1e-9);
    }
    return hc;
}

"""
_FETCHES = {
    "fetch floor": "float zq = gbufferViewDepth(uv); vec3 ns = gbufferNormal(uv);",
    "depth fetch only": "float zq = gbufferViewDepth(uv); vec3 ns = vec3(0.0);",
    "no fetch": "float zq = uv.x; vec3 ns = uv.xyx;",
}


def _cut(src: str, start: str, end: str, what: str) -> tuple[int, int]:
    """Indices of ``start`` and ``end`` in ``src``; a shader that no longer has
    them fails naming the ablation (the bench follows the shader's text)."""
    a, b = src.find(start), src.find(end)
    if a < 0 or b < 0:
        raise SystemExit(f"bench_gtao_costs: GTAOFP.glsl changed, '{what}' cannot be cut out "
                         f"(looked for {start!r} and {end!r})")
    return a, b


def variants(src: str) -> dict[str, str]:
    """The loop path and its ablations, by name (``src``: without the counts
    compiled in)."""
    out = {"loop path": src}
    a, b = _cut(src, "float sideHorizon(", "// The slice's visibility from its two horizon",
                "fetch floor")
    a = src.index("{", a)
    for name, fetches in _FETCHES.items():
        out[name] = src[:a] + _FLOOR_MARCH.replace("FETCHES", fetches) + src[b:]
    a, b = _cut(src, "    // the plane between the previous step and this one",
                "    m.prevN = ns;\n}", "no plane edge")
    cut = src[:a] + src[b + len("    m.prevN = ns;\n"):]
    end = "    return max(m.hc, horizonOf(f, m.edgeIn + lam * e, m.edgeOk, lowCos));"
    a, b = _cut(cut, "    // |edgeIn + lam e| = r", end, "no plane edge")
    out["no plane edge"] = cut[:a] + "    return m.hc;\n" + cut[b + len(end):]
    plane = "return vec4(plane ? ray * lam : s, validDepth(zq) ? 1.0 : 0.0);"
    _cut(src, plane, plane, "pixel-centre points")
    # ns stays used, so the normal fetch stays
    out["pixel-centre points"] = src.replace(
        plane, "return vec4(s + ns * 1.0e-20, validDepth(zq) ? 1.0 : 0.0);")
    a, b = _cut(src, "float horizonOf(", "// One side's march", "bare horizon")
    a = src.index("{", a)
    out["bare horizon"] = (src[:a] + "{ return max(lowCos, (delta.x + delta.y + delta.z)"
                           " * valid * 1.0e-6); }\n\n" + src[b:])
    return out


def source_at(rev: str) -> str:
    """GTAOFP.glsl with SSAOSlices.glsl of git revision ``rev``, the other
    includes from today's files, through today's define insertion."""
    def at(name: str) -> str:
        return subprocess.run(["git", "-C", str(REPO), "show", f"{rev}:shaders/SSAO/{name}"],
                              capture_output=True, text=True, check=True).stdout
    old = {"GTAOFP.glsl": at("GTAOFP.glsl"), "SSAOSlices.glsl": at("SSAOSlices.glsl")}
    text = old["GTAOFP.glsl"]
    for _ in range(4):
        text = _INCLUDE.sub(lambda m: old.get(m.group(1)) or (SHADER_DIR / m.group(1)).read_text(),
                            text)
    # the defines as today's loader inserts them
    return with_loader_defines(text, shader_source("GTAOFP.glsl"))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="400x300")
    ap.add_argument("--repeat", type=int, default=21)
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="a uniform over the material's (cSliceCount=1, cSequence=0, ...)")
    ap.add_argument("--before", metavar="REV", help="also time GTAO as it was at git revision REV")
    ap.add_argument("--wall", action="store_true", help="wall clock instead of CPU time")
    ap.add_argument("--no-ablations", action="store_true",
                    help="only the pass, the loop path (and --before, --forms)")
    ap.add_argument("--forms", action="store_true",
                    help="also the counts compiled in with every step and slice written out, "
                         "and with both as loops of constant count")
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))

    from compositor.gl.context import shared_context
    ctx = shared_context().ctx
    gbuf = render(CORNELL_CAMERA, w, h, room() + [Sphere((2.0, 1.5, 1.0), 1.5)])
    tech = TECHNIQUES["GTAO"]
    tex = {"sNormalDepth": normal_texture(gbuf.normal_depth),
           "sDepth": depth_texture(gbuf.view_depth())}
    uniforms = {**camera_uniforms(CORNELL_CAMERA, w, h), **tech.params, "cSequence": 1.0,
                "cSampleInScreenspace": 0.0, "cSampleLengthWorldSpace": 1.0}
    for item in args.set:
        name, _, value = item.partition("=")
        uniforms[name] = float(value)
    # the pass as the executor compiles it: the counts (the material's, or
    # --set's) compiled in (#pragma compositor specialize), the march written
    # out; the ablations cut the loop path, which runs without the defines
    counts = {n: uniforms[n] for n in ("cSliceCount", "cStepsPerSide")}
    sources = {"pass": shader_source(tech.fragment, spec_defines(**counts))}
    if not args.no_ablations:
        sources.update(variants(shader_source(tech.fragment)))
    else:
        sources["loop path"] = shader_source(tech.fragment)
    if args.forms:
        # the specialised path's other forms (GTAOFP.glsl's knobs)
        spec = spec_defines(**counts)
        sources["all written out"] = shader_source(tech.fragment, {
            **spec, "GTAO_MAX_WRITTEN_STEPS": 32, "GTAO_MAX_WRITTEN_SLICES": 16})
        sources["constant loops"] = shader_source(tech.fragment, {
            **spec, "GTAO_MAX_WRITTEN_STEPS": 0, "GTAO_MAX_WRITTEN_SLICES": 0})
    if args.before:
        sources[f"at {args.before}"] = source_at(args.before)
    passes = {n: Pass(ctx, QUAD_VS, s, (w, h), tex, uniforms) for n, s in sources.items()}
    clock = (lambda p: finished_ms(ctx, p)) if args.wall else (lambda p: cpu_ms(ctx, p))
    # two warm-up rounds (llvmpipe compiles a variant on its first draws)
    ms = medians(interleave({n: (lambda p=p: clock(p)) for n, p in passes.items()},
                            args.repeat, warmup=2))
    print(f"{ctx.info['GL_RENDERER']}, GTAO {w}x{h}, {'wall clock' if args.wall else 'CPU time'}"
          f", median of {args.repeat} rounds; uniforms {args.set or 'as the material'}")
    print(f"{'variant':22s} {'ms':>8s} {'/ pass':>7s}")
    for n in sources:
        print(f"{n:22s} {ms[n]:8.2f} {ms[n] / ms['pass']:7.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
