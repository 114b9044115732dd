"""Property tests of the SSAO post filters and of Modulate."""
from __future__ import annotations

import math

import numpy as np
import pytest

from compositor.scene.camera import Camera
from ssao_scenes import CORNELL_CAMERA, Quad, facing_plane, render, room
from ssao_techniques import FILTERS, run_filter, run_technique

SIZE = (64, 48)


def _check_range(a: np.ndarray) -> None:
    assert np.all(np.isfinite(a))
    assert a.min() >= 0.0 and a.max() <= 1.0


def _interior(a: np.ndarray, margin: int = 8) -> np.ndarray:
    return a[margin:-margin, margin:-margin]


def _eroded(mask: np.ndarray, radius: int) -> np.ndarray:
    """Pixels whose whole (2 radius + 1)^2 neighbourhood is in ``mask``."""
    out = mask.copy()
    for dy in range(-radius, radius + 1):
        for dx in range(-radius, radius + 1):
            out &= np.roll(np.roll(mask, dy, 0), dx, 1)
    return out


@pytest.fixture(scope="module")
def plane():
    return render(CORNELL_CAMERA, *SIZE, facing_plane(distance=20.0))


@pytest.fixture(scope="module")
def slanted():
    cam = Camera(position=(0.0, 0.0, 10.0), target=(0.0, 0.0, 0.0))
    a = math.radians(70.0)
    q = Quad((0.0, 0.0, 0.0), (30.0 * math.cos(a), 0.0, -30.0 * math.sin(a)), (0.0, 30.0, 0.0))
    return render(cam, *SIZE, [q])


@pytest.fixture(scope="module")
def step_edge():
    """Left half a wall at distance 10, right half a wall at distance 20."""
    cam = Camera(position=(0.0, 0.0, 10.0), target=(0.0, 0.0, 0.0))
    near = Quad((-20.0, 0.0, 0.0), (20.0, 0.0, 0.0), (0.0, 20.0, 0.0))
    far = Quad((0.0, 0.0, -10.0), (40.0, 0.0, 0.0), (0.0, 40.0, 0.0))
    gbuf = render(cam, *SIZE, [near, far])
    left = gbuf.depth() < 15.0
    return gbuf, left


