"""SSAO/Post/EdgeAwareFilter/Separable (shaders/SSAO/EdgeAwareFilterSeparableFP.glsl):
EdgeAwareFilter as two 1D passes, radius edge included. Where no edge is
within 2 pixels and the whole window lies within a quarter of q r of its
centre (the radius edge's full weight) its weights factor, so it must equal
the 2D filter there (measured: within 6e-8; 1e-5 allows another compiler's
rounding) and remove the 4x4 tile pattern the same way; across an edge it
must stop as the 2D filter does. The radius edge is a distance and does
not factor: where a window spans more (a wall at a grazing angle) the forms
part, by at most 0.004 on the slanted wall at r = 8, and on the Cornell
room's grazing walls at r = 0.5 the separable edge keeps the creases as the
2D one does (crease pixels' mean departure from converged GTAO 0.0115 with
it, 0.0227 without; the 2D filter's 0.0152 and 0.0228; the two forms' mean
difference 0.0011, 160x120)."""
from __future__ import annotations


import numpy as np

import pytest

from ssao_harness import Texture, camera_uniforms, depth_texture, normal_texture
from ssao_scenes import Quad, render, slanted_wall_and_board
from ssao_techniques import material_params, material_vector, run_filter
from test_ssao_edge_filter import RADIUS, _crease_pixels, _room_gtao

from compositor.scene.camera import Camera

PASSES = ("SSAO/Post/EdgeAwareFilterSeparable/X", "SSAO/Post/EdgeAwareFilterSeparable/Y")
#: The slanted wall's windows span 0.3 to 7 world units: at r = 8 (q r / 4 =
#: 1) the radius edge leaves 996 of its 1676 pixels away from edges alone.
SLANTED_R = 8.0


def run_separable(runner, occlusion: np.ndarray, gbuf, **overrides) -> np.ndarray:
    """The compositor's two passes: rows into a PF_FLOAT32_R texture, then columns."""
    size = gbuf.size
    cam = camera_uniforms(gbuf.camera, *size)
    params = {**material_params(PASSES[0]), **overrides}
    tex = {"sNormalDepth": normal_texture(gbuf.normal_depth),
           "sDepth": depth_texture(gbuf.view_depth())}
    out = np.asarray(occlusion, dtype=np.float32)
    for direction in (material_vector(m, "cDirection") for m in PASSES):
        res = runner.run("EdgeAwareFilterSeparableFP.glsl", size,
                         {"sOcclusion": Texture(np.ascontiguousarray(out), address="clamp"), **tex},
                         {**cam, **params, "cDirection": direction})
        out = res[..., 0]
    return out


def _away_from(mask: np.ndarray, d: int = 2) -> np.ndarray:
    near = mask.copy()
    for dy in range(-d, d + 1):
        for dx in range(-d, d + 1):
            near |= np.roll(np.roll(mask, dy, 0), dx, 1)
    return ~near


def _window_extent(gbuf) -> np.ndarray:
    """Per pixel, the largest distance from its point to a point of its 5x5 window."""
    p = gbuf.position[..., :3].astype(np.float64)
    out = np.zeros(gbuf.hit.shape)
    for dy in range(-2, 3):
        for dx in range(-2, 3):
            q = np.roll(np.roll(p, -dy, 0), -dx, 1)
            out = np.maximum(out, np.linalg.norm(q - p, axis=-1))
    return out


def test_the_radius_edge_is_the_2d_filters():
    sep = material_params(PASSES[0])
    full = material_params("SSAO/Post/EdgeAwareFilter")
    for k in ("cRadiusTolerance",) + RADIUS:
        assert sep[k] == full[k], k
    assert material_params(PASSES[1])["cRadiusTolerance"] == full["cRadiusTolerance"] > 0.0


