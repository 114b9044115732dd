"""SSAO/GTAO against the closed forms of the reference tests (tests/eval/eval_analytic.py).

GTAO's slices integrate the reference's cosine-weighted binary visibility
within r exactly for a height field, up to how well the horizon search finds
the farthest occluder point within r. Points on a back wall (seen nearly face
on, so its pixels are not foreshortened) next to the floor and a side wall,
r = 2, 160x120, each value the mean of the 4x4 tile around the point (the
16 slice rotations a box filter averages).

Stated tolerances, measured: with 16 slices x 32 steps and binary falloff
GTAO is within 0.016 of the closed form at every point, with the default 2
slices x 8 steps within 0.025, both a little light (the floor's pixels are
foreshortened 3-4x from this camera; samples follow each pixel's plane and,
between two samples of one plane, the plane out to r). So: converged
|error| <= 0.025, default error in [-0.01, 0.04]. Before samples followed
the planes the default read 0.06-0.15 too light here.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from compositor.scene.camera import Camera

# the closed forms live beside the reference's tests
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "eval"))
from eval_analytic import corner_floor_ao  # noqa: E402
from ssao_scenes import Plane, pixel_of, render  # noqa: E402
from ssao_techniques import run_technique  # noqa: E402

SIZE = (160, 120)
R = 2.0
CAMERA = Camera(position=(3.0, 4.0, 14.0), target=(1.0, 1.0, 0.0))
#: (s, q): the point (s r, q r, 0) on the back wall z = 0, s r from the side
#: wall x = 0 and q r above the floor y = 0; s > 1 leaves only the floor.
POINTS = [(0.2, 0.2), (0.3, 0.6), (0.6, 0.3), (0.5, 0.5), (1.5, 0.3), (1.5, 0.6)]
CONVERGED = dict(cFalloffRange=0.0, cSliceCount=16.0, cStepsPerSide=32.0)


@pytest.fixture(scope="module")
def corner_gbuffer():
    return render(CAMERA, *SIZE, [Plane((0, 0, 0), (0, 1, 0)), Plane((0, 0, 0), (0, 0, 1)),
                                  Plane((0, 0, 0), (1, 0, 0))])


def _tile_means(ao: np.ndarray) -> np.ndarray:
    out = []
    for s, q in POINTS:
        r, c = pixel_of(CAMERA, *SIZE, (s * R, q * R, 0.0))
        out.append(float(ao[r - 2:r + 2, c - 2:c + 2].mean()))
    return np.array(out)


def _expected() -> np.ndarray:
    return np.array([corner_floor_ao(s, q) for s, q in POINTS])


def test_converged_gtao_meets_the_closed_forms(runner, corner_gbuffer):
    ao = run_technique(runner, "GTAO", corner_gbuffer, cSampleLengthWorldSpace=R, **CONVERGED)
    err = _tile_means(ao) - _expected()
    assert np.all(np.abs(err) <= 0.025), err


def test_default_gtao_is_close_and_errs_light(runner, corner_gbuffer):
    ao = run_technique(runner, "GTAO", corner_gbuffer, cSampleLengthWorldSpace=R)
    err = _tile_means(ao) - _expected()
    assert np.all(err >= -0.01) and np.all(err <= 0.04), err
    # "no occlusion found" would be 1 - expected: 0.14 to 0.61 off
    assert np.all(np.abs(err) < 0.5 * (1.0 - _expected()) + 0.05), err


def test_more_slices_and_steps_converge(runner, corner_gbuffer):
    """The error shrinks with the budget: the estimator converges, not just its noise."""
    coarse = run_technique(runner, "GTAO", corner_gbuffer, cSampleLengthWorldSpace=R)
    fine = run_technique(runner, "GTAO", corner_gbuffer, cSampleLengthWorldSpace=R,
                         **CONVERGED)
    e_coarse = np.abs(_tile_means(coarse) - _expected()).mean()
    e_fine = np.abs(_tile_means(fine) - _expected()).mean()
    assert e_fine < 0.75 * e_coarse, (e_fine, e_coarse)


def test_thin_occluder_compensation_lightens_a_crease(runner, corner_gbuffer):
    """XeGTAO's compensation fades samples far in depth: it can only lighten."""
    base = run_technique(runner, "GTAO", corner_gbuffer, cSampleLengthWorldSpace=R)
    thin = run_technique(runner, "GTAO", corner_gbuffer, cSampleLengthWorldSpace=R,
                         cThinOccluder=2.0)
    hit = corner_gbuffer.hit
    assert np.all(thin[hit] >= base[hit] - 1e-3)
    assert thin[hit].mean() > base[hit].mean() + 0.005


