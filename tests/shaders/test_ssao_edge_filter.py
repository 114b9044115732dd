"""SSAO/Post/EdgeAwareFilter's options beyond XeGTAO: the normal edge
(cNormalTolerance) and the gradient correction (cGradientCorrection), on by
default since they measured better against the reference everywhere
(shaders/SSAO/EdgeAwareFilterFP.glsl).

Measured here: on the corner of tests/shaders/test_ssao_gtao.py, converged
GTAO filtered with the depth edge alone moves the pixels within 2 of a
crease by 0.02 on average from their unfiltered values (it averages the two
planes' crease pixels); with both options by under a third of that. A
linear ramp on a plane that a depth edge cuts is kept to 1e-4 with the
correction, and read off by more than 0.005 without it. A 4x4 pattern on a
whole plane still averages to its mean with both options on.
"""
from __future__ import annotations

import math

import numpy as np

from compositor.scene.camera import Camera
from ssao_scenes import Plane, Quad, render
from ssao_techniques import run_filter, run_technique

OPTIONS = dict(cNormalTolerance=0.1, cGradientCorrection=1.0)
#: XeGTAO's filter: the depth edge alone
XEGTAO = dict(cNormalTolerance=0.0, cGradientCorrection=0.0)


def test_the_options_are_the_materials_defaults():
    from ssao_techniques import FILTER_DEFAULTS

    assert {k: FILTER_DEFAULTS["EdgeAwareFilter"][k] for k in OPTIONS} == OPTIONS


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
    cam = Camera(position=(0.0, 0.0, 10.0), target=(0.0, 0.0, 0.0))
    a = math.radians(60.0)
    wall = Quad((0.0, 0.0, 0.0), (30.0 * math.cos(a), 0.0, -30.0 * math.sin(a)),
                (0.0, 30.0, 0.0))
    board = Quad((0.0, 0.0, 5.0), (0.6, 0.0, 0.0), (0.0, 0.6, 0.0))
    gbuf = render(cam, 64, 48, [wall, board])
    board_px = gbuf.hit & (gbuf.normal_depth[..., 2] > 0.999)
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
    out = run_filter(runner, "EdgeAwareFilter", occ, gbuf, **OPTIONS)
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
