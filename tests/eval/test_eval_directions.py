"""Hemisphere directions: cosine-distributed, low-discrepancy, deterministic."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from compositor.eval.directions import (PLASTIC, START_RANGE, DirectionTable, cosine_directions,
                                        point_randomisation, r2_sequence, rotated_frames,
                                        tangent_frames)


def _normals(k=200, seed=0):
    rng = np.random.default_rng(seed)
    n = rng.normal(size=(k, 3))
    n = np.concatenate([n, [[0, 0, 1], [0, 0, -1], [0, 0, -1 + 1e-12], [1, 0, 0], [0, -1, 0]]])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def test_r2_is_the_plastic_kronecker_sequence():
    assert abs(PLASTIC ** 3 - PLASTIC - 1.0) < 1e-14
    seq = r2_sequence(5)
    np.testing.assert_allclose(seq[0], [0.5, 0.5])
    np.testing.assert_allclose(seq[3], np.mod(0.5 + 3 * np.array([1 / PLASTIC, PLASTIC ** -2]), 1))
    np.testing.assert_allclose(r2_sequence(3, first=2), seq[2:5])


def test_tangent_frames_are_orthonormal_and_right_handed():
    n = _normals()
    t, b = tangent_frames(n)
    for u, v in ((t, b), (t, n), (b, n)):
        assert np.abs(np.einsum("ij,ij->i", u, v)).max() < 1e-12
    for u in (t, b):
        np.testing.assert_allclose(np.linalg.norm(u, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.cross(t, b), n, atol=1e-12)


def test_turning_the_frame_rotates_about_the_normal():
    n = _normals(20)
    f0 = rotated_frames(n, np.zeros(len(n)))
    f4 = rotated_frames(n, np.full(len(n), 0.25))       # a quarter turn: T' = B
    np.testing.assert_allclose(f4[:, 0], f0[:, 1], atol=1e-6)
    np.testing.assert_allclose(f4[:, 1], -f0[:, 0], atol=1e-6)
    np.testing.assert_allclose(f4[:, 2], f0[:, 2], atol=0)


def test_windows_are_consecutive_slices_of_the_table():
    table = DirectionTable(16, seed=3)
    for j in (0, 1, 777, START_RANGE - 1):
        np.testing.assert_array_equal(table.windows[j], table.table[j:j + 16])
    assert table.table.shape == (START_RANGE + 15, 3)
    assert np.all(table.table[:, 2] > 0.0)
    np.testing.assert_allclose(np.linalg.norm(table.table, axis=1), 1.0, atol=1e-6)


def test_directions_are_unit_and_in_the_hemisphere():
    n = _normals()
    d = cosine_directions(n, 64, seed=1)
    assert d.shape == (len(n), 64, 3) and d.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(d, axis=2), 1.0, atol=2e-6)
    assert np.all(np.einsum("pkj,pj->pk", d, n) > 0.0)


def test_directions_are_cosine_distributed():
    """Under density cos(theta)/pi: sin^2(theta) is uniform on [0, 1] (Malley), E[cos] = 2/3,
    E[cos^2] = 1/2, and the azimuth about the normal is uniform."""
    n = np.tile([0.0, 0.0, 1.0], (4000, 1))
    d = cosine_directions(n, 16, seed=2).reshape(-1, 3).astype(np.float64)
    mu = d[:, 2]
    assert stats.kstest(1.0 - mu * mu, "uniform").pvalue > 1e-3
    assert stats.kstest(np.mod(np.arctan2(d[:, 1], d[:, 0]) / (2 * np.pi), 1.0),
                        "uniform").pvalue > 1e-3
    assert abs(mu.mean() - 2.0 / 3.0) < 5e-3
    assert abs((mu * mu).mean() - 0.5) < 5e-3


@pytest.mark.parametrize("power,expected", [(4, 1.0 / 3.0), (1, 2.0 / 3.0)])
def test_estimator_is_unbiased_for_a_smooth_integrand(power, expected):
    """(1/pi) integral cos^p cos dw = 2 integral_0^1 mu^(p+1) dmu = 2/(p+2); 3 sigma over
    256 independently rotated point sets of 64 directions each."""
    n = np.tile([0.3, -0.4, 0.866], (256, 1))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    d = cosine_directions(n, 64, seed=4).astype(np.float64)
    est = (np.einsum("pkj,pj->pk", d, n) ** power).mean(axis=1)
    sem = est.std(ddof=1) / math.sqrt(len(est))
    assert abs(est.mean() - expected) <= 3 * sem + 1e-9
    # and well below independent sampling's var(mu^p)/64: a rotated 1-D Kronecker set
    # integrates a function of bounded variation with an O(1/N) error, so the variance
    # ratio is O(1/(N var)) ~ 0.2 here, against 1 +- 0.09 (256 replicates) for iid.
    iid = (2.0 / (2 * power + 2) - expected ** 2) / 64
    assert est.var(ddof=1) < 0.4 * iid


def test_randomisation_is_deterministic_and_prefix_consistent():
    s1, t1 = point_randomisation(1000, seed=9)
    s2, t2 = point_randomisation(10, seed=9)
    np.testing.assert_array_equal(s1[:10], s2)
    np.testing.assert_array_equal(t1[:10], t2)
    assert s1.min() >= 0 and s1.max() < START_RANGE
    s3, _ = point_randomisation(1000, seed=10)
    assert not np.array_equal(s1, s3)
    n = _normals(30)
    np.testing.assert_array_equal(cosine_directions(n, 8, 5)[10:],
                                  cosine_directions(n[10:], 8, 5, first_index=10))


def test_bad_ray_counts():
    with pytest.raises(ValueError):
        DirectionTable(0)
    with pytest.raises(ValueError):
        r2_sequence(-1)
