"""The distributions the checked-in textures hold, decoded as a shader decodes them.

Each property is compared with what independent random samples give, so a
test fails if a texture degrades to plain random (or worse), not only if it
is malformed.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from tools.cvt import coverage_radius, uniform_disk
from tools.kernel_metrics import disk_halfplane_discrepancy, sphere_cap_discrepancy
from tools.sampling import make_rng

from kernel_testlib import read_png, signed, unsigned

UNIT_TOL = 0.01          # |length - 1| of an 8-bit encoded unit vector


def random_disk_stat(n: int, fn, trials: int = 60, seed: int = 5) -> np.ndarray:
    rng = make_rng(seed)
    return np.array([fn(uniform_disk(rng, n)) for _ in range(trials)])


def random_sphere(rng, n):
    z = 2 * rng.random(n) - 1
    phi = 2 * math.pi * rng.random(n)
    r = np.sqrt(1 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], -1)


def line_angles(n: np.ndarray) -> np.ndarray:
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    a = np.degrees(np.arccos(np.clip(np.abs(n @ n.T), 0, 1)))
    np.fill_diagonal(a, 180.0)
    return a


# --------------------------------------------------------------------------
# Crytek
# --------------------------------------------------------------------------

class TestCrytekPlanes:
    px = read_png("ssao_crytek_planes_4x4.png")
    n = signed(px[..., :3]).reshape(-1, 3)

    def test_unit_vectors(self):
        assert self.px.shape == (4, 4, 4)
        assert np.all(self.px[..., 3] == 255)
        assert np.max(np.abs(np.linalg.norm(self.n, axis=1) - 1.0)) <= UNIT_TOL

    def test_planes_are_spread_as_lines(self):
        # 16 random lines come as close as ~10 degrees; these keep > 30 apart
        assert line_angles(self.n).min() > 30.0
        rng = make_rng(1)
        random_min = [line_angles(random_sphere(rng, 16)).min() for _ in range(50)]
        assert line_angles(self.n).min() > np.max(random_min)

    def test_orientation_is_isotropic(self):
        # mean of n n^T is I/3 for planes uniform in orientation (sign-blind)
        tensor = self.n.T @ self.n / len(self.n)
        assert np.max(np.abs(tensor - np.eye(3) / 3.0)) < 0.02

    def test_every_2x2_block_reflects_about_distinct_planes(self):
        planes = signed(self.px[..., :3])
        for r in (0, 2):
            for c in (0, 2):
                block = planes[r:r + 2, c:c + 2].reshape(-1, 3)
                assert line_angles(block).min() > 30.0

    def test_reflected_kernels_cover_the_sphere(self):
        kernel = read_png("ssao_crytek_kernel_32x1.png")[0]
        dirs = signed(kernel[:, :3])
        dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
        planes = self.n / np.linalg.norm(self.n, axis=1, keepdims=True)
        refl = np.concatenate([dirs - 2 * (dirs @ p)[:, None] * p for p in planes])
        ours = sphere_cap_discrepancy(refl)
        rng = make_rng(2)
        rand = [sphere_cap_discrepancy(random_sphere(rng, len(refl))) for _ in range(20)]
        assert ours < np.percentile(rand, 10)


class TestCrytekKernel:
    px = read_png("ssao_crytek_kernel_32x1.png")[0]
    d = signed(px[:, :3])
    r = unsigned(px[:, 3])

    def test_unit_directions_and_radii_in_unit_interval(self):
        assert self.px.shape == (32, 4)
        assert np.max(np.abs(np.linalg.norm(self.d, axis=1) - 1.0)) <= UNIT_TOL
        assert self.r.min() > 0.2 and self.r.max() <= 1.0

    def test_radii_stratify_the_ball_volume(self):
        # r^3 uniform on (0, 1) for a uniform density in the ball; stratified: KS <= 1/64 + 8-bit
        assert stats.kstest(self.r ** 3, "uniform").statistic < 0.035
        assert len(np.unique(self.px[:, 3])) == 32

    def test_directions_cover_the_sphere(self):
        assert np.linalg.norm(self.d.mean(axis=0)) < 0.05
        ours = sphere_cap_discrepancy(self.d)
        rng = make_rng(3)
        rand = [sphere_cap_discrepancy(random_sphere(rng, 32)) for _ in range(40)]
        assert ours < np.percentile(rand, 5)

    def test_radius_is_not_tied_to_direction(self):
        for axis in range(3):
            assert abs(np.corrcoef(self.r, self.d[:, axis])[0, 1]) < 0.35


# --------------------------------------------------------------------------
# HorizonBased
# --------------------------------------------------------------------------

class TestHorizonBased:
    px = read_png("ssao_hbao_rotation_jitter_4x4.png")
    c, s = signed(px[..., 0]), signed(px[..., 1])
    angle = np.arctan2(s, c)
    jitter = unsigned(px[..., 2])

    def test_rotation_vectors(self):
        assert self.px.shape == (4, 4, 4)
        assert np.all(self.px[..., 3] == 255)
        assert np.max(np.abs(np.hypot(self.c, self.s) - 1.0)) <= UNIT_TOL
        assert self.angle.min() >= 0.0 and self.angle.max() < math.pi / 2

    def test_rotations_are_stratified(self):
        strata = np.floor(self.angle / (math.pi / 2) * 16).astype(int).ravel()
        assert sorted(strata) == list(range(16))

    def test_jitter_is_stratified(self):
        assert self.jitter.min() >= 0.0 and self.jitter.max() < 1.0
        strata = np.floor(self.jitter * 16).astype(int).ravel()
        assert sorted(strata) == list(range(16))

    def test_rotation_and_jitter_form_a_net(self):
        # every 4x4, 2x8 and 8x2 grid of (rotation, jitter) holds one pixel per cell
        u = (self.angle / (math.pi / 2)).ravel()
        v = self.jitter.ravel()
        for nu, nv in ((4, 4), (2, 8), (8, 2), (16, 1), (1, 16)):
            cells = np.floor(u * nu).astype(int) * nv + np.floor(v * nv).astype(int)
            assert sorted(cells) == list(range(16)), (nu, nv)

    def test_each_2x2_block_turns_by_four_quarters(self):
        quarter = np.floor(self.angle / (math.pi / 2) * 4).astype(int)
        for r in (0, 2):
            for c in (0, 2):
                assert sorted(quarter[r:r + 2, c:c + 2].ravel()) == [0, 1, 2, 3]

    def test_tile_directions_cover_the_circle(self):
        # the 4 directions of all 16 pixels: 64 angles, one in each 1/64 of the circle
        all_dirs = (self.angle.ravel()[:, None] + np.arange(4) * math.pi / 2).ravel()
        strata = np.floor(all_dirs / (2 * math.pi) * 64).astype(int)
        assert sorted(strata) == list(range(64))


# --------------------------------------------------------------------------
# CreaseShading
# --------------------------------------------------------------------------

class TestCreaseStrip:
    px = read_png("ssao_crease_random_32x1.png")[0]

    def test_strip(self):
        assert self.px.shape == (32, 4)
        c, s = signed(self.px[:, 0]), signed(self.px[:, 1])
        assert np.max(np.abs(np.hypot(c, s) - 1.0)) <= UNIT_TOL
        t = np.mod(np.arctan2(s, c), 2 * math.pi) / (2 * math.pi)
        b, a = unsigned(self.px[:, 2]), unsigned(self.px[:, 3])
        for v in (t, b, a):
            assert sorted(np.floor(v * 32).astype(int)) == list(range(32))
        for nu, nv in ((4, 8), (8, 4), (2, 16), (16, 2)):
            cells = np.floor(t * nu).astype(int) * nv + np.floor(b * nv).astype(int)
            assert sorted(cells) == list(range(32))
        # the first 16 entries (a shader using fewer samples) are stratified too
        assert sorted(np.floor(t[:16] * 16).astype(int)) == list(range(16))


# --------------------------------------------------------------------------
# HemisphereMC
# --------------------------------------------------------------------------

class TestHemisphere:
    px = read_png("ssao_hemisphere_kernels_32x16.png")
    d = signed(px[..., :3])                 # (16 kernels, 32 samples, 3)

    def test_unit_vectors_in_the_upper_hemisphere(self):
        assert self.px.shape == (16, 32, 4)
        assert np.all(self.px[..., 3] == 255)
        assert np.max(np.abs(np.linalg.norm(self.d, axis=-1) - 1.0)) <= UNIT_TOL
        assert np.all(self.px[..., 2] >= 128)          # decoded z > 0
        assert np.all(self.d[..., 2] > 0.0)

    def test_cosine_weighting(self):
        cos = self.d[..., 2] / np.linalg.norm(self.d, axis=-1)
        # E[cos] = 2/3 and cos^2 ~ U(0, 1) for pdf cos(theta) / pi
        assert abs(cos.mean() - 2.0 / 3.0) < 0.005
        assert np.all(np.abs(cos.mean(axis=1) - 2.0 / 3.0) < 0.03)
        cos2 = (cos ** 2).ravel()
        assert stats.kstest(cos2, "uniform").statistic < 0.02
        counts, _ = np.histogram(cos2, bins=16, range=(0, 1))
        chi2 = stats.chisquare(counts).statistic
        assert chi2 < stats.chi2.ppf(0.95, df=15)
        # stratified in elevation within every kernel: far better than 32 random
        worst = max(stats.kstest(c ** 2, "uniform").statistic for c in cos)
        assert worst < 0.07          # 32 random points: KS around 0.15

    def test_azimuths_are_uniform(self):
        az = np.mod(np.arctan2(self.d[..., 1], self.d[..., 0]), 2 * math.pi) / (2 * math.pi)
        assert stats.kstest(az.ravel(), "uniform").statistic < 0.02
        assert max(stats.kstest(a, "uniform").statistic for a in az) < 0.1

    def test_each_kernel_and_the_tile_are_better_spread_than_random(self):
        xy = self.d[..., :2]
        per = [disk_halfplane_discrepancy(k) for k in xy]
        rand32 = random_disk_stat(32, disk_halfplane_discrepancy)
        assert max(per) < np.percentile(rand32, 10)
        union = disk_halfplane_discrepancy(xy.reshape(-1, 2))
        rand512 = random_disk_stat(512, disk_halfplane_discrepancy, trials=20)
        assert union < 0.5 * np.median(rand512)
        assert union < min(per) / 3          # the 16 together are better still

    def test_one_sample_index_across_the_tile_is_spread(self):
        # sample i (one distance) of the 16 tile pixels: a stratified 16-point set
        rand16 = random_disk_stat(16, disk_halfplane_discrepancy)
        worst = max(disk_halfplane_discrepancy(self.d[:, i, :2]) for i in range(32))
        assert worst < np.percentile(rand16, 25)

    def test_near_samples_are_spread(self):
        # the first 8 samples (the nearest, d_i = (i+1) r / 32) of every kernel
        rand8 = random_disk_stat(8, disk_halfplane_discrepancy)
        worst = max(disk_halfplane_discrepancy(k[:8, :2]) for k in self.d)
        assert worst < np.median(rand8)


@pytest.fixture(scope="module")
def pts():
    from tools.kernels import hemisphere_points

    return hemisphere_points()


class TestHemisphereConstruction:
    """The exact stratification, on the generator's values before 8-bit encoding."""

    @staticmethod
    def elementary_ok(coords: list[np.ndarray], total_bits: int) -> bool:
        """Every elementary box of volume 2^-total_bits holds exactly one point."""
        n = len(coords[0])
        assert n == 1 << total_bits

        def splits(total, parts):
            if parts == 1:
                yield (total,)
                return
            for first in range(total + 1):
                for rest in splits(total - first, parts - 1):
                    yield (first, *rest)

        for split in splits(total_bits, len(coords)):
            cell = np.zeros(n, dtype=np.int64)
            for c, bits in zip(coords, split):
                cell = (cell << bits) | np.floor(c * (1 << bits)).astype(np.int64)
            if len(np.unique(cell)) != n:
                return False
        return True

    def test_construction_checks(self):
        from tools.kernels import hemisphere_net_ok, hemisphere_split_ok

        assert hemisphere_net_ok()
        assert not hemisphere_split_ok((0, 0, 0, 0, 0))     # kernels = strips of the square

    @pytest.mark.slow
    def test_the_split_is_the_first_the_search_finds(self):
        from tools.kernels import HEMISPHERE_F, search_hemisphere_f

        assert search_hemisphere_f() == HEMISPHERE_F

    def test_every_kernel_is_a_0_5_3_net(self, pts):
        w = (np.arange(32) + 0.5) / 32
        for k in range(16):
            u, v = pts.square[k, :, 0], pts.square[k, :, 1]
            assert self.elementary_ok([u, v, w], 5), k
            assert self.elementary_ok([u[:16], v[:16], w[:16] * 2], 4), k  # near half

    def test_levels_blocks_and_union(self, pts):
        from tools.kernels import tile_blocks

        for i in range(32):
            assert self.elementary_ok([pts.square[:, i, 0], pts.square[:, i, 1]], 4), i
            for block in tile_blocks():
                b = list(block)
                assert self.elementary_ok([pts.square[b, i, 0], pts.square[b, i, 1]], 2)
        allp = pts.square.reshape(-1, 2)
        assert self.elementary_ok([allp[:, 0], allp[:, 1]], 9)

    def test_malley_lift(self, pts):
        d = pts.directions
        assert np.allclose(np.linalg.norm(d, axis=-1), 1.0)
        assert np.allclose(d[..., 2] ** 2, 1.0 - pts.square[..., 0])   # cos^2 = 1 - u

    def test_another_seed_is_another_net(self):
        from tools.kernels import hemisphere_points

        a, b = hemisphere_points(seed=1), hemisphere_points(seed=2)
        assert not np.allclose(a.square, b.square)
        assert self.elementary_ok([b.square[3, :, 0], b.square[3, :, 1],
                                   (np.arange(32) + 0.5) / 32], 5)


