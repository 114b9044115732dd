"""The reference baker against analytic AO, within Monte Carlo error.

Each test estimates AO at one point from 64 independent randomisations of
256 rays (see ``eval_analytic.estimate``) and requires the mean to be within
3 standard errors of the analytic value; the standard error is measured from
the replicates' spread. Where the test geometry itself is only an
approximation (a tessellated bowl), the bound of its bias is derived and
added. Every expected value is derived in the test's docstring.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from eval_analytic import (assert_3_sigma, bowl_scene, corner_floor_ao, estimate, floor_and_wall,
                           three_planes, wall_ao, wall_ao_falloff)

from compositor.errors import UsageError
from compositor.eval.raycast import RayScene
from compositor.eval.reference import DEFAULT_OFFSET, ambient_occlusion
from compositor.eval.shapes import box, quad
from compositor.scene.model import Scene

UP = (0.0, 1.0, 0.0)


# -- the open plane --------------------------------------------------------------------
@pytest.mark.parametrize("radius", [0.01, 1.0, 1e4, 1e30, math.inf])
def test_open_plane_is_fully_unoccluded(radius):
    """AO = 1 exactly on an open plane, for any radius.

    Nothing lies above the plane, so V(p, w) = 1 for every w in the upper
    hemisphere and AO = (1/pi) * integral of cos = 1. Every single estimate
    must be exactly 1 (no self-intersection, however large tfar is).
    """
    scene = Scene("plane", [quad("floor", (0, 0, 0), (0, 0, 50), (50, 0, 0))])
    pts = np.random.default_rng(3).uniform(-49, 49, size=(200, 3)) * [1, 0, 1]
    ao = ambient_occlusion(scene, pts, np.tile(UP, (200, 1)), radius=radius, rays=64)
    assert np.all(ao == 1.0)


# -- the floor beside a wall -----------------------------------------------------------
@pytest.mark.parametrize("s", [0.02, 0.1, 0.3, 0.5, 0.8, 0.99])
def test_floor_beside_an_infinite_wall(s):
    """A point on the floor at distance x = s r from a perpendicular wall.

    With n = +y, cosine-weighted directions project uniformly onto the unit
    disk (a, b) = (w_x, w_z). A ray heads for the wall when a < 0 and meets
    it at t = x / |a|; it is occluded when t < r, i.e. |a| > s. Occlusion is
    the disk segment's area over the disk's:

        AO = 1 - (acos(s) - s sqrt(1 - s^2)) / pi.

    The wall is a square of side 8r centred on the foot of the point, so
    every ray of length r that heads for the plane meets the finite wall
    (the finite size does not matter).
    """
    r = 1.0
    scene = floor_and_wall(half=4.0 * r)
    mean, sem, _ = estimate(scene, (s * r, 0.0, 0.0), UP, radius=r)
    assert_3_sigma(mean, sem, wall_ao(s))


def test_floor_beyond_the_radius_sees_no_wall():
    """x > r: no ray of length r reaches the wall, so AO = 1 exactly."""
    mean, sem, ao = estimate(floor_and_wall(4.0), (1.2, 0.0, 0.0), UP, radius=1.0)
    assert np.all(ao == 1.0)


@pytest.mark.parametrize("falloff", ["linear", "quadratic"])
@pytest.mark.parametrize("s", [0.1, 0.4, 0.7])
def test_floor_beside_a_wall_with_falloff(s, falloff):
    """The wall case with a distance falloff W(t/r): W = 1 - q (linear), 1 - q^2 (quadratic).

    A ray at disk coordinate a < -s hits at t / r = s / |a|, so

        AO = 1 - (1/pi) * integral_s^1 W(s/a) 2 sqrt(1 - a^2) da,

    2 sqrt(1 - a^2) being the chord of the disk at a; evaluated by
    quadrature (scipy.integrate.quad, 1e-12 tolerance).
    """
    mean, sem, _ = estimate(floor_and_wall(4.0), (s, 0.0, 0.0), UP, radius=1.0,
                            falloff=falloff)
    assert_3_sigma(mean, sem, wall_ao_falloff(s, falloff))


def test_falloff_weights_are_ordered():
    """Linear W(q) = 1 - q <= quadratic W = 1 - q^2 <= none W = 1,
    so AO_none <= AO_quadratic <= AO_linear."""
    scene = floor_and_wall(4.0)
    vals = {f: estimate(scene, (0.3, 0, 0), UP, radius=1.0, falloff=f)[0]
            for f in ("none", "quadratic", "linear")}
    assert vals["none"] < vals["quadratic"] < vals["linear"] < 1.0


# -- inside corners --------------------------------------------------------------------
def test_crease_of_two_perpendicular_planes():
    """The crease point of floor (y = 0) and wall (x = 0), n = (1, 1, 0)/sqrt(2).

    With r far larger than the origin's lift, exactly the directions of the
    open quarter-space Q = {w_x > 0, w_y > 0} escape; Q lies inside the
    hemisphere of n (n.w = (w_x + w_y)/sqrt 2 > 0 there), so

        AO = (1/pi) integral_Q n.w dw = (1/(pi sqrt 2)) (I_x + I_y),

    I_x = integral_Q w_x dw. The hemisphere {w_x > 0} has integral of w_x
    equal to pi, and Q is its half with w_y > 0, which by the w_y -> -w_y
    symmetry carries half of it: I_x = pi/2 = I_y. So AO = 1/sqrt(2).
    Rays that graze a plane so closely that they reach it only beyond r
    (|w_x| < lift / r) are a fraction of about 1e-7 here.
    """
    n = np.array([1.0, 1.0, 0.0]) / math.sqrt(2.0)
    mean, sem, _ = estimate(floor_and_wall(50.0), (0.0, 0.0, 0.0), n, radius=10.0)
    assert_3_sigma(mean, sem, 1.0 / math.sqrt(2.0))


def test_corner_of_three_perpendicular_planes():
    """The corner of floor and two walls, n = (1, 1, 1)/sqrt(3).

    The open octant O = {w_x, w_y, w_z > 0} lies inside n's hemisphere.
    integral_O w_x dw: the hemisphere {w_x > 0} (integral pi) splits into
    four congruent quarters by the signs of w_y and w_z, so it is pi/4, and
    the same for w_y, w_z. AO = (1/(pi sqrt 3)) * 3 pi/4 = sqrt(3)/4.
    """
    n = np.ones(3) / math.sqrt(3.0)
    mean, sem, _ = estimate(three_planes(50.0), (0.0, 0.0, 0.0), n, radius=10.0)
    assert_3_sigma(mean, sem, math.sqrt(3.0) / 4.0)


@pytest.mark.parametrize("s,q", [(0.2, 0.2), (0.1, 0.5), (0.6, 0.7), (0.3, 1.5)])
def test_floor_near_the_corner_of_three_planes(s, q):
    """The floor at distances x = s r, z = q r from the two walls, n = +y.

    On the projected disk the ray is occluded iff a < -s (wall x = 0 within
    r) or b < -q (wall z = 0 within r); the first plane a ray crosses is
    inside the room, so the quarter planes act as full ones. By inclusion-
    exclusion, occlusion = [A(s) + A(q) - I(s, q)] / pi with the segment area
    A(s) = acos(s) - s sqrt(1 - s^2) and the overlap
    I(s, q) = integral_s^sqrt(1-q^2) (sqrt(1 - a^2) - q) da (quadrature).
    """
    mean, sem, _ = estimate(three_planes(6.0), (s, 0.0, q), UP, radius=1.0)
    assert_3_sigma(mean, sem, corner_floor_ao(s, q))


# -- the hemispherical bowl --------------------------------------------------------------
def _bowl_sagitta(radius: float, rings: int, segments: int) -> float:
    """How far inside the sphere the bowl's flat facets reach, at most.

    A facet spans at most pi/(2 rings) of latitude and 2 pi/segments of
    longitude; its plane is within R (1 - cos(half its angular diagonal)) of
    the sphere.
    """
    half = 0.5 * math.hypot(math.pi / (2 * rings), 2 * math.pi / segments)
    return radius * (1.0 - math.cos(half))


@pytest.mark.parametrize("r_over_R", [0.5, 1.0, 1.3, math.inf])
def test_bottom_of_a_hemispherical_bowl(r_over_R):
    """The bottom of a hemispherical bowl of radius R (rim at the centre's height), n = up.

    From the bottom point, a direction at angle theta to the axis (mu =
    cos theta) runs along a chord of length 2 R mu; it leaves through the
    opening when it reaches the rim's height R first: 2 R mu^2 >= R, i.e.
    mu >= 1/sqrt(2). Otherwise it meets the bowl at t = 2 R mu, within r
    when mu < r/(2R). So the occluded directions are mu < m with
    m = min(1/sqrt 2, r/(2R)), and

        AO = 1 - (1/pi) 2 pi integral_0^m mu dmu = 1 - m^2

    (3/4 at r = R, 1/2 for r = inf). Facets lie up to the sagitta delta
    inside the sphere; that shortens chords by at most about delta/mu and
    moves the boundary m by at most delta/(2 R m), so AO by at most
    2 m * delta/(2 R m) = delta/R, which is added as the bias bound.
    """
    R, rings, segments = 1.0, 128, 256
    scene = bowl_scene(R, segments, rings)
    r = r_over_R * R
    m = min(1.0 / math.sqrt(2.0), r / (2.0 * R))
    mean, sem, _ = estimate(scene, (0.0, -R, 0.0), UP, radius=r)
    assert_3_sigma(mean, sem, 1.0 - m * m, bias_bound=_bowl_sagitta(R, rings, segments) / R)


@pytest.mark.parametrize("r_over_R,expected", [(0.99, 1.0), (1.01, 0.0), (1e30, 0.0)])
def test_centre_of_a_bowl_sees_it_at_distance_R(r_over_R, expected):
    """At the sphere's centre looking into the bowl (n = down), every ray meets it at t = R.

    (Within the facets' sagitta, 3e-5 R here.) So V = 1 for every ray when
    r < R - sagitta and V = 0 for every ray when r > R: the estimate is
    exactly 1 or 0, a direct check that tfar is the radius.
    """
    scene = bowl_scene(1.0)
    _, _, ao = estimate(scene, (0.0, 0.0, 0.0), (0.0, -1.0, 0.0), radius=r_over_R)
    assert np.all(ao == expected)


def test_centre_of_a_bowl_with_linear_falloff():
    """Linear falloff at the centre: V = t/r with t in [R - delta, R], so
    AO = E[t]/r lies in [(R - delta)/r, R/r].

    With r = 2R the expected value is 1/2, less at most delta/(2R). All rays
    hit, so the spread comes only from the facets: the replicates agree to
    within the sagitta.
    """
    R, rings, segments = 1.0, 128, 256
    delta = _bowl_sagitta(R, rings, segments)
    mean, sem, ao = estimate(bowl_scene(R, segments, rings), (0, 0, 0), (0, -1, 0),
                             radius=2.0 * R, falloff="linear")
    assert_3_sigma(mean, sem, 0.5 - delta / (4 * R), bias_bound=delta / (4 * R))
    assert np.ptp(ao) <= delta / (2 * R) + 1e-6


# -- the estimator's variance --------------------------------------------------------------
@pytest.mark.parametrize("s", [0.1, 0.5])
def test_variance_is_below_independent_sampling(s):
    """The randomised QMC estimator beats independent sampling on the wall case.

    With independent cosine-distributed directions each estimate would have
    variance AO (1 - AO) / N. The measured variance of the replicates must
    be below it (the point of a low-discrepancy sequence); 64 replicates
    give the sample variance a relative error of about sqrt(2/63) = 18%,
    so the bound is tested with that margin.
    """
    expected = wall_ao(s)
    _, _, ao = estimate(floor_and_wall(4.0), (s, 0.0, 0.0), UP, radius=1.0, replicates=64)
    iid = expected * (1.0 - expected) / 256
    assert ao.var(ddof=1) < 0.5 * iid


def test_estimates_differ_between_replicates_and_seeds():
    """The randomisation is real: copies of a point, and other seeds, give other estimates."""
    scene = floor_and_wall(4.0)
    _, _, a = estimate(scene, (0.3, 0, 0), UP, radius=1.0, seed=1)
    _, _, b = estimate(scene, (0.3, 0, 0), UP, radius=1.0, seed=2)
    assert len(np.unique(a)) >= 5
    assert not np.array_equal(a, b)


# -- radius limits -------------------------------------------------------------------------
def test_radius_below_the_origin_offset_sees_nothing():
    """r smaller than the origin's lift: tfar = r from the lifted origin reaches no surface.

    At the three-plane corner (n = (1,1,1)/sqrt 3) the origin is lifted by
    the offset d along n, so it is d/sqrt(3) from each plane; with
    r < d/sqrt(3) no ray reaches any plane and AO = 1 exactly, where with a
    large radius it would be sqrt(3)/4.
    """
    scene = three_planes(1.0)
    d = RayScene(scene).offset_distance(DEFAULT_OFFSET)
    n = np.ones(3) / math.sqrt(3.0)
    _, _, ao = estimate(scene, (0, 0, 0), n, radius=0.5 * d / math.sqrt(3.0))
    assert np.all(ao == 1.0)


def test_huge_radius_inside_a_closed_room_is_black():
    """Inside a closed box every ray hits a wall: AO = 0 exactly for r = 1e30 and r = inf."""
    room = Scene("room", [box("room", (-1, -1, -1), (1, 1, 1), inward=True)])
    pts = np.random.default_rng(0).uniform(-0.9, 0.9, size=(50, 3)) * [1, 0, 1] + [0, -1, 0]
    for r in (1e30, math.inf):
        ao = ambient_occlusion(room, pts, np.tile(UP, (50, 1)), radius=r, rays=128)
        assert np.all(ao == 0.0)


# -- argument checks -------------------------------------------------------------------------
@pytest.mark.parametrize("kw", [dict(radius=0.0), dict(radius=-1.0), dict(radius=math.nan),
                                dict(radius=1.0, rays=0), dict(radius=1.0, falloff="cubic"),
                                dict(radius=math.inf, falloff="linear"),
                                dict(radius=1.0, offset=-1.0)])
def test_bad_settings_are_usage_errors(kw):
    with pytest.raises(UsageError):
        ambient_occlusion(floor_and_wall(1.0), np.zeros((1, 3)), np.array([UP]), **kw)


def test_bad_points_are_usage_errors():
    scene = floor_and_wall(1.0)
    with pytest.raises(UsageError, match="normals"):
        ambient_occlusion(scene, np.zeros((1, 3)), np.zeros((1, 3)), radius=1.0)
    with pytest.raises(UsageError, match="finite"):
        ambient_occlusion(scene, np.full((1, 3), np.nan), np.array([UP]), radius=1.0)
    with pytest.raises(UsageError, match="same length"):
        ambient_occlusion(scene, np.zeros((2, 3)), np.array([UP]), radius=1.0)
