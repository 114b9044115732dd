"""frame_bounds: any box, all in view, tight near and far."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from compositor.errors import UsageError
from compositor.scene.framing import frame_bounds

from scene_testlib import box_corners, project

coord = st.floats(-1e4, 1e4, allow_nan=False)
size = st.floats(1e-3, 1e3, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(cx=coord, cy=coord, cz=coord, sx=size, sy=size, sz=size)
def test_every_box_is_framed(cx, cy, cz, sx, sy, sz):
    lo = np.array([cx, cy, cz])
    hi = lo + np.array([sx, sy, sz])
    cam = frame_bounds(lo, hi)
    corners = box_corners(lo, hi)
    for aspect in (1.0, 4 / 3, 2.0):
        ndc = project(cam, corners, aspect)
        assert np.all(np.abs(ndc) < 1.0)
    eye = np.array(cam.position)
    dist = np.linalg.norm(corners - eye, axis=1)
    assert cam.near < dist.min() and cam.far > dist.max()
    assert cam.far / cam.near < 3.0


def test_degenerate_bounds():
    with pytest.raises(UsageError):
        frame_bounds(np.zeros(3), np.zeros(3))
    with pytest.raises(UsageError):
        frame_bounds(np.zeros(3), np.array([np.inf, 0, 0]))


def test_looks_from_the_front_and_above():
    cam = frame_bounds(np.array([-5, 0, -5]), np.array([5, 10, 5]))
    assert cam.target == (0, 5, 0)
    assert cam.position[0] == 0 and cam.position[1] > 5 and cam.position[2] > 5
    assert cam.fovy == 45.0