def tile_pattern(shape, seed: int = 3, offset: tuple[int, int] = (0, 0)) -> np.ndarray:
    """A random 4x4-periodic image in [0.2, 1] (the interleaving noise)."""
    rng = np.random.default_rng(seed)
    tile = 0.2 + 0.8 * rng.random((4, 4))
    h, w = shape
    reps = np.tile(tile, (h // 4 + 2, w // 4 + 2))
    return reps[offset[0]:offset[0] + h, offset[1]:offset[1] + w].astype(np.float32), tile


@pytest.mark.parametrize("name", FILTERS)
@pytest.mark.parametrize("scene", ["plane", "room"])
def test_constant_image_is_preserved(runner, name, scene, plane):
    gbuf = plane if scene == "plane" else render(CORNELL_CAMERA, *SIZE, room())
    occ = np.full(SIZE[::-1], 0.37, dtype=np.float32)
    out = run_filter(runner, name, occ, gbuf)
    np.testing.assert_allclose(out, 0.37, atol=1e-6)


@pytest.mark.parametrize("offset", [(0, 0), (1, 2), (3, 3)])
def test_box_filter_removes_tile_pattern_exactly(runner, plane, offset):
    occ, tile = tile_pattern(SIZE[::-1], offset=offset)
    out = run_filter(runner, "BoxFilter", occ, plane)
    np.testing.assert_allclose(out[2:-2, 2:-2], tile.mean(), atol=1e-6)


def test_box_filter_is_centred(runner, plane):
    """A single bright column stays centred: the response is symmetric."""
    occ = np.zeros(SIZE[::-1], dtype=np.float32)
    occ[:, 30] = 1.0
    out = run_filter(runner, "BoxFilter", occ, plane)
    row = out[20]
    np.testing.assert_allclose(row[28:33], [0.125, 0.25, 0.25, 0.25, 0.125], atol=1e-6)
    assert row[27] == 0.0 and row[33] == 0.0


@pytest.mark.parametrize("gb", ["plane", "slanted"])
def test_smart_box_removes_tile_pattern_on_planes(runner, gb, plane, slanted):
    gbuf = plane if gb == "plane" else slanted
    occ, tile = tile_pattern(SIZE[::-1])
    out = run_filter(runner, "SmartBoxFilter", occ, gbuf)
    ok = _interior(_eroded(gbuf.hit, 2), 3)
    assert ok.sum() > 500
    np.testing.assert_allclose(_interior(out, 3)[ok], tile.mean(), atol=2e-3)


@pytest.mark.parametrize("gb", ["plane", "slanted"])
def test_bilateral_attenuates_tile_pattern_on_planes(runner, gb, plane, slanted):
    gbuf = plane if gb == "plane" else slanted
    occ, tile = tile_pattern(SIZE[::-1])
    out = run_filter(runner, "CrossBilateralFilter", occ, gbuf)
    ok = _interior(_eroded(gbuf.hit, 6))
    assert ok.sum() > 500
    amplitude = tile.max() - tile.min()
    residual = np.abs(_interior(out)[ok] - tile.mean()).max()
    assert residual < 0.01 * amplitude


def _gaussian_rows_then_columns(img: np.ndarray, radius: int, sigma: float) -> np.ndarray:
    """The separable Gaussian of 2 radius + 1 taps, X then Y, normalised
    (the bilateral's weights where every photometric weight is 1)."""
    k = np.arange(-radius, radius + 1)
    w = np.exp(-k * k / (2.0 * sigma * sigma))
    w /= w.sum()
    x = sum(wi * np.roll(img, -ki, axis=1) for ki, wi in zip(k, w))
    return sum(wi * np.roll(x, -ki, axis=0) for ki, wi in zip(k, w))


@pytest.mark.parametrize("radius, sigma", [(3, 2.0), (4, 3.0), (5, 3.0), (6, 3.0)])
def test_bilateral_radius_on_a_facing_plane_is_the_gaussian(runner, plane, radius, sigma):
    """SSAO_CBF_RADIUS r (SSAO/Post/CrossBilateralFilter7: 3, sigma 2) is a
    kernel of 2 r + 1 taps: on a plane facing the camera every photometric
    weight is 1, so the filter is the truncated Gaussian (to fastExp2's
    1.5e-4). What is left of the 4x4 pattern is the truncated Gaussian's
    response at frequencies 1/4 and 1/2: 4.6% and 4.3% for 7 taps at sigma 2,
    0.7% and 1.2% for 13 at sigma 3; the largest pixel error over the tile's
    range here 1.9% and 0.3%."""
    occ, tile = tile_pattern(SIZE[::-1])
    out = run_filter(runner, "CrossBilateralFilter", occ, plane,
                     defines={"SSAO_CBF_RADIUS": radius}, cSpatialSigma=sigma)
    expected = _gaussian_rows_then_columns(occ.astype(np.float64), radius, sigma)
    ok = _interior(_eroded(plane.hit, radius), radius)
    assert ok.sum() > 500
    np.testing.assert_allclose(_interior(out, radius)[ok], _interior(expected, radius)[ok],
                               atol=1e-3)
    residual = np.abs(_interior(out, radius)[ok] - tile.mean()).max() / np.ptp(tile)
    assert residual < (0.02 if radius == 3 else 0.015)


def test_depth_difference_variant_stops_at_slanted_planes(runner, slanted):
    """The seed's plain depth difference (SSAO_FILTER_DEPTH_DIFFERENCE) reads a
    steep plane as a run of depth steps and leaves its noise in place; the
    tangent-plane distance (default) filters it."""
    occ, tile = tile_pattern(SIZE[::-1])
    plain = run_filter(runner, "CrossBilateralFilter", occ, slanted,
                       defines={"SSAO_FILTER_DEPTH_DIFFERENCE": 1})
    default = run_filter(runner, "CrossBilateralFilter", occ, slanted)
    ok = _interior(_eroded(slanted.hit, 6))
    err_plain = np.abs(_interior(plain)[ok] - tile.mean()).mean()
    err_default = np.abs(_interior(default)[ok] - tile.mean()).mean()
    assert err_default < 0.2 * err_plain


@pytest.mark.parametrize("name", ["SmartBoxFilter", "CrossBilateralFilter"])
@pytest.mark.parametrize("variant", [None, {"SSAO_FILTER_DEPTH_DIFFERENCE": 1}])
def test_edge_aware_filters_do_not_blur_across_depth_edges(runner, name, variant, step_edge):
    gbuf, left = step_edge
    occ = np.where(left, 0.2, 0.9).astype(np.float32)
    out = run_filter(runner, name, occ, gbuf, defines=variant)
    _check_range(out)
    np.testing.assert_allclose(out[left], 0.2, atol=0.01)
    np.testing.assert_allclose(out[~left & gbuf.hit], 0.9, atol=0.01)


def test_box_filter_blurs_across_depth_edges(runner, step_edge):
    """The naive box does blur the edge (which is why the smart box exists)."""
    gbuf, left = step_edge
    occ = np.where(left, 0.2, 0.9).astype(np.float32)
    out = run_filter(runner, "BoxFilter", occ, gbuf)
    edge = left & ~np.roll(left, -1, axis=1)
    assert np.all(out[edge][2:-2] > 0.3)


@pytest.mark.parametrize("name", FILTERS)
def test_nan_and_out_of_range_occlusion(runner, name):
    gbuf = render(CORNELL_CAMERA, *SIZE, room())
    rng = np.random.default_rng(1)
    occ = rng.random(SIZE[::-1]).astype(np.float32)
    occ[rng.random(occ.shape) < 0.1] = np.nan
    occ[rng.random(occ.shape) < 0.05] = np.inf
    occ[rng.random(occ.shape) < 0.05] = -3.0
    out = run_filter(runner, name, occ, gbuf)
    _check_range(out)


@pytest.mark.parametrize("name", ["SmartBoxFilter", "CrossBilateralFilter"])
def test_corrupt_gbuffer(runner, name):
    gbuf = render(CORNELL_CAMERA, *SIZE, room())
    rng = np.random.default_rng(2)
    nd = gbuf.normal_depth
    nd[rng.random(nd.shape[:2]) < 0.1] = np.nan
    nd[rng.random(nd.shape[:2]) < 0.1, 3] = np.inf
    nd[rng.random(nd.shape[:2]) < 0.1, :3] = 0.0
    occ = rng.random(SIZE[::-1]).astype(np.float32)
    out = run_filter(runner, name, occ, gbuf)
    _check_range(out)


@pytest.mark.parametrize("name", ["SmartBoxFilter", "CrossBilateralFilter"])
def test_background_keeps_its_value(runner, name):
    gbuf = render(CORNELL_CAMERA, *SIZE, room())
    occ = np.where(gbuf.hit, 0.3, 1.0).astype(np.float32)
    out = run_filter(runner, name, occ, gbuf)
    assert np.all(out[~gbuf.hit] == 1.0)
    # ... and geometry next to the background does not take the background's 1
    np.testing.assert_allclose(out[gbuf.hit], 0.3, atol=1e-6)


@pytest.mark.parametrize("params", [{"cPhotometricExponent": 0.0},
                                    {"cPhotometricExponent": 50.0},
                                    {"cPhotometricExponent": float("nan")},
                                    {"cSpatialSigma": 0.0},
                                    {"cSpatialSigma": 1e6}])
def test_bilateral_parameter_extremes(runner, params, step_edge):
    gbuf, _ = step_edge
    occ, _ = tile_pattern(SIZE[::-1])
    out = run_filter(runner, "CrossBilateralFilter", occ, gbuf, **params)
    _check_range(out)


@pytest.mark.parametrize("technique", ["HemisphereMC", "Volumetric", "Crytek", "HorizonBased"])
def test_every_interleaved_technique_is_smoothed_by_box_filter(runner, technique):
    """The box filter averages a whole tile: on the room, filtered occlusion
    varies much less from pixel to pixel than the raw one."""
    gbuf = render(CORNELL_CAMERA, *SIZE, room())
    raw = run_technique(runner, technique, gbuf)
    box = run_filter(runner, "BoxFilter", raw, gbuf)
    rough = lambda a: np.abs(np.diff(a, axis=1)).mean()   # noqa: E731
    assert rough(box) < 0.6 * rough(raw)


def test_modulate_multiplies_scene_by_accessibility(runner):
    rng = np.random.default_rng(4)
    w, h = SIZE
    scene = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)      # PF_BYTE_RGBA
    ssao = np.zeros((h, w, 4), dtype=np.uint8)
    a = rng.integers(0, 256, (h, w), dtype=np.uint8)
    ssao[..., 0] = a
    out = runner.run("ModulateFP.glsl", SIZE, {"sSSAO": ssao, "sScene": scene})
    expected = scene[..., :3] / 255.0 * (a / 255.0)[..., None]
    np.testing.assert_allclose(out[..., :3], expected, atol=1e-6)
    np.testing.assert_allclose(out[..., 3], scene[..., 3] / 255.0, atol=1e-6)


def test_modulate_guards_nan(runner):
    w, h = SIZE
    scene = np.full((h, w, 4), 0.5, dtype=np.float32)
    ssao = np.full((h, w, 4), np.nan, dtype=np.float32)
    out = runner.run("ModulateFP.glsl", SIZE, {"sSSAO": ssao, "sScene": scene})
    np.testing.assert_allclose(out, 0.5)
