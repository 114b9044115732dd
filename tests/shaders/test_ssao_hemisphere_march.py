"""HemisphereMC's marching option (cMarchSteps, issue 13): each direction tested at M
points up to r instead of one point at d_i, closer to the reference's binary
visibility within r.

On the corner of tests/shaders/test_ssao_gtao.py (a back wall beside a floor
and a side wall, r = 2) the paper's one point per direction finds only part
of the occlusion (it tests within d_i, not r); marching 8 points per
direction must come much closer to the closed form. The default (M = 0) is
the paper's estimator, bit for bit: tests/ssao/test_ssao_golden.py holds it
(its HemisphereMC goldens predate the option and match it exactly).
"""
from __future__ import annotations

import numpy as np

from ssao_techniques import run_technique
from test_ssao_gtao import CAMERA, POINTS, R, SIZE, _expected, _tile_means, corner_gbuffer  # noqa: F401


def test_marching_comes_closer_to_the_closed_forms(runner, corner_gbuffer):  # noqa: F811
    point = run_technique(runner, "HemisphereMC", corner_gbuffer, cSampleLengthWorldSpace=R)
    marched = run_technique(runner, "HemisphereMC", corner_gbuffer, cSampleLengthWorldSpace=R,
                            cMarchSteps=8.0)
    e_point = np.abs(_tile_means(point) - _expected())
    e_march = np.abs(_tile_means(marched) - _expected())
    assert e_march.mean() < 0.5 * e_point.mean(), (e_march, e_point)
    assert np.all(np.isfinite(marched)) and marched.min() >= 0.0 and marched.max() <= 1.0

