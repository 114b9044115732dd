"""Analytic AO of simple configurations, and the Monte Carlo test the validations share.

Notation: a point with normal n; cosine-weighted directions w project
(Malley) to points (a, b) uniformly distributed on the unit disk of the
tangent plane, so "(1/pi) * integral of f(w) cos dw" is the average of f over
the disk. ``s = x / r`` is a distance to an occluding plane relative to the
radius of influence.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import integrate

from compositor.eval.reference import ambient_occlusion
from compositor.eval.shapes import bowl, quad
from compositor.scene.model import Scene


def segment_area(s: float) -> float:
    """Area of the part of the unit disk with a > s (0 <= s), closed form."""
    if s >= 1.0:
        return 0.0
    return math.acos(s) - s * math.sqrt(1.0 - s * s)


def wall_ao(s: float) -> float:
    """AO on the floor at distance x = s r from a perpendicular wall (no falloff).

    A direction occludes iff it heads for the wall (a < 0) and meets it
    within r: t = x / |a| < r, i.e. |a| > s. Occlusion = area{a < -s} / pi.
    """
    return 1.0 - segment_area(s) / math.pi


def wall_ao_falloff(s: float, falloff: str) -> float:
    """Same point with a distance falloff: a hit at t occludes by W(t/r).

    t / r = s / |a|, so AO = 1 - (1/pi) * integral over a in (s, 1) of
    W(s / a) * 2 sqrt(1 - a^2) da (the chord length at a), by quadrature.
    """
    if s >= 1.0:
        return 1.0
    weight = {"linear": lambda q: 1.0 - q, "quadratic": lambda q: 1.0 - q * q}[falloff]
    val, _ = integrate.quad(lambda a: weight(s / a) * 2.0 * math.sqrt(1.0 - a * a), s, 1.0,
                            epsabs=1e-12, epsrel=1e-12)
    return 1.0 - val / math.pi


def quadrant_overlap(s: float, q: float) -> float:
    """Area of the unit disk with a > s and b > q (s, q >= 0), by quadrature."""
    if s * s + q * q >= 1.0:
        return 0.0
    top = math.sqrt(1.0 - q * q)
    val, _ = integrate.quad(lambda a: math.sqrt(1.0 - a * a) - q, s, top,
                            epsabs=1e-12, epsrel=1e-12)
    return val


def corner_floor_ao(s: float, q: float) -> float:
    """AO on the floor at distances x = s r, z = q r from two walls meeting at a corner.

    Occluded iff the ray meets either wall within r: a < -s or b < -q (the
    first plane a ray crosses is always inside the room, so the quarter
    planes act as full planes). Inclusion-exclusion over the disk.
    """
    occl = segment_area(s) + segment_area(q) - quadrant_overlap(s, q)
    return 1.0 - occl / math.pi


def floor_and_wall(half: float) -> Scene:
    """Floor y = 0 (normal +y) and wall x = 0 (normal +x), 2*half wide, meeting at x = y = 0."""
    floor = quad("floor", (half, 0.0, 0.0), (0.0, 0.0, half), (half, 0.0, 0.0))
    wall = quad("wall", (0.0, half, 0.0), (0.0, half, 0.0), (0.0, 0.0, half))
    return Scene("floor+wall", [floor, wall])


def three_planes(half: float) -> Scene:
    """The inside corner of floor y = 0 and walls x = 0, z = 0, each a square of side 2*half."""
    floor = quad("floor", (half, 0.0, half), (0.0, 0.0, half), (half, 0.0, 0.0))
    wall_x = quad("wall_x", (0.0, half, half), (0.0, half, 0.0), (0.0, 0.0, half))
    wall_z = quad("wall_z", (half, half, 0.0), (half, 0.0, 0.0), (0.0, half, 0.0))
    return Scene("corner3", [floor, wall_x, wall_z])


def bowl_scene(radius: float = 1.0, segments: int = 256, rings: int = 128) -> Scene:
    return Scene("bowl", [bowl("bowl", (0.0, 0.0, 0.0), radius, segments, rings)])


def estimate(scene: Scene, point, normal, *, radius: float, rays: int = 256,
             replicates: int = 64, falloff: str = "none", seed: int = 7,
             geometric_normal=None) -> tuple[float, float, np.ndarray]:
    """(mean, standard error of the mean, per-replicate estimates) at one point.

    The point is repeated ``replicates`` times: each copy gets its own
    randomisation, so the copies are independent estimates and their spread
    measures the estimator's variance (not an assumed binomial one).
    """
    p = np.tile(np.asarray(point, dtype=np.float64), (replicates, 1))
    n = np.tile(np.asarray(normal, dtype=np.float64), (replicates, 1))
    g = None if geometric_normal is None else np.tile(
        np.asarray(geometric_normal, dtype=np.float64), (replicates, 1))
    ao = ambient_occlusion(scene, p, n, radius=radius, rays=rays, falloff=falloff, seed=seed,
                           geometric_normals=g, threads=1)
    return float(ao.mean()), float(ao.std(ddof=1) / math.sqrt(replicates)), ao


def assert_3_sigma(mean: float, sem: float, expected: float, bias_bound: float = 0.0,
                   max_sem: float = 0.004) -> None:
    """|mean - expected| <= 3 sigma (+ a derived bound on the geometry's own bias).

    ``max_sem`` keeps the test sharp: a noisy estimator must not pass just
    because its error bar is wide.
    """
    assert sem <= max_sem, f"standard error {sem:.2e} too large for a meaningful test"
    tol = 3.0 * sem + bias_bound + 1e-12
    assert abs(mean - expected) <= tol, (
        f"estimate {mean:.6f} vs expected {expected:.6f}: off by {abs(mean - expected):.2e}, "
        f"allowed 3 sigma = {3 * sem:.2e} + bias bound {bias_bound:.2e}")
