"""The sampling building blocks: nets, scrambling, maps, k-means, cells, metrics."""
from __future__ import annotations

import math

import numpy as np
import pytest

from tools import cvt, sampling
from tools.kernel_metrics import disk_halfplane_discrepancy, ks_uniform


def test_random_source_is_stable():
    # the first doubles of PCG64(42): if numpy ever changed them, every texture would change
    assert sampling.make_rng(42).random(3).tolist() == pytest.approx(
        [0.7739560485559633, 0.4388784397520523, 0.8585979199113825], abs=0, rel=0)
    p = sampling.permutation(sampling.make_rng(1), 10)
    assert sorted(p.tolist()) == list(range(10))


def test_bit_reverse():
    assert sampling.bit_reverse(np.array([0, 1, 2, 3, 6]), 3).tolist() == [0, 4, 2, 6, 3]


@pytest.mark.parametrize("m", [1, 3, 6, 9])
def test_sobol_pair_is_a_zero_net(m):
    mats = [sampling.sobol_matrix(0, m), sampling.sobol_matrix(1, m)]
    assert sampling.is_zero_t_net(mats, m)


def test_net_check_rejects_a_bad_matrix():
    m = 4
    same = sampling.sobol_matrix(0, m)
    assert not sampling.is_zero_t_net([same, same], m)     # the diagonal: not a net


def test_owen_scramble_keeps_the_net_and_moves_points():
    bits = 6
    n = np.arange(1 << bits)
    x = sampling.apply_matrix(sampling.sobol_matrix(0, bits), n)
    y = sampling.apply_matrix(sampling.sobol_matrix(1, bits), n)
    rng = sampling.make_rng(9)
    sx, sy = sampling.OwenScramble(rng, bits)(x), sampling.OwenScramble(rng, bits)(y)
    assert not np.array_equal(sx, x)
    for d in range(bits + 1):
        cells = (sx >> (bits - d)) * (1 << (bits - d)) + (sy >> d)
        assert len(np.unique(cells)) == len(n)
    # a bijection of the digits
    assert sorted(sx.tolist()) == list(range(1 << bits))


def test_polar_map_is_area_preserving_and_invertible():
    rng = sampling.make_rng(4)
    u, v = rng.random(20000), rng.random(20000)
    x, y = sampling.polar_disk(u, v)
    assert np.all(x * x + y * y <= 1.0 + 1e-12)
    # uniform in, uniform out: the fraction inside radius 0.5 is 0.25
    assert abs(np.mean(x * x + y * y < 0.25) - 0.25) < 0.01
    u2, v2 = sampling.inverse_polar_disk(x, y)
    assert np.allclose(u2, u) and np.allclose(v2, v)


def test_malley_gives_cosine_weighted_directions():
    rng = sampling.make_rng(5)
    d = sampling.malley(*cvt.uniform_disk(rng, 50000).T)
    cos = d[:, 2]
    assert np.all(cos >= 0.0)
    assert abs(cos.mean() - 2.0 / 3.0) < 0.005
    assert ks_uniform(cos ** 2) < 0.01


def test_fibonacci_and_random_rotation():
    p = sampling.fibonacci_sphere(100)
    assert np.allclose(np.linalg.norm(p, axis=1), 1.0)
    assert np.linalg.norm(p.mean(axis=0)) < 0.02
    r = sampling.random_rotation(sampling.make_rng(3))
    assert np.allclose(r @ r.T, np.eye(3)) and abs(np.linalg.det(r) - 1.0) < 1e-12


def test_bayer_blocks():
    for r in (0, 2):
        for c in (0, 2):
            block = sampling.BAYER4[r:r + 2, c:c + 2].ravel()
            assert sorted(block % 4) == [block[0] % 4] * 4
            assert sorted(block // 4) == [0, 1, 2, 3]


def test_uniform_disk_and_lloyd():
    rng = sampling.make_rng(6)
    samples = cvt.uniform_disk(rng, 8000)
    assert np.all(np.sum(samples ** 2, axis=1) <= 1.0)
    start = samples[:16]
    done = cvt.lloyd(samples, start, iterations=50)

    def energy(sites):
        d = np.min(np.linalg.norm(samples[:, None] - sites[None], axis=-1), axis=1)
        return float(np.mean(d ** 2))

    assert energy(done) < 0.6 * energy(start)
    assert cvt.coverage_radius(done) < cvt.coverage_radius(start)


def test_multiclass_lloyd_spreads_kernels_and_union():
    rng = sampling.make_rng(7)
    samples = [cvt.uniform_disk(rng, 3000) for _ in range(4)]
    start = np.stack([cvt.uniform_disk(rng, 8) for _ in range(4)])
    levels = (cvt.Grouping(((0, 1, 2, 3),), 1.0),)
    done = cvt.multiclass_lloyd(samples, start, levels, iterations=30)
    assert done.shape == start.shape
    for k in range(4):
        assert cvt.coverage_radius(done[k]) < cvt.coverage_radius(start[k])
    assert cvt.coverage_radius(done.reshape(-1, 2)) < cvt.coverage_radius(start.reshape(-1, 2))


def test_cell_areas_are_exact():
    # four symmetric sites: quarter disks; one site: the whole disk
    sites = np.array([[0.5, 0.0], [-0.5, 0.0], [0.0, 0.5], [0.0, -0.5]])
    assert np.allclose(cvt.cell_area_fractions(sites), 0.25, atol=1e-9)
    assert np.allclose(cvt.cell_area_fractions(np.array([[0.3, 0.1]])), 1.0)
    # two sites split by the line x = 0.2: the segment beyond it
    f = cvt.cell_area_fractions(np.array([[0.6, 0.0], [-0.2, 0.0]]))
    t = 0.2
    segment = (math.acos(t) - t * math.sqrt(1 - t * t)) / math.pi
    assert f[0] == pytest.approx(segment, abs=1e-5)
    assert f.sum() == pytest.approx(1.0)


def test_halfplane_discrepancy_tells_grid_from_clump():
    g = (np.arange(24) + 0.5) / 24 * 2 - 1
    gx, gy = np.meshgrid(g, g)
    grid = np.stack([gx.ravel(), gy.ravel()], -1)
    grid = grid[np.sum(grid ** 2, axis=1) <= 1]
    clump = 0.3 * cvt.uniform_disk(sampling.make_rng(8), len(grid))
    assert disk_halfplane_discrepancy(grid) < 0.05
    assert disk_halfplane_discrepancy(clump) > 0.3
