"""A camera that frames a scene whose file brings none."""
from __future__ import annotations

import math

import numpy as np

from compositor.errors import UsageError
from compositor.scene.camera import Camera

#: From the front (+z) and 15 degrees above: the way model viewers open a
#: model, and it looks into a room open at the front (the Cornell box) rather
#: than at the outside of one of its walls.
FRAME_DIRECTION = (0.0, math.sin(math.radians(15.0)), math.cos(math.radians(15.0)))


def frame_bounds(lo: np.ndarray, hi: np.ndarray, fovy: float = 45.0,
                 direction: tuple[float, float, float] = FRAME_DIRECTION,
                 margin: float = 1.05) -> Camera:
    """A camera looking at the centre of the box [lo, hi] from ``direction``,
    far enough that the box's bounding sphere (times ``margin``) fills the
    vertical field of view, and so the whole box, for any aspect ratio >= 1.

    near and far hug the sphere (nothing is nearer than d - R or farther than
    d + R), which keeps far/near small (about 3) and depth precise.
    """
    lo = np.asarray(lo, dtype=np.float64)
    hi = np.asarray(hi, dtype=np.float64)
    radius = 0.5 * float(np.linalg.norm(hi - lo))
    if not math.isfinite(radius) or radius <= 0.0:
        raise UsageError("cannot frame an empty or zero-size scene")
    centre = 0.5 * (lo + hi)
    d = np.asarray(direction, dtype=np.float64)
    d /= np.linalg.norm(d)
    distance = margin * radius / math.sin(math.radians(fovy) / 2.0)
    near = 0.9 * (distance - radius)
    far = 1.1 * (distance + radius)
    position = centre + distance * d
    return Camera(position=tuple(float(x) for x in position),
                  target=tuple(float(x) for x in centre), fovy=fovy, near=near, far=far)
