"""Measures of how well a sample set covers its domain (used by the report and tests).

All of them take decoded texture values, i.e. what a shader reads.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import stats

from tools.cvt import coverage_radius, uniform_disk
from tools.sampling import make_rng


def disk_halfplane_discrepancy(points: np.ndarray, directions: int = 90,
                               offsets: int = 41) -> float:
    """max |fraction of points in H - area fraction of H| over half-planes
    H = {p . u > t} of the unit disk (uniform measure): a discrepancy that sees
    holes and clumps at every scale down to the step of ``t``."""
    pts = np.asarray(points, dtype=np.float64)
    ang = (np.arange(directions) + 0.5) * (math.pi / directions)
    u = np.stack([np.cos(ang), np.sin(ang)], axis=-1)               # (D, 2)
    t = np.linspace(-1.0, 1.0, offsets)[1:-1]                        # (T,)
    proj = pts @ u.T                                                 # (N, D)
    frac = (proj[:, :, None] > t[None, None, :]).mean(axis=0)        # (D, T)
    area = (np.arccos(t) - t * np.sqrt(1.0 - t * t)) / math.pi       # disk area beyond t
    return float(np.max(np.abs(frac - area[None, :])))


def sphere_cap_discrepancy(directions: np.ndarray, caps: int = 400,
                           seed: int = 12345) -> float:
    """max |fraction in cap - cap area fraction| over spherical caps of random
    axes and all sizes (uniform measure on the sphere)."""
    d = np.asarray(directions, dtype=np.float64)
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    rng = make_rng(seed)
    z = 2.0 * rng.random(caps) - 1.0
    phi = 2.0 * math.pi * rng.random(caps)
    rho = np.sqrt(1.0 - z * z)
    axes = np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=-1)
    c = np.linspace(-1.0, 1.0, 41)[1:-1]
    frac = ((d @ axes.T)[:, :, None] > c[None, None, :]).mean(axis=0)
    area = (1.0 - c) / 2.0
    return float(np.max(np.abs(frac - area[None, :])))


def ks_uniform(values: np.ndarray) -> float:
    """Kolmogorov-Smirnov distance of values from U(0, 1)."""
    return float(stats.kstest(np.asarray(values, dtype=np.float64).ravel(), "uniform").statistic)


def random_disk_baseline(n: int, trials: int = 200, seed: int = 777) -> dict[str, float]:
    """Median discrepancy and coverage radius of ``n`` independent uniform disk points."""
    rng = make_rng(seed)
    disc, cover = [], []
    for _ in range(trials):
        p = uniform_disk(rng, n)
        disc.append(disk_halfplane_discrepancy(p))
        cover.append(coverage_radius(p, resolution=128))
    return {"discrepancy": float(np.median(disc)), "coverage": float(np.median(cover)),
            "discrepancy_p05": float(np.percentile(disc, 5)),
            "coverage_p05": float(np.percentile(cover, 5))}