def test_edge_aware_filter_removes_the_tile_pattern_on_a_slanted_plane(runner):
    """A 4x4-periodic pattern on one slanted plane averages to its mean, and a
    depth edge (a board in front) stops the filter."""
    from ssao_scenes import Quad
    from ssao_techniques import run_filter

    cam = Camera(position=(0.0, 0.0, 10.0), target=(0.0, 0.0, 0.0))
    import math
    a = math.radians(60.0)
    wall = Quad((0.0, 0.0, 0.0), (30.0 * math.cos(a), 0.0, -30.0 * math.sin(a)), (0.0, 30.0, 0.0))
    board = Quad((0.0, 0.0, 5.0), (0.6, 0.0, 0.0), (0.0, 0.6, 0.0))
    gbuf = render(cam, 64, 48, [wall, board])
    yy, xx = np.mgrid[0:48, 0:64]
    pattern = ((xx & 3) + 4 * (yy & 3)) / 15.0
    # the board faces the camera (view normal +z), the wall does not
    board_px = gbuf.hit & (gbuf.normal_depth[..., 2] > 0.999)
    occ = np.where(board_px, 0.0, pattern).astype(np.float32)
    # r = 20: the window spans 0.04 r of the wall, within the radius edge
    out = run_filter(runner, "EdgeAwareFilter", occ, gbuf, cSampleLengthWorldSpace=20.0)
    wall_px = gbuf.hit & ~board_px
    inner = np.zeros_like(wall_px)
    inner[4:-4, 4:-4] = True
    # where the whole 5x5 window is wall (a window an edge cuts is fitted by
    # the gradient correction, not averaged), the wall reads the pattern's mean
    far = inner & wall_px
    for dy in range(-2, 3):
        for dx in range(-2, 3):
            far &= ~np.roll(np.roll(board_px, dy, 0), dx, 1)
    edge = ~gbuf.hit          # and away from the wall's own edge against the background
    for d in (-2, -1, 1, 2):
        edge = edge | np.roll(~gbuf.hit, d, 0) | np.roll(~gbuf.hit, d, 1)
    far &= ~edge
    assert far.sum() > 300
    assert np.abs(out[far] - 0.5).max() < 0.02
    # the board (0) is not lightened by the wall around it
    assert out[board_px].max() < 0.05


# --------------------------------------------------------------------------
# The visibility bitmask on the same closed forms, and its thickness
# --------------------------------------------------------------------------

BITMASK_CONVERGED = dict(cSliceCount=16.0, cStepsPerSide=32.0)


@pytest.mark.parametrize("name", ["VisibilityBitmask", "VisibilityBitmaskBackFaces"])
def test_converged_bitmask_meets_the_closed_forms(runner, corner_gbuffer, name):
    """Planes seen from the front are thick: the bitmask must find what GTAO finds
    (measured within 0.02 at every point)."""
    ao = run_technique(runner, name, corner_gbuffer, cSampleLengthWorldSpace=R,
                       **BITMASK_CONVERGED)
    err = _tile_means(ao) - _expected()
    assert np.all(np.abs(err) <= 0.03), err


def test_bitmask_default_is_close(runner, corner_gbuffer):
    ao = run_technique(runner, "VisibilityBitmask", corner_gbuffer, cSampleLengthWorldSpace=R)
    err = _tile_means(ao) - _expected()
    assert np.all(err >= -0.02) and np.all(err <= 0.06), err


@pytest.mark.parametrize("name", ["GTAO", "VisibilityBitmask", "VisibilityBitmaskBackFaces"])
def test_unset_counts_are_the_default_counts_through_the_same_loop(runner, corner_gbuffer, name):
    """Unset counts (0) mean 2 slices x 8 steps, run by the one run-time loop
    that serves every count (no separate default copy: issue 13), so the
    default and 2 x 8 set explicitly are the same picture bit for bit, and
    another count is a different one."""
    unset = run_technique(runner, name, corner_gbuffer, cSampleLengthWorldSpace=R,
                          cSliceCount=0.0, cStepsPerSide=0.0)
    explicit = run_technique(runner, name, corner_gbuffer, cSampleLengthWorldSpace=R,
                             cSliceCount=2.0, cStepsPerSide=8.0)
    one = run_technique(runner, name, corner_gbuffer, cSampleLengthWorldSpace=R,
                        cSliceCount=1.0, cStepsPerSide=8.0)
    assert unset.min() < 0.9
    np.testing.assert_array_equal(unset, explicit)
    assert np.abs(one - explicit).max() > 1e-2


def test_thicker_occluders_hide_more(runner):
    """A sample hides the sectors from its front point to t behind it: a larger
    t hides a superset, so accessibility can only fall as t grows, and a thin
    board above a floor lets light pass under it with a small t."""
    from ssao_scenes import Quad

    cam = Camera(position=(0.0, 3.0, 8.0), target=(0.0, 0.0, 0.0))
    floor = Plane((0, 0, 0), (0, 1, 0))
    board = Quad((0.0, 0.6, 0.0), (1.5, 0.0, 0.0), (0.0, 0.0, 1.5))
    gbuf = render(cam, 96, 72, [floor, board])
    runs = [run_technique(runner, "VisibilityBitmask", gbuf, cSampleLengthWorldSpace=R,
                          cThickness=t) for t in (0.1, 0.5, 1.5, 0.0)]
    hit = gbuf.hit
    for thin, thick in zip(runs, runs[1:]):
        assert np.all(thin[hit] >= thick[hit] - 1e-6)
    # under and beside the board (a few hundred of the 6600 pixels) light passes
    gain = (runs[0] - runs[-1])[hit]
    assert gain.max() > 0.1 and gain.mean() > 0.005, (gain.max(), gain.mean())
