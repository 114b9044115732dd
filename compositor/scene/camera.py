"""The camera: one definition of view, projection and pixel rays.

The rasteriser (G-buffer) and the ray-traced reference both derive from this
class, so a reference pixel and a G-buffer pixel look along the same ray:
pixel (x, y) of a W x H image (y = 0 at the top row of the saved image) is the
ray through the pixel centre, which is where GL rasterises the fragment.

Conventions are OpenGL's: right-handed view space, the camera looks down -Z,
clip-space depth in [-1, 1]. Matrices are float64 numpy arrays, row-major
(``M @ v`` for a column vector ``v``); transpose when uploading to GL.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from compositor.errors import UsageError

_FLOAT32_MAX = float(np.finfo(np.float32).max)


@dataclass(frozen=True)
class Camera:
    position: tuple[float, float, float] = (0.0, 5.0, 20.0)
    target: tuple[float, float, float] = (0.0, 5.0, 0.0)
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    fovy: float = 45.0           # vertical field of view, degrees
    near: float = 0.1
    far: float = 400.0

    def __post_init__(self) -> None:
        vals = (*self.position, *self.target, *self.up, self.fovy, self.near, self.far)
        if not all(math.isfinite(v) for v in vals):
            raise UsageError(f"camera values must be finite: {self}")
        # GL computes in 32-bit floats: a camera whose values or matrices
        # overflow them renders a blank image however valid it is in float64.
        big = [v for v in vals if abs(v) > _FLOAT32_MAX]
        if big:
            raise UsageError(f"camera value {big[0]:g} does not fit GL's 32-bit floats "
                             f"(|value| <= {_FLOAT32_MAX:.3g})")
        if not 0.0 < self.fovy < 180.0:
            raise UsageError(f"camera fovy must be in (0, 180) degrees, got {self.fovy}")
        if not 0.0 < self.near < self.far:
            raise UsageError(f"camera needs 0 < near < far, got near={self.near} far={self.far}")
        with np.errstate(all="ignore"):
            d = np.subtract(self.target, self.position)
        if np.linalg.norm(d) == 0.0:
            raise UsageError("camera position and target coincide")
        if np.linalg.norm(np.cross(d, self.up)) <= 1e-12 * np.linalg.norm(d):
            raise UsageError("camera up vector is parallel to the view direction")
        with np.errstate(all="ignore"):
            view = self.view_matrix().astype(np.float32)
            proj = self.projection_matrix(1.0).astype(np.float32)
            dist = np.float32(np.linalg.norm(d))
        if not (np.isfinite(view).all() and np.isfinite(dist)):
            raise UsageError("camera position and target are too far apart for GL's 32-bit "
                             "floats")
        if not np.isfinite(proj).all():
            raise UsageError(f"camera fovy {self.fovy:g} is too small for GL's 32-bit floats "
                             f"(its projection overflows)")

    @classmethod
    def parse(cls, text: str) -> "Camera":
        """``px,py,pz,tx,ty,tz[,fovy[,near,far]]`` as the CLI takes it."""
        try:
            v = [float(s) for s in text.split(",")]
        except ValueError:
            raise UsageError(f"--camera expects numbers px,py,pz,tx,ty,tz[,fovy[,near,far]], "
                             f"got '{text}'") from None
        if len(v) not in (6, 7, 9):
            raise UsageError(f"--camera expects 6, 7 or 9 numbers "
                             f"(px,py,pz,tx,ty,tz[,fovy[,near,far]]), got {len(v)}")
        kw: dict = {"position": tuple(v[0:3]), "target": tuple(v[3:6])}
        if len(v) >= 7:
            kw["fovy"] = v[6]
        if len(v) == 9:
            kw["near"], kw["far"] = v[7], v[8]
        return cls(**kw)

    def with_(self, **kw) -> "Camera":
        return replace(self, **kw)

    # -- frames ------------------------------------------------------------
    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(right, up, back) unit vectors in world space; the camera looks along -back."""
        got = self.__dict__.get("_basis")
        if got is None:
            eye = np.asarray(self.position, dtype=np.float64)
            f = np.asarray(self.target, dtype=np.float64) - eye
            f /= np.linalg.norm(f)
            r = np.cross(f, np.asarray(self.up, dtype=np.float64))
            r /= np.linalg.norm(r)
            u = np.cross(r, f)
            got = (r, u, -f)
            # A frame asks for the camera's frame several times (auto constants
            # of each program, lights in view space): the camera is frozen, so
            # it is computed once; callers get copies they may change.
            object.__setattr__(self, "_basis", got)
        return got[0].copy(), got[1].copy(), got[2].copy()

    def view_matrix(self) -> np.ndarray:
        got = self.__dict__.get("_view")
        if got is None:
            r, u, b = self.basis()
            eye = np.asarray(self.position, dtype=np.float64)
            got = np.identity(4)
            got[0, :3], got[1, :3], got[2, :3] = r, u, b
            got[:3, 3] = -got[:3, :3] @ eye
            object.__setattr__(self, "_view", got)   # see basis()
        return got.copy()

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """OpenGL perspective projection (gluPerspective)."""
        t = 1.0 / math.tan(math.radians(self.fovy) / 2.0)
        n, f = self.near, self.far
        m = np.zeros((4, 4))
        m[0, 0] = t / aspect
        m[1, 1] = t
        m[2, 2] = (f + n) / (n - f)
        m[2, 3] = 2.0 * f * n / (n - f)
        m[3, 2] = -1.0
        return m

    @property
    def fovy_radians(self) -> float:
        return math.radians(self.fovy)

    # -- rays --------------------------------------------------------------
    def view_rays(self, width: int, height: int,
                  rows: tuple[int, int] | None = None) -> np.ndarray:
        """View-space directions through pixel centres, (H, W, 3), z = -1.

        Row 0 is the top of the image (as saved to PNG / read back flipped).
        ``rows=(y0, y1)`` gives only those rows of the W x H image, with the
        same values, bit for bit, as the whole image's (a tile of a bake).
        """
        tan_y = math.tan(math.radians(self.fovy) / 2.0)
        tan_x = tan_y * width / height
        y0, y1 = (0, height) if rows is None else rows
        xs = ((np.arange(width) + 0.5) / width * 2.0 - 1.0) * tan_x
        ys = (1.0 - (np.arange(y0, y1) + 0.5) / height * 2.0) * tan_y
        d = np.empty((y1 - y0, width, 3))
        d[..., 0] = xs[None, :]
        d[..., 1] = ys[:, None]
        d[..., 2] = -1.0
        return d

    def world_rays(self, width: int, height: int, rows: tuple[int, int] | None = None
                   ) -> tuple[np.ndarray, np.ndarray]:
        """(origin (3,), unit directions (H, W, 3)) of the primary rays in world space
        (``rows`` as :meth:`view_rays`)."""
        r, u, b = self.basis()
        v = self.view_rays(width, height, rows)
        d = v[..., 0:1] * r + v[..., 1:2] * u + v[..., 2:3] * b
        d /= np.linalg.norm(d, axis=-1, keepdims=True)
        return np.asarray(self.position, dtype=np.float64), d
