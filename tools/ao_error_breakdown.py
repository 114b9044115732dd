#!/usr/bin/env python3
"""Where a chain's error against the reference lies, and what filtering costs.

Prints, for one chain on one scene and radius: its PSNR and the screen-space
limit's (constant thickness), the share of its squared error and its mean
signed error in open, middle and dark pixels of the reference, and the PSNR
of the reference itself box-filtered 4x4 (the bound that a technique needing
a 4x4 filter cannot pass by much).

    .venv/bin/python tools/ao_error_breakdown.py --sample cornell --radius 1 \\
        [--chain SSAO/GTAO/EdgeAwareFilter] [--size 400x300] [--rays 256] [--thickness 1]
"""
from __future__ import annotations

import argparse

import numpy as np


def _psnr(a: np.ndarray, ref: np.ndarray, m: np.ndarray) -> float:
    return float(-20.0 * np.log10(np.sqrt(np.mean((a[m] - ref[m]) ** 2))))


def main(argv: list[str] | None = None) -> int:
    from scipy.ndimage import uniform_filter

    from compositor import Resources
    from compositor.commands._common import parse_size
    from compositor.eval.limit import LIMIT_CHAIN
    from compositor.eval.reference import bake_reference
    from compositor.scene.presets import load_sample

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sample", default="cornell")
    p.add_argument("--radius", type=float, default=1.0)
    p.add_argument("--chain", default="SSAO/GTAO/EdgeAwareFilter")
    p.add_argument("--size", default="400x300")
    p.add_argument("--rays", type=int, default=256)
    p.add_argument("--thickness", type=float, default=1.0, help="the limit's, of r")
    args = p.parse_args(argv)
    size = parse_size(args.size)
    scene = load_sample(args.sample)
    ref = bake_reference(scene, size, args.radius, args.rays).ao
    m = np.isfinite(ref)
    with Resources.from_cfg() as res:
        def render(chain: str, **params: float) -> np.ndarray:
            with res.compile(chain, size) as g:
                g.set_param("cSampleInScreenspace", 0.0)
                g.set_param("cSampleLengthWorldSpace", args.radius)
                for k, v in params.items():
                    g.set_param(k, v)
                return g.render(scene).image[..., 0].copy()

        a = render(args.chain)
        lim = render(LIMIT_CHAIN, cMarchThickness=args.thickness)
    e = a - ref
    total = float(np.sum(e[m] ** 2))
    print(f"{args.sample}, r = {args.radius:g}, {size[0]}x{size[1]}, {args.rays} rays")
    print(f"{args.chain}: {_psnr(a, ref, m):.2f} dB; limit (t = {args.thickness:g}r): "
          f"{_psnr(lim, ref, m):.2f} dB")
    for name, sel in (("open (ref > 0.98)", m & (ref > 0.98)),
                      ("middle", m & (ref <= 0.98) & (ref > 0.8)),
                      ("dark (ref <= 0.8)", m & (ref <= 0.8))):
        print(f"  {name:18s} {sel.sum() / m.sum():6.1%} of pixels, "
              f"{np.sum(e[sel] ** 2) / total:6.1%} of squared error, mean error "
              f"{e[sel].mean():+.4f}")
    blurred = uniform_filter(np.where(m, ref, 1.0), 4)
    print(f"the reference box-filtered 4x4: {_psnr(blurred, ref, m):.2f} dB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
