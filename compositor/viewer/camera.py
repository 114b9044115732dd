"""The free-look camera of the browser: mouse to look, keys to fly.

Yaw turns about the scene's up vector, pitch tilts towards it (clamped short
of the pole, where yaw would lose its meaning); keys move along the view
direction, sideways and along up, at ``speed`` scene units per second (held
Shift: 4x, held Ctrl: 1/4). The camera keeps the distance from the home
camera's position to its target, so :meth:`FlyCamera.camera` always has a
meaningful target (the ``--camera`` string the overlay shows reproduces the
view in ``compositor render``).

Until the camera is moved it returns the home :class:`Camera` itself, bit for
bit, so the first frame of the browser and a headless render with the
sample's camera see the same matrices.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from compositor.scene.camera import Camera

#: Radians of turn per pixel of mouse movement.
LOOK_SENSITIVITY = 0.004
#: Pitch stops this far short of straight up or down.
PITCH_LIMIT = math.radians(89.0)
SPEED_STEP = 1.25
MIN_SPEED, MAX_SPEED = 1e-3, 1e4

#: Movement directions: (forward, right, up) components.
MOVES = {"forward": (1, 0, 0), "back": (-1, 0, 0), "left": (0, -1, 0), "right": (0, 1, 0),
         "down": (0, 0, -1), "up": (0, 0, 1)}


def default_speed(extent: float) -> float:
    """A fifth of the scene's size per second: a room crossed in five seconds."""
    if not math.isfinite(extent) or extent <= 0:
        return 1.0
    return max(MIN_SPEED, 0.2 * extent)


@dataclass
class FlyCamera:
    home: Camera
    speed: float = 1.0
    position: np.ndarray = field(init=False)
    yaw: float = field(init=False, default=0.0)
    pitch: float = field(init=False, default=0.0)
    #: Movement directions held down (names of :data:`MOVES`).
    held: set[str] = field(init=False, default_factory=set)
    fast: bool = field(init=False, default=False)
    slow: bool = field(init=False, default=False)
    _moved: bool = field(init=False, default=False)

    def __post_init__(self) -> None:
        self.reset()

    # -- frame -------------------------------------------------------------
    def _axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(up, forward at yaw 0 in the horizontal plane, left at yaw 0)."""
        up = np.asarray(self.home.up, dtype=np.float64)
        up = up / np.linalg.norm(up)
        d = np.subtract(self.home.target, self.home.position).astype(np.float64)
        flat = d - np.dot(d, up) * up
        if np.linalg.norm(flat) < 1e-9 * max(np.linalg.norm(d), 1e-300):
            # Looking straight along up: any horizontal direction will do.
            helper = np.array([1.0, 0.0, 0.0]) if abs(up[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
            flat = helper - np.dot(helper, up) * up
        f0 = flat / np.linalg.norm(flat)
        return up, f0, np.cross(up, f0)

    def forward(self) -> np.ndarray:
        up, f0, l0 = self._axes()
        horizontal = math.cos(self.yaw) * f0 + math.sin(self.yaw) * l0
        return math.cos(self.pitch) * horizontal + math.sin(self.pitch) * up

    def right(self) -> np.ndarray:
        up, _, _ = self._axes()
        r = np.cross(self.forward(), up)
        n = np.linalg.norm(r)
        return r / n if n > 0 else np.cross(self.forward(), self._axes()[1])

    @property
    def distance(self) -> float:
        return float(np.linalg.norm(np.subtract(self.home.target, self.home.position)))

    @property
    def moved(self) -> bool:
        return self._moved

    # -- input ---------------------------------------------------------------
    def reset(self, home: Camera | None = None, speed: float | None = None) -> None:
        """Back to the home camera (a new one when given)."""
        if home is not None:
            self.home = home
        if speed is not None:
            self.speed = speed
        self.position = np.asarray(self.home.position, dtype=np.float64).copy()
        up, _, _ = self._axes()
        d = np.subtract(self.home.target, self.home.position).astype(np.float64)
        d /= np.linalg.norm(d)
        self.yaw = 0.0
        self.pitch = math.asin(max(-1.0, min(1.0, float(np.dot(d, up)))))
        self.pitch = max(-PITCH_LIMIT, min(PITCH_LIMIT, self.pitch))
        self._moved = False

    def look(self, dx: float, dy: float) -> None:
        """Turn by a mouse movement of (dx, dy) pixels (y down, as glfw reports)."""
        if dx == 0 and dy == 0:
            return
        self.yaw = math.remainder(self.yaw - dx * LOOK_SENSITIVITY, math.tau)
        self.pitch = max(-PITCH_LIMIT, min(PITCH_LIMIT, self.pitch - dy * LOOK_SENSITIVITY))
        self._moved = True

    def hold(self, direction: str, down: bool) -> None:
        if direction not in MOVES:
            raise KeyError(direction)
        if down:
            self.held.add(direction)
        else:
            self.held.discard(direction)

    def release_all(self) -> None:
        """Forget held keys (the window lost focus: their release never comes)."""
        self.held.clear()
        self.fast = self.slow = False

    def change_speed(self, steps: float) -> None:
        self.speed = max(MIN_SPEED, min(MAX_SPEED, self.speed * SPEED_STEP ** steps))

    @property
    def effective_speed(self) -> float:
        return self.speed * (4.0 if self.fast else 1.0) * (0.25 if self.slow else 1.0)

    def update(self, dt: float) -> bool:
        """Move for ``dt`` seconds along the held directions; True if it moved."""
        if not self.held or dt <= 0 or not math.isfinite(dt):
            return False
        f, r, u = 0, 0, 0
        for name in self.held:
            a, b, c = MOVES[name]
            f, r, u = f + a, r + b, u + c
        if f == r == u == 0:
            return False
        up, _, _ = self._axes()
        step = f * self.forward() + r * self.right() + u * up
        step /= np.linalg.norm(step)
        # Dt is capped: one slow frame (a rebuild) must not throw the camera away.
        self.position = self.position + step * self.effective_speed * min(dt, 0.25)
        self._moved = True
        return True

    # -- output ----------------------------------------------------------------
    def camera(self) -> Camera:
        if not self._moved:
            return self.home
        target = self.position + self.forward() * self.distance
        return self.home.with_(position=tuple(float(v) for v in self.position),
                               target=tuple(float(v) for v in target))


def camera_argument(cam: Camera) -> str:
    """The ``--camera`` value of ``cam``, exact (floats by repr)."""
    values = (*cam.position, *cam.target, cam.fovy, cam.near, cam.far)
    return ",".join(repr(float(v)) for v in values)
