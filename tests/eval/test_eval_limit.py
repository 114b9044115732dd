"""The screen-space limit (compositor.eval.limit) is a measuring instrument, so
it is validated against the ray-traced reference where both must agree.

On a floor beside a wall seen from the open side, nothing within the radius
is hidden from the camera: every point behind the depth buffer is inside the
floor or the wall, so marching rays against the G-buffer with infinite
thickness decides every ray exactly as ray casting does, and the limit must
equal the reference up to the two estimators' noise. The same scene with a
thin thickness must agree as well (the planes are thick), while a board
floating above the floor hides the floor under it from the camera: there
the infinite-thickness limit sees a solid block and must be darker than the
reference, a thin one (t = r/20) much less.
"""
from __future__ import annotations

import numpy as np
import pytest

from compositor import Resources
from compositor.eval.limit import LIMIT_CHAIN, gap_markdown, parse_thicknesses
from compositor.eval.reference import bake_reference
from compositor.eval.shapes import quad
from compositor.errors import UsageError
from compositor.scene.camera import Camera
from compositor.scene.model import Scene

SIZE = (96, 72)
RADIUS = 1.0
RAYS = 256
#: Pixels this close to the border are skipped: their rays leave the screen,
#: where a depth buffer holds nothing (the limit never blocks there).
MARGIN = 14


def _scene(with_board: bool = False) -> Scene:
    half = 20.0
    meshes = [quad("floor", (half, 0.0, 0.0), (0.0, 0.0, half), (half, 0.0, 0.0)),
              quad("wall", (0.0, half, 0.0), (0.0, half, 0.0), (0.0, 0.0, half))]
    if with_board:
        # 0.3 above the floor, seen from above: the floor under it is hidden
        meshes.append(quad("board", (2.5, 0.3, 0.0), (0.0, 0.0, 1.2), (1.2, 0.0, 0.0)))
    cam = Camera(position=(7.0, 5.0, 2.0), target=(0.5, 0.5, 0.0), fovy=45.0, near=0.1,
                 far=100.0)
    return Scene("limit-check", meshes, camera=cam)


@pytest.fixture(scope="module")
def res():
    with Resources.from_cfg() as r:
        yield r


def _limit(res, scene: Scene, thickness: float) -> np.ndarray:
    with res.compile(LIMIT_CHAIN, SIZE) as g:
        g.set_param("cSampleInScreenspace", 0.0)
        g.set_param("cSampleLengthWorldSpace", RADIUS)
        g.set_param("cRayCount", float(RAYS))
        g.set_param("cMarchThickness", thickness)
        return g.render(scene).image[..., 0].copy()


def _interior(a: np.ndarray) -> np.ndarray:
    return a[MARGIN:-MARGIN, MARGIN:-MARGIN]


def _blocks(a: np.ndarray, k: int = 4) -> np.ndarray:
    h, w = (a.shape[0] // k) * k, (a.shape[1] // k) * k
    return a[:h, :w].reshape(h // k, k, w // k, k).mean(axis=(1, 3))


@pytest.mark.parametrize("thickness", [0.0, 0.25])
def test_limit_equals_the_reference_where_nothing_is_hidden(res, thickness):
    scene = _scene()
    ref = bake_reference(scene, SIZE, RADIUS, RAYS, cache=False).ao
    lim = _limit(res, scene, thickness)
    r, l = _interior(ref), _interior(lim)
    assert np.all(np.isfinite(r)), "the check's scene must fill the interior"
    # the scene has real occlusion to agree on: the crease reads about 1/2
    assert r.min() < 0.65 and (r < 0.95).mean() > 0.1
    # no bias: the means agree to a few thousandths (either estimator's
    # noise, 256 low-discrepancy rays over ~2000 pixels, is far below that)
    assert abs(float(l.mean() - r.mean())) < 0.004, (l.mean(), r.mean())
    # and pixel for pixel up to noise: 4x4 block means within 0.03, RMSE of
    # single pixels within 256-ray noise (sqrt(a(1-a)/256) <= 0.031)
    assert np.abs(_blocks(l) - _blocks(r)).max() < 0.03
    assert float(np.sqrt(np.mean((l - r) ** 2))) < 0.03


def test_infinite_thickness_fills_what_the_camera_cannot_see(res):
    """Under the board the floor is hidden: infinite thickness takes the board
    for a block down to the floor, which ray casting does not."""
    scene = _scene(with_board=True)
    ref = _interior(bake_reference(scene, SIZE, RADIUS, RAYS, cache=False).ao)
    inf = _interior(_limit(res, scene, 0.0))
    thin = _interior(_limit(res, scene, 0.05))
    ok = np.isfinite(ref)
    # the floor around the board's shadow (a few dozen pixels) reads far darker
    # with infinite thickness; with t = r/20 (the board has none) about as the reference
    n_inf = int(((ref - inf)[ok] > 0.1).sum())
    n_thin = int(((ref - thin)[ok] > 0.1).sum())
    assert n_inf > 20, n_inf
    assert n_thin < n_inf / 3, (n_thin, n_inf)


def test_thickness_list_parsing():
    assert parse_thicknesses(None) == (1.0, 0.5, 0.25, 0.0)
    assert parse_thicknesses("0.5, inf") == (0.5, 0.0)
    with pytest.raises(UsageError, match="not a number"):
        parse_thicknesses("half")
    with pytest.raises(UsageError, match=">= 0"):
        parse_thicknesses("-1")


def test_gap_table_names_each_technique_and_its_gap():
    from compositor.eval.records import EvalRecord

    def rec(t, f, psnr):
        return EvalRecord(t, f, 1.0, 0.1, 0.1, psnr, 0.9, 0.1, "s", (4, 4), 1.0, 8,
                          params={"cRayCount": 128.0})
    limits = [rec("Screen-space limit", "t = 1r", 30.0), rec("Screen-space limit", "t = inf", 20.0)]
    text = gap_markdown([rec("GTAO", "EdgeAwareFilter", 27.5)], limits)
    assert "| GTAO | EdgeAwareFilter | 27.50 | -2.50 |" in text
    assert "t = 1r, 30.00 dB" in text
