"""The visibility bitmask's pass now against the pass at a git revision, at
several slice counts, side by side.

    LP_NUM_THREADS=0 .venv/bin/python tests/shaders/bench_bitmask_loop.py \\
        --before REV [--size 400x300] [--repeat 21] [--slices 2,1] [--wall] [--loops]

Both variants (SSAO/VisibilityBitmask and SSAO/VisibilityBitmaskBackFaces),
each as the executor compiles it now (the counts compiled in, ``#pragma
compositor specialize``; ``--loops``: without them) and with VisibilityBitmask.glsl of
revision REV (other includes as they are now), at every slice count of
``--slices`` (8 steps a side), on bench_gtao_costs.py's scene (the analytic room
with a sphere, world radius 1, the shared sequence). It was written to
measure the removal of the unrolled default copy that ran beside the
run-time loops (issue 13), whose cost only showed at counts other than the
default. Times as bench_gtao_costs.py: the process's CPU time around a
finished pass (with ``LP_NUM_THREADS=0`` llvmpipe rasterises on this thread)
unless ``--wall``; every round runs all passes in turn, the order
alternating; medians. Not a test: nothing here asserts a speed.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from compositor.bench.clock import finished_ms  # noqa: E402
from compositor.bench.runs import interleave, medians  # noqa: E402

from bench_gtao_costs import _INCLUDE  # noqa: E402
from bench_ssao_shaders import Pass  # noqa: E402
from ssao_harness import (QUAD_VS, REPO, SHADER_DIR, Texture,  # noqa: E402
                          camera_uniforms, cpu_ms, depth_texture, normal_texture,
                          shader_source, spec_defines, with_loader_defines)
from ssao_scenes import CORNELL_CAMERA, Sphere, render, room  # noqa: E402
from ssao_techniques import BACK_FACE_SLAB, TECHNIQUES  # noqa: E402

BODY = "VisibilityBitmask.glsl"


def source_at(fragment: str, rev: str) -> str:
    """``fragment`` as compiled now, with BODY of git revision ``rev``."""
    old = subprocess.run(["git", "-C", str(REPO), "show", f"{rev}:shaders/SSAO/{BODY}"],
                         capture_output=True, text=True, check=True).stdout
    text = (SHADER_DIR / fragment).read_text()
    for _ in range(4):
        text = _INCLUDE.sub(lambda m: old if m.group(1) == BODY
                            else (SHADER_DIR / m.group(1)).read_text(), text)
    # the defines as today's loader inserts them
    return with_loader_defines(text, shader_source(fragment))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True, metavar="REV")
    ap.add_argument("--size", default="400x300")
    ap.add_argument("--repeat", type=int, default=21)
    ap.add_argument("--slices", default="2,1", help="slice counts, 8 steps a side")
    ap.add_argument("--wall", action="store_true", help="wall clock instead of CPU time")
    ap.add_argument("--loops", action="store_true",
                    help="now without the counts compiled in (the run-time loops)")
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))
    counts = [int(c) for c in args.slices.split(",")]

    from compositor.gl.context import shared_context
    ctx = shared_context().ctx
    gbuf = render(CORNELL_CAMERA, w, h, room() + [Sphere((2.0, 1.5, 1.0), 1.5)])
    z = gbuf.view_depth()
    with np.errstate(invalid="ignore"):
        back = np.where(z > 0.0, z + BACK_FACE_SLAB, 0.0).astype(np.float32)
    tex = {"sNormalDepth": normal_texture(gbuf.normal_depth), "sDepth": depth_texture(z),
           "sBackDepth": Texture(back, address="clamp")}
    passes = {}
    for name in ("VisibilityBitmask", "VisibilityBitmaskBackFaces"):
        tech = TECHNIQUES[name]
        old = source_at(tech.fragment, args.before)
        for n in counts:
            uniforms = {**camera_uniforms(CORNELL_CAMERA, w, h), **tech.params,
                        "cSequence": 1.0, "cSampleInScreenspace": 0.0,
                        "cSampleLengthWorldSpace": 1.0, "cSliceCount": float(n),
                        "cStepsPerSide": 8.0}
            # now: as the executor compiles it, the counts compiled in
            # (#pragma compositor specialize); --loops: without them
            now = shader_source(tech.fragment, None if args.loops else
                                spec_defines(cSliceCount=n, cStepsPerSide=8))
            for label, src in {"now": now, f"at {args.before}": old}.items():
                passes[(name, n, label)] = Pass(ctx, QUAD_VS, src, (w, h), tex, uniforms)
    clock = (lambda p: finished_ms(ctx, p)) if args.wall else (lambda p: cpu_ms(ctx, p))
    # two warm-up rounds (llvmpipe compiles a program on its first draws)
    ms = medians(interleave({k: (lambda p=p: clock(p)) for k, p in passes.items()},
                            args.repeat, warmup=2))
    print(f"{ctx.info['GL_RENDERER']}, {w}x{h}, {'wall clock' if args.wall else 'CPU time'}, "
          f"median of {args.repeat} rounds")
    print(f"{'technique':28s} {'count':>6s} {'now ms':>8s} {'before ms':>10s} {'now/before':>11s}"
          f" {'now / 2x8 now':>14s} {'before / 2x8 before':>20s}")
    before = f"at {args.before}"
    for name in ("VisibilityBitmask", "VisibilityBitmaskBackFaces"):
        for n in counts:
            a, b = ms[(name, n, "now")], ms[(name, n, before)]
            ref_a, ref_b = ms.get((name, 2, "now"), a), ms.get((name, 2, before), b)
            print(f"{name:28s} {n:>4d}x8 {a:8.2f} {b:10.2f} {a / b:11.2f} {a / ref_a:14.2f}"
                  f" {b / ref_b:20.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
