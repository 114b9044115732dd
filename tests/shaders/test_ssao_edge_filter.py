"""SSAO/Post/EdgeAwareFilter's options beyond XeGTAO: the normal edge
(cNormalTolerance), the gradient correction (cGradientCorrection) and the
radius edge (cRadiusTolerance), on by default since they measured better
against the reference (shaders/SSAO/EdgeAwareFilterFP.glsl).

Measured here: on the corner of tests/shaders/test_ssao_gtao.py, converged
GTAO filtered with the depth edge alone moves the pixels within 2 of a
crease by 0.02 on average from their unfiltered values (it averages the two
planes' crease pixels); with both options by under a third of that. A
linear ramp on a plane that a depth edge cuts is kept to 1e-4 with the
correction, and read off by more than 0.005 without it. A 4x4 pattern on a
whole plane still averages to its mean with all options on, where the
window spans little of the radius. In the Cornell room at r = 0.5 the
walls seen at a grazing angle carry the crease's whole profile in 2 or 3
pixels; the radius edge takes a third off the filter's mean departure from
converged GTAO there (0.016 against 0.025 at 160x120) and 40% off the
whole image's (0.0047 against 0.0080).
"""
from __future__ import annotations


import numpy as np
import pytest

from compositor.scene.camera import Camera
from ssao_scenes import CORNELL_CAMERA, Plane, render, room, slanted_wall_and_board
from ssao_techniques import material_params, run_filter, run_technique

OPTIONS = dict(cNormalTolerance=0.1, cGradientCorrection=1.0, cRadiusTolerance=0.5)
#: XeGTAO's filter: the depth edge alone
XEGTAO = dict(cNormalTolerance=0.0, cGradientCorrection=0.0, cRadiusTolerance=0.0)
RADIUS = ("cSampleInScreenspace", "cSampleLengthScreenSpace", "cSampleLengthWorldSpace")


def test_the_options_are_the_materials_defaults():
    from ssao_techniques import FILTER_DEFAULTS

    assert {k: FILTER_DEFAULTS["EdgeAwareFilter"][k] for k in OPTIONS} == OPTIONS


def test_the_filter_takes_the_techniques_radius():
    """The radius edge is relative to the techniques' r: the filter's
    material must start from the same sample-length defaults."""
    filt = material_params("SSAO/Post/EdgeAwareFilter")
    for tech in ("SSAO/GTAO", "SSAO/VisibilityBitmask", "SSAO/HemisphereMC"):
        assert {k: filt[k] for k in RADIUS} == {k: material_params(tech)[k] for k in RADIUS}


def _crease_pixels(gbuf) -> np.ndarray:
    """Geometry pixels with a pixel of another normal within 2 (not at the border)."""
    n = gbuf.normal_depth[..., :3]
    near = np.zeros(gbuf.hit.shape, bool)
    for dy in range(-2, 3):
        for dx in range(-2, 3):
            other = np.roll(np.roll(n, dy, 0), dx, 1)
            near |= np.sum(n * other, axis=-1) < 0.9
    near &= gbuf.hit
    near[:3] = near[-3:] = False
    near[:, :3] = near[:, -3:] = False
    return near


def test_normal_edge_and_correction_keep_a_crease(runner):
    cam = Camera(position=(3.0, 4.0, 14.0), target=(1.0, 1.0, 0.0))
    gbuf = render(cam, 160, 120, [Plane((0, 0, 0), (0, 1, 0)), Plane((0, 0, 0), (0, 0, 1)),
                                  Plane((0, 0, 0), (1, 0, 0))])
    ao = run_technique(runner, "GTAO", gbuf, cSampleLengthWorldSpace=2.0, cFalloffRange=0.0,
                       cSliceCount=16.0, cStepsPerSide=32.0)
    crease = _crease_pixels(gbuf)
    assert crease.sum() > 200
    plain = run_filter(runner, "EdgeAwareFilter", ao, gbuf, **XEGTAO)
    kept = run_filter(runner, "EdgeAwareFilter", ao, gbuf, **OPTIONS)
    e_plain = float(np.abs(plain - ao)[crease].mean())
    e_kept = float(np.abs(kept - ao)[crease].mean())
    assert e_plain > 0.01, e_plain
    assert e_kept < 0.33 * e_plain, (e_kept, e_plain)
    assert np.all(np.isfinite(kept)) and kept.min() >= 0.0 and kept.max() <= 1.0


def _wall_and_board():
    gbuf, board_px = slanted_wall_and_board()
    return gbuf, board_px, gbuf.hit & ~board_px