# --------------------------------------------------------------------------
# Volumetric
# --------------------------------------------------------------------------

class TestVolumetric:
    px = read_png("ssao_volumetric_disk_32x16.png")
    xy = signed(px[..., :2])
    b = unsigned(px[..., 2])
    w = 2.0 * unsigned(px[..., 3])

    def test_samples_on_the_disk_with_half_chords(self):
        assert self.px.shape == (16, 32, 4)
        r2 = np.sum(self.xy ** 2, axis=-1)
        assert r2.max() <= 1.0 + 0.01
        assert np.max(np.abs(self.b - np.sqrt(np.clip(1 - r2, 0, 1)))) < 0.02

    def test_every_kernel_covers_the_disk(self):
        # no point of the disk is far from a sample: random 32 leave holes of ~0.49
        worst = max(coverage_radius(k) for k in self.xy)
        assert worst < 0.32
        rand = random_disk_stat(32, coverage_radius, trials=40)
        assert worst < np.percentile(rand, 1)

    def test_the_tile_covers_the_disk_better_still(self):
        # one k-means per kernel gives ~0.16 for the 512 (as bad as random: 0.14)
        assert coverage_radius(self.xy.reshape(-1, 2)) < 0.12

    def test_poisson_disk_like_spacing(self):
        for k in self.xy:
            dist = np.linalg.norm(k[:, None] - k[None], axis=-1)
            np.fill_diagonal(dist, np.inf)
            assert dist.min() > 0.15           # random 32: about 0.03

    def test_discrepancy(self):
        per = [disk_halfplane_discrepancy(k) for k in self.xy]
        rand32 = random_disk_stat(32, disk_halfplane_discrepancy)
        assert max(per) < np.percentile(rand32, 10)
        assert disk_halfplane_discrepancy(self.xy.reshape(-1, 2)) < 0.03

    def test_weights_are_the_voronoi_cell_areas(self):
        assert np.all(np.abs(self.w.mean(axis=1) - 1.0) < 0.02)
        assert self.w.min() > 0.3 and self.w.max() < 1.8
        # measure each cell by a fine grid of the disk
        g = (np.arange(400) + 0.5) / 400 * 2 - 1
        gx, gy = np.meshgrid(g, g)
        grid = np.stack([gx.ravel(), gy.ravel()], -1)
        grid = grid[np.sum(grid ** 2, axis=1) <= 1]
        from scipy.spatial import cKDTree

        for k in range(16):
            _, owner = cKDTree(self.xy[k]).query(grid)
            measured = np.bincount(owner, minlength=32) / len(grid) * 32
            assert np.max(np.abs(measured - self.w[k])) < 0.06, k