def test_it_equals_the_2d_filter_away_from_edges_and_cancels_the_tile(runner):
    gbuf, board_px = slanted_wall_and_board()
    yy, xx = np.mgrid[0:48, 0:64]
    pattern = ((xx & 3) + 4 * (yy & 3)) / 15.0
    occ = np.where(board_px, 0.0, pattern).astype(np.float32)
    r = {"cSampleLengthWorldSpace": SLANTED_R}
    sep = run_separable(runner, occ, gbuf, **r)
    full = run_filter(runner, "EdgeAwareFilter", occ, gbuf, **r)
    assert np.all(np.isfinite(sep)) and sep.min() >= 0.0 and sep.max() <= 1.0
    inner = np.zeros_like(board_px)
    inner[4:-4, 4:-4] = True
    away = inner & gbuf.hit & ~board_px & _away_from(board_px) & _away_from(~gbuf.hit)
    q = material_params(PASSES[0])["cRadiusTolerance"]
    near = _window_extent(gbuf) < 0.25 * q * SLANTED_R
    far = away & near
    assert far.sum() > 300 and (away & ~near).sum() > 300
    np.testing.assert_allclose(sep[far], full[far], atol=1e-5)
    assert np.abs(sep[far] - 0.5).max() < 0.02
    # windows that span more: two 1D radius tests for a diagonal tap's one
    assert np.abs(sep - full)[away & ~near].max() < 0.02
    # the board (0) is not lightened by the wall around it
    assert sep[board_px].max() < 0.05


def test_its_radius_edge_keeps_creases_on_grazing_walls_as_the_2d_filters(runner):
    gbuf, ao = _room_gtao(runner)
    crease = _crease_pixels(gbuf)
    assert crease.sum() > 300
    r = {"cSampleLengthWorldSpace": 0.5}
    without = run_separable(runner, ao, gbuf, **r, cRadiusTolerance=0.0)
    kept = run_separable(runner, ao, gbuf, **r)
    e_without = float(np.abs(without - ao)[crease].mean())
    e_kept = float(np.abs(kept - ao)[crease].mean())
    assert e_without > 0.01, e_without
    assert e_kept < 0.75 * e_without, (e_kept, e_without)
    whole_without = float(np.abs(without - ao)[gbuf.hit].mean())
    whole_kept = float(np.abs(kept - ao)[gbuf.hit].mean())
    assert whole_kept < 0.7 * whole_without, (whole_kept, whole_without)
    assert np.all(np.isfinite(kept)) and kept.min() >= 0.0 and kept.max() <= 1.0
    full = run_filter(runner, "EdgeAwareFilter", ao, gbuf, **r)
    assert float(np.abs(kept - full)[gbuf.hit].mean()) < 0.002


@pytest.mark.parametrize("broken", [dict(cRadiusTolerance=float("nan")),
                                    dict(cRadiusTolerance=-1.0),
                                    dict(cSampleLengthWorldSpace=0.0),
                                    dict(cSampleLengthWorldSpace=float("inf")),
                                    dict(cSampleLengthWorldSpace=float("nan"))])
def test_a_broken_radius_or_tolerance_turns_its_radius_edge_off(runner, broken):
    gbuf, ao = _room_gtao(runner)
    off = run_separable(runner, ao, gbuf, cSampleLengthWorldSpace=0.5, cRadiusTolerance=0.0)
    on = run_separable(runner, ao, gbuf, cSampleLengthWorldSpace=0.5)
    assert np.abs(on - off).max() > 1e-2
    out = run_separable(runner, ao, gbuf, **{"cSampleLengthWorldSpace": 0.5, **broken})
    np.testing.assert_array_equal(out, off)


def test_it_stops_at_a_crease_as_the_2d_filter_does(runner):
    """A floor meeting a wall: dark on one plane, light on the other; the
    normal edge keeps the planes apart in both forms."""
    cam = Camera(position=(0.0, 2.0, 8.0), target=(0.0, 0.0, 0.0))
    floor = Quad((-10.0, 0.0, -2.0), (20.0, 0.0, 0.0), (0.0, 0.0, 12.0))
    wall = Quad((-10.0, 0.0, -2.0), (20.0, 0.0, 0.0), (0.0, 10.0, 0.0))
    gbuf = render(cam, 64, 48, [floor, wall])
    up = gbuf.hit & (gbuf.normal_depth[..., 1] > 0.9)           # the floor's pixels
    occ = np.where(up, 0.2, 0.9).astype(np.float32)
    sep = run_separable(runner, occ, gbuf)
    full = run_filter(runner, "EdgeAwareFilter", occ, gbuf)
    wall_px = gbuf.hit & ~up
    inner = np.zeros_like(up)
    inner[3:-3, 3:-3] = True
    assert (inner & up).sum() > 100 and (inner & wall_px).sum() > 100
    for out in (sep, full):
        assert np.abs(out[inner & up] - 0.2).max() < 0.02
        assert np.abs(out[inner & wall_px] - 0.9).max() < 0.02
