"""Benchmark of the seed techniques' two forms: the fast specialisation the
scripts compile (``SSAO_UNROLLED 1``) against the plain loop, side by side.

    .venv/bin/python tests/shaders/bench_ssao_forms.py [--size 800x600] [--repeat 15]
        [--before REV]

Each technique's fragment pass runs on the analytic room with a sphere, as
``bench_ssao_shaders.py`` does; ``--before REV`` adds the shader as it was at
git revision REV (its includes as they are now), to compare a change with
what it replaced. Every round runs the variants in turn (the order alternating
round by round), so a busy machine slows them alike; the figures are medians of wall clock around finished
passes (llvmpipe's timer queries do not measure its work). Not a test:
nothing here asserts a speed.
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
from ssao_harness import (KERNEL_FILES, QUAD_VS, REPO, SHADER_DIR, camera_uniforms,  # noqa: E402
                          depth_texture, kernel_texture, normal_texture, shader_source)
from ssao_scenes import CORNELL_CAMERA, Sphere, render, room  # noqa: E402
from ssao_techniques import TECHNIQUES  # noqa: E402

#: HorizonBased has one form since its plain loops measured faster (docs/ssao.md).
SEEDS = ("HemisphereMC", "Volumetric", "Crytek", "CreaseShading")
_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"\s*$', re.M)


def source_at(rev: str, fragment: str) -> str:
    """``shaders/SSAO/<fragment>`` at git revision ``rev``, its (unchanged)
    includes expanded from today's files."""
    text = subprocess.run(["git", "-C", str(REPO), "show", f"{rev}:shaders/SSAO/{fragment}"],
                          capture_output=True, text=True, check=True).stdout
    for _ in range(4):
        text = _INCLUDE.sub(lambda m: (SHADER_DIR / m.group(1)).read_text(), text)
    return text


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--before", metavar="REV", help="also time the shaders of git revision REV")
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))

    from compositor.gl.context import shared_context
    ctx = shared_context().ctx
    gbuf = render(CORNELL_CAMERA, w, h, room() + [Sphere((2.0, 1.5, 1.0), 1.5)])
    cam = camera_uniforms(CORNELL_CAMERA, w, h)
    names = (["before"] if args.before else []) + ["fast", "plain"]
    print(f"{ctx.info['GL_RENDERER']}, {w}x{h}, median of {args.repeat} rounds "
          f"(wall clock, finished)")
    print(f"{'technique':13s}" + "".join(f"{n + ' ms':>10s}" for n in names)
          + (f"{'fast/before':>12s}" if args.before else "") + f"{'plain/fast':>11s}")
    for name in SEEDS:
        tech = TECHNIQUES[name]
        tex = {"sNormalDepth": normal_texture(gbuf.normal_depth), "sDepth": depth_texture(gbuf.view_depth())}
        if tech.kernel_sampler:
            tex[tech.kernel_sampler] = kernel_texture(KERNEL_FILES[name])
        uniforms = {**cam, **tech.params}
        sources = ([source_at(args.before, tech.fragment)] if args.before else []) + [
            shader_source(tech.fragment), shader_source(tech.fragment, {"SSAO_UNROLLED": 0})]
        passes = [Pass(ctx, QUAD_VS, s, (w, h), tex, uniforms) for s in sources]
        # two warm-up rounds (llvmpipe compiles a variant on its first draws);
        # the order alternates round by round, so no variant always runs first
        ms = medians(interleave({n: (lambda p=p: finished_ms(ctx, p)) for n, p in zip(names, passes)},
                                args.repeat, warmup=2))
        line = f"{name:13s}" + "".join(f"{ms[n]:10.2f}" for n in names)
        if args.before:
            line += f"{ms['fast'] / ms['before']:12.2f}"
        print(line + f"{ms['plain'] / ms['fast']:11.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
