"""SSAO/VisibilityBitmaskBackFaces where only the measured thickness can see
the occluder: a floor point beside a box taller than r, seen from straight
above (shaders/SSAO/VisibilityBitmask.glsl, SSAO_BACKFACE_DEPTH).

The camera sees the box's top and the floor, never the box's side, so every
sample on the box has its front point (the top, 2r up) beyond r of the
floor point; what lies within r is the inside of the box below the top:
the part of each sample's segment, top to bottom, within r. With that part
hidden, converged, the point reads the floor-beside-a-wall closed form
(tests/eval/eval_analytic.py, wall_ao): measured within 0.03 of it at
s = 0.25, 0.5 and 0.75 (160x160). A bitmask that asks only whether the
front point is within r (the constant-thickness technique) sees nothing.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from compositor.scene.camera import Camera

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "eval"))
from eval_analytic import wall_ao  # noqa: E402
from ssao_harness import Texture, camera_uniforms, depth_texture  # noqa: E402
from ssao_scenes import Quad, pixel_of, render  # noqa: E402
from ssao_techniques import TECHNIQUES  # noqa: E402

SIZE = 160
R = 1.0
BOX_HEIGHT = 2.0 * R
CONVERGED = {"cSliceCount": 16.0, "cStepsPerSide": 32.0}


def _scene(s: float):
    """Floor y = 0, a box over x < 0 of height 2r, the camera 30 above x = s r."""
    floor = Quad((0.0, 0.0, 0.0), (20.0, 0.0, 0.0), (0.0, 0.0, 20.0))
    top = Quad((-10.0, BOX_HEIGHT, 0.0), (10.0, 0.0, 0.0), (0.0, 0.0, 20.0))
    cam = Camera(position=(s * R, 30.0, 0.0), target=(s * R, 0.0, 0.0), up=(0.0, 0.0, -1.0),
                 fovy=10.0, near=1.0, far=100.0)
    gbuf = render(cam, SIZE, SIZE, [floor, top])
    z = gbuf.view_depth()
    # the box's back face under its top: its bottom, on the floor (view depth 30)
    with np.errstate(invalid="ignore"):
        back = np.where(gbuf.hit & (z < 29.0), 30.0, 0.0).astype(np.float32)
    return cam, gbuf, back


def _run(runner, name: str, gbuf, back) -> np.ndarray:
    tech = TECHNIQUES[name]
    textures = {"sNormalDepth": gbuf.normal_depth, "sDepth": depth_texture(gbuf.view_depth())}
    if name == "VisibilityBitmaskBackFaces":
        textures["sBackDepth"] = Texture(back, address="clamp")
    params = {**tech.params, **CONVERGED, "cSampleLengthWorldSpace": R}
    out = runner.run(tech.fragment, gbuf.size, textures,
                     {**camera_uniforms(gbuf.camera, *gbuf.size), **params})
    return out[..., 0]


def _at_point(img: np.ndarray, cam: Camera, s: float) -> float:
    row, col = pixel_of(cam, SIZE, SIZE, (s * R, 0.0, 0.0))
    # a few pixels around the point average the slices' 4x4 tile
    return float(img[row - 2:row + 2, col - 2:col + 2].mean())


@pytest.mark.parametrize("s", [0.25, 0.5, 0.75])
def test_measured_segments_within_r_find_the_hidden_wall(runner, s):
    cam, gbuf, back = _scene(s)
    row, col = pixel_of(cam, SIZE, SIZE, (s * R, 0.0, 0.0))
    assert gbuf.hit[row, col] and abs(gbuf.view_depth()[row, col] - 30.0) < 1e-3   # floor
    got = _at_point(_run(runner, "VisibilityBitmaskBackFaces", gbuf, back), cam, s)
    assert abs(got - wall_ao(s)) < 0.03, (got, wall_ao(s))


def test_the_constant_thickness_bitmask_cannot_see_it(runner):
    s = 0.5
    cam, gbuf, back = _scene(s)
    got = _at_point(_run(runner, "VisibilityBitmask", gbuf, back), cam, s)
    assert got > wall_ao(s) + 0.1, (got, wall_ao(s))
