"""The free-look camera."""
from __future__ import annotations

import math

import numpy as np
import pytest

from compositor.scene.camera import Camera
from compositor.viewer.camera import (LOOK_SENSITIVITY, PITCH_LIMIT, FlyCamera, camera_argument,
                                      default_speed)

HOME = Camera((0.0, 5.0, 20.0), (0.0, 5.0, 0.0), fovy=45.0, near=0.1, far=400.0)


def test_unmoved_camera_is_the_home_camera_itself():
    cam = FlyCamera(HOME, speed=2.0)
    assert cam.camera() is HOME
    cam.update(1.0)                 # nothing held: no move
    cam.look(0, 0)
    assert cam.camera() is HOME and not cam.moved


def test_looking_right_and_down():
    cam = FlyCamera(HOME)
    cam.look(100, 0)                # mouse to the right: turn right (+x for a -z view)
    f = cam.forward()
    assert f[0] > 0 and abs(f[1]) < 1e-12
    assert math.isclose(cam.yaw, -100 * LOOK_SENSITIVITY)
    cam.look(0, 50)                 # mouse down: look down
    assert cam.forward()[1] < 0
    c = cam.camera()
    assert c.position == HOME.position
    # The target stays at the home distance (20) along the view.
    assert np.linalg.norm(np.subtract(c.target, c.position)) == pytest.approx(20.0)
    assert (c.fovy, c.near, c.far, c.up) == (HOME.fovy, HOME.near, HOME.far, HOME.up)


def test_pitch_stops_short_of_the_poles():
    cam = FlyCamera(HOME)
    cam.look(0, -1e6)
    assert cam.pitch == pytest.approx(PITCH_LIMIT)
    cam.camera()                    # still a valid Camera (up not parallel to the view)
    cam.look(0, 2e6)
    assert cam.pitch == pytest.approx(-PITCH_LIMIT)


def test_flying_moves_at_speed_along_the_view():
    cam = FlyCamera(HOME, speed=2.0)
    cam.hold("forward", True)
    assert cam.update(0.25)
    assert np.allclose(cam.position, (0.0, 5.0, 19.5))
    cam.fast = True
    cam.update(0.125)
    assert np.allclose(cam.position, (0.0, 5.0, 18.5))     # 4x while Shift is held
    cam.fast = False
    cam.hold("forward", False)
    cam.hold("right", True)
    cam.hold("up", True)
    cam.update(0.1)
    d = cam.position - np.array([0.0, 5.0, 18.5])
    assert np.linalg.norm(d) == pytest.approx(0.2)         # diagonal at the same speed
    assert d[0] > 0 and d[1] > 0 and abs(d[2]) < 1e-12
    # A long frame (a rebuild) moves at most a quarter second.
    before = cam.position.copy()
    cam.update(10.0)
    assert np.linalg.norm(cam.position - before) == pytest.approx(2.0 * 0.25)


def test_opposite_keys_cancel_and_lost_focus_releases():
    cam = FlyCamera(HOME)
    cam.hold("left", True)
    cam.hold("right", True)
    assert not cam.update(1.0)
    cam.release_all()
    assert cam.held == set()
    with pytest.raises(KeyError):
        cam.hold("sideways", True)


def test_reset_and_new_home():
    cam = FlyCamera(HOME, speed=1.0)
    cam.look(30, 10)
    cam.hold("forward", True)
    cam.update(1.0)
    cam.reset()
    assert cam.camera() is HOME and cam.yaw == 0.0
    other = Camera((-4, 3, 24.2), (2, 5.2, -30))
    cam.reset(other, speed=7.0)
    assert cam.camera() is other and cam.speed == 7.0
    # The home camera's pitch is kept: a reset view looks where the home one does.
    cam.look(1e-9, 0)
    f = np.subtract(other.target, other.position)
    assert np.allclose(cam.forward(), f / np.linalg.norm(f), atol=1e-6)


def test_nearly_vertical_home_camera():
    top = Camera((0.0, 10.0, 0.0), (0.0, 0.0, 0.001))
    cam = FlyCamera(top)
    cam.look(10, 0)
    c = cam.camera()
    assert all(math.isfinite(v) for v in (*c.position, *c.target))


def test_speed_steps_and_default():
    cam = FlyCamera(HOME, speed=1.0)
    cam.change_speed(2)
    assert cam.speed == pytest.approx(1.5625)
    cam.change_speed(-1e9)
    assert cam.speed > 0
    assert default_speed(17.3) == pytest.approx(3.46)
    assert default_speed(float("nan")) == 1.0 and default_speed(0.0) == 1.0


def test_camera_argument_round_trips_exactly():
    cam = FlyCamera(HOME)
    cam.look(17, -3)
    c = cam.camera()
    back = Camera.parse(camera_argument(c))
    assert (back.position, back.target, back.fovy, back.near, back.far) == \
        (c.position, c.target, c.fovy, c.near, c.far)
