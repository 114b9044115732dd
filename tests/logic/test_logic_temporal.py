"""compositor_logic Temporal (compositor.logic.temporal): the frame index, the
history's validity and last frame's view, per frame, in the passes that have them."""
from __future__ import annotations

import numpy as np
import pytest

from compositor import logic
from compositor.logic.temporal import CUT_DEGREES, TemporalListener, is_cut
from compositor.scene.camera import Camera


class Mat:
    name = "m"

    def __init__(self, uniforms):
        self._uniforms = uniforms
        self.values = {}

    def set(self, uniform, value, pass_index=None):
        assert uniform in self._uniforms
        self.values[uniform] = value

    def uniforms(self):
        return list(self._uniforms)


def _frame(number, cam, aspect=4 / 3):
    return logic.FrameInfo(number, cam.view_matrix(), cam.projection_matrix(aspect))


def _turned(cam, degrees):
    d = np.subtract(cam.target, cam.position)
    a = np.radians(degrees)
    rot = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    return cam.with_(target=tuple(np.add(cam.position, rot @ d)))


def test_a_cut_is_a_new_projection_or_a_large_turn():
    cam = Camera()
    v, p = cam.view_matrix(), cam.projection_matrix(1.5)
    assert not is_cut(v, p, v, p)
    moved = cam.with_(position=(3.0, 5.0, 20.0), target=(3.0, 5.0, 0.0))
    assert not is_cut(v, p, moved.view_matrix(), p)            # a move: reprojection's job
    assert not is_cut(v, p, _turned(cam, CUT_DEGREES - 1).view_matrix(), p)
    assert is_cut(v, p, _turned(cam, CUT_DEGREES + 1).view_matrix(), p)
    assert is_cut(v, p, v, cam.with_(fovy=46.0).projection_matrix(1.5))
    assert is_cut(v, p, v, cam.projection_matrix(1.6))
    bad = v.copy()
    bad[0, 0] = np.nan
    assert is_cut(v, p, bad, p)


def test_the_listener_sets_what_each_pass_has():
    inst = logic.CompositorInstance("SSAO/Post/Temporal", "Temporal", (4, 3))
    lis = TemporalListener(inst)
    full = Mat(["cFrameIndex", "cHistoryValid", "cPreviousFromCurrent", "cMaxFrames"])
    noise = Mat(["cFrameIndex", "cTemporalNoise"])
    a = Camera()
    b = a.with_(position=(0.5, 5.0, 20.0), target=(0.5, 5.0, 0.0))
    lis.notify_frame_started(_frame(0, a))
    lis.notify_material_render(0, full)
    lis.notify_material_render(0, noise)
    assert full.values["cFrameIndex"] == 0.0 and full.values["cHistoryValid"] == 0.0
    np.testing.assert_array_equal(full.values["cPreviousFromCurrent"], np.eye(4))
    assert set(noise.values) == {"cFrameIndex"}
    lis.notify_frame_started(_frame(1, b))
    lis.notify_material_render(0, full)
    assert full.values["cFrameIndex"] == 1.0 and full.values["cHistoryValid"] == 1.0
    m = full.values["cPreviousFromCurrent"]
    # a point of b's view space lands where a saw it
    world = np.array([0.2, 4.0, -3.0, 1.0])
    pb = b.view_matrix() @ world
    np.testing.assert_allclose(m @ pb, a.view_matrix() @ world, atol=1e-12)
    # a turn past the cut angle, a requested cut and a new graph (frame 0) restart
    lis.notify_frame_started(_frame(2, _turned(b, 45.0)))
    assert lis.history_valid == 0.0
    lis.notify_frame_started(_frame(3, _turned(b, 45.0)))
    assert lis.history_valid == 1.0
    lis.cut()
    lis.notify_frame_started(_frame(4, _turned(b, 45.0)))
    assert lis.history_valid == 0.0
    lis.notify_frame_started(_frame(0, _turned(b, 45.0)))
    assert lis.history_valid == 0.0
    assert lis.resets == [0, 2, 4, 0]


def test_temporal_is_registered():
    assert "Temporal" in logic.names()
    with pytest.raises(ValueError, match="already registered"):
        logic.register("Temporal", TemporalListener)