def test_gradient_correction_keeps_a_ramp_that_an_edge_cuts(runner):
    gbuf, board_px, wall_px = _wall_and_board()
    yy, xx = np.mgrid[0:48, 0:64]
    ramp = 0.3 + 0.008 * xx + 0.004 * yy
    occ = np.where(board_px, 0.0, ramp).astype(np.float32)
    # wall pixels whose window the board cuts, away from the wall's own edges
    cut = np.zeros_like(wall_px)
    for d in (-2, -1, 1, 2):
        cut |= np.roll(board_px, d, 0) | np.roll(board_px, d, 1)
    cut &= wall_px
    inner = np.zeros_like(cut)
    inner[4:-4, 4:-4] = True
    cut &= inner
    assert cut.sum() > 20
    plain = run_filter(runner, "EdgeAwareFilter", occ, gbuf, **XEGTAO)
    fixed = run_filter(runner, "EdgeAwareFilter", occ, gbuf, cNormalTolerance=0.0,
                       cGradientCorrection=1.0)
    assert np.abs(plain - occ)[cut].max() > 0.005
    assert np.abs(fixed - occ)[cut].max() < 1e-4


def test_the_pattern_still_averages_out_with_both_options(runner):
    gbuf, board_px, wall_px = _wall_and_board()
    yy, xx = np.mgrid[0:48, 0:64]
    pattern = ((xx & 3) + 4 * (yy & 3)) / 15.0
    occ = np.where(board_px, 0.0, pattern).astype(np.float32)
    # r = 20: the window (at most 2.8 pixels of 0.26 units) spans 0.04 r
    out = run_filter(runner, "EdgeAwareFilter", occ, gbuf, cSampleLengthWorldSpace=20.0,
                     **OPTIONS)
    # wall pixels whose whole 5x5 window is wall (a cut window is fitted, not averaged)
    far = wall_px.copy()
    for dy in range(-2, 3):
        for dx in range(-2, 3):
            far &= np.roll(np.roll(wall_px, dy, 0), dx, 1)
    far[:4] = far[-4:] = False
    far[:, :4] = far[:, -4:] = False
    assert far.sum() > 300
    assert np.abs(out[far] - 0.5).max() < 0.02
    assert out[board_px].max() < 0.05


def _room_gtao(runner, r: float = 0.5):
    gbuf = render(CORNELL_CAMERA, 160, 120, room())
    ao = run_technique(runner, "GTAO", gbuf, cSampleLengthWorldSpace=r, cFalloffRange=0.0,
                       cSliceCount=16.0, cStepsPerSide=32.0)
    return gbuf, ao


def test_radius_edge_keeps_creases_on_grazing_walls(runner):
    gbuf, ao = _room_gtao(runner)
    crease = _crease_pixels(gbuf)
    assert crease.sum() > 300
    # on the walls seen at a grazing angle the profile is steep in pixels:
    # neighbours along the receding direction differ by more than 0.2
    step = np.abs(np.diff(ao, axis=0))
    assert step[crease[1:] & crease[:-1]].max() > 0.2
    without = run_filter(runner, "EdgeAwareFilter", ao, gbuf, cSampleLengthWorldSpace=0.5,
                         **{**OPTIONS, "cRadiusTolerance": 0.0})
    kept = run_filter(runner, "EdgeAwareFilter", ao, gbuf, cSampleLengthWorldSpace=0.5,
                      **OPTIONS)
    e_without = float(np.abs(without - ao)[crease].mean())
    e_kept = float(np.abs(kept - ao)[crease].mean())
    assert e_without > 0.01, e_without
    assert e_kept < 0.75 * e_without, (e_kept, e_without)
    whole_without = float(np.abs(without - ao)[gbuf.hit].mean())
    whole_kept = float(np.abs(kept - ao)[gbuf.hit].mean())
    assert whole_kept < 0.7 * whole_without, (whole_kept, whole_without)
    assert np.all(np.isfinite(kept)) and kept.min() >= 0.0 and kept.max() <= 1.0


@pytest.mark.parametrize("broken", [dict(cRadiusTolerance=float("nan")),
                                    dict(cRadiusTolerance=-1.0),
                                    dict(cSampleLengthWorldSpace=0.0),
                                    dict(cSampleLengthWorldSpace=float("inf")),
                                    dict(cSampleLengthWorldSpace=float("nan"))])
def test_a_broken_radius_or_tolerance_turns_the_radius_edge_off(runner, broken):
    gbuf, ao = _room_gtao(runner)
    off = run_filter(runner, "EdgeAwareFilter", ao, gbuf, cSampleLengthWorldSpace=0.5,
                     **{**OPTIONS, "cRadiusTolerance": 0.0})
    out = run_filter(runner, "EdgeAwareFilter", ao, gbuf,
                     **{"cSampleLengthWorldSpace": 0.5, **OPTIONS, **broken})
    np.testing.assert_array_equal(out, off)
