"""Analytic G-buffers for the shader tests: ray-cast primitives in numpy.

Pixel geometry is the executor's: rays come from
:meth:`compositor.scene.camera.Camera.view_rays` (pixel centres, row 0 at the
top), so an analytic pixel sees what the rasteriser would put in that pixel.
The encoding is the SSAO G-buffer's (docs/ssao.md):

- ``normal_depth``: view-space unit normal (facing the eye), w = distance from
  the eye / far clip distance;
- ``position``: view-space position, w = 1;
- :meth:`GBuffer.view_depth`: surface 2, the view depth -z (world units),
  derived from ``normal_depth``'s w (so a test that corrupts w corrupts the
  depth the techniques read, and a float16 ``normal_depth`` gives a float16
  depth surface);
- background pixels are (0, 0, 0, 0) in all of them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from compositor.scene.camera import Camera


@dataclass(frozen=True)
class Quad:
    """A parallelogram ``centre + a * u + b * v`` for ``|a|, |b| <= 1`` (world space)."""

    centre: tuple[float, float, float]
    u: tuple[float, float, float]
    v: tuple[float, float, float]


@dataclass(frozen=True)
class Plane:
    """An infinite plane through ``point`` with normal ``normal`` (world space)."""

    point: tuple[float, float, float]
    normal: tuple[float, float, float]


@dataclass(frozen=True)
class Sphere:
    centre: tuple[float, float, float]
    radius: float


Primitive = Quad | Plane | Sphere


@dataclass
class GBuffer:
    normal_depth: np.ndarray        # (H, W, 4) float32
    position: np.ndarray            # (H, W, 4) float32
    camera: Camera
    hit: np.ndarray = field(repr=False, default=None)   # (H, W) bool

    @property
    def size(self) -> tuple[int, int]:
        h, w = self.normal_depth.shape[:2]
        return w, h

    def depth(self) -> np.ndarray:
        """Distance from the eye (world units), 0 for background."""
        return self.normal_depth[..., 3] * self.camera.far

    def view_depth(self) -> np.ndarray:
        """Surface 2: view depth -z = distance / |view ray (x, y, -1)|, (H, W),
        in ``normal_depth``'s dtype; 0 for background, and NaN, Inf or
        negative wherever w is."""
        w, h = self.size
        rays = self.camera.view_rays(w, h)
        w_ = self.normal_depth[..., 3].astype(np.float64)
        with np.errstate(invalid="ignore", over="ignore"):
            z = w_ * self.camera.far / np.linalg.norm(rays, axis=-1)
            return z.astype(self.normal_depth.dtype)


def _to_view(camera: Camera, point, direction=None):
    m = camera.view_matrix()
    p = m[:3, :3] @ np.asarray(point, dtype=np.float64) + m[:3, 3]
    if direction is None:
        return p
    return p, m[:3, :3] @ np.asarray(direction, dtype=np.float64)


def _intersect(prim: Primitive, camera: Camera, dirs: np.ndarray):
    """(t, normal) per ray for unit ``dirs`` from the eye (view space); t = inf on a miss."""
    shape = dirs.shape[:-1]
    t = np.full(shape, np.inf)
    normal = np.zeros(shape + (3,))
    if isinstance(prim, Sphere):
        c = _to_view(camera, prim.centre)
        b = dirs @ c
        disc = b * b - (c @ c - prim.radius ** 2)
        ok = disc >= 0.0
        root = np.sqrt(np.where(ok, disc, 0.0))
        t0 = b - root
        t1 = b + root
        tt = np.where(t0 > 1e-9, t0, t1)
        ok &= tt > 1e-9
        t = np.where(ok, tt, np.inf)
        hit = dirs * np.where(ok, tt, 0.0)[..., None]
        normal = (hit - c) / prim.radius
        return t, normal
    if isinstance(prim, Plane):
        p, n = _to_view(camera, prim.point, prim.normal)
        n = n / np.linalg.norm(n)
        denom = dirs @ n
        with np.errstate(divide="ignore", invalid="ignore"):
            tt = (p @ n) / denom
        ok = np.isfinite(tt) & (tt > 1e-9)
        t = np.where(ok, tt, np.inf)
        normal = np.broadcast_to(n, shape + (3,)).copy()
        return t, normal
    if isinstance(prim, Quad):
        c, u = _to_view(camera, prim.centre, prim.u)
        v = _to_view(camera, np.add(prim.centre, prim.v)) - c
        n = np.cross(u, v)
        n /= np.linalg.norm(n)
        denom = dirs @ n
        with np.errstate(divide="ignore", invalid="ignore"):
            tt = (c @ n) / denom
        hit = dirs * np.where(np.isfinite(tt), tt, 0.0)[..., None] - c
        a = (hit @ u) / (u @ u)
        b = (hit @ v) / (v @ v)
        ok = np.isfinite(tt) & (tt > 1e-9) & (np.abs(a) <= 1.0) & (np.abs(b) <= 1.0)
        t = np.where(ok, tt, np.inf)
        normal = np.broadcast_to(n, shape + (3,)).copy()
        return t, normal
    raise TypeError(prim)


def render(camera: Camera, width: int, height: int, prims: list[Primitive]) -> GBuffer:
    """Ray-cast ``prims`` through every pixel centre into a G-buffer."""
    rays = camera.view_rays(width, height)
    dirs = rays / np.linalg.norm(rays, axis=-1, keepdims=True)
    best = np.full((height, width), np.inf)
    normal = np.zeros((height, width, 3))
    for prim in prims:
        t, n = _intersect(prim, camera, dirs)
        closer = t < best
        best = np.where(closer, t, best)
        normal = np.where(closer[..., None], n, normal)
    hit = np.isfinite(best)
    # normals face the eye, as the G-buffer pass makes them
    facing = np.sum(normal * dirs, axis=-1) > 0.0
    normal = np.where(facing[..., None], -normal, normal)
    pos = dirs * np.where(hit, best, 0.0)[..., None]
    nd = np.zeros((height, width, 4), dtype=np.float32)
    nd[..., :3] = np.where(hit[..., None], normal, 0.0)
    nd[..., 3] = np.where(hit, best / camera.far, 0.0)
    pp = np.zeros((height, width, 4), dtype=np.float32)
    pp[..., :3] = pos
    pp[..., 3] = hit
    return GBuffer(nd, pp, camera, hit)


# --------------------------------------------------------------------------
# Scenes used by the tests
# --------------------------------------------------------------------------

def facing_plane(camera: Camera | None = None, distance: float = 20.0) -> list[Primitive]:
    """An open plane facing the camera (normal along the view axis)."""
    camera = camera or Camera()
    eye = np.asarray(camera.position, dtype=np.float64)
    fwd = np.asarray(camera.target, dtype=np.float64) - eye
    fwd /= np.linalg.norm(fwd)
    return [Plane(tuple(eye + fwd * distance), tuple(-fwd))]


def room(size: float = 10.0) -> list[Primitive]:
    """The Cornell-box room: x, z in [-s/2, s/2], y in [0, s], open at the front (+z)."""
    h = size / 2.0
    return [
        Quad((0.0, 0.0, 0.0), (h, 0.0, 0.0), (0.0, 0.0, h)),        # floor
        Quad((0.0, size, 0.0), (h, 0.0, 0.0), (0.0, 0.0, h)),       # ceiling
        Quad((0.0, h, -h), (h, 0.0, 0.0), (0.0, h, 0.0)),           # back wall
        Quad((-h, h, 0.0), (0.0, 0.0, h), (0.0, h, 0.0)),           # left wall
        Quad((h, h, 0.0), (0.0, 0.0, h), (0.0, h, 0.0)),            # right wall
    ]


#: The Cornell camera of the sample (DEVELOPERS: (0,5,20) -> (0,5,0), fovy 45).
CORNELL_CAMERA = Camera()


def pixel_of(camera: Camera, width: int, height: int, world_point) -> tuple[int, int]:
    """(row, col) of the pixel that sees ``world_point`` (row 0 at the top)."""
    p = _to_view(camera, world_point)
    proj = camera.projection_matrix(width / height)
    clip = proj @ np.append(p, 1.0)
    ndc = clip[:2] / clip[3]
    col = int(np.floor((ndc[0] * 0.5 + 0.5) * width))
    row = int(np.floor((1.0 - (ndc[1] * 0.5 + 0.5)) * height))
    return row, col


def quad_mesh(quad: Quad, divisions: int = 4, flip_winding: bool = False,
              normal_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Triangles of a :class:`Quad` (vertices, per-vertex normals u x v, faces).

    ``flip_winding`` reverses the triangles; ``normal_scale`` multiplies the
    normals (-1 flips them, 0 zeroes them) to feed the G-buffer bad data.
    """
    c, u, v = (np.asarray(x, dtype=np.float64) for x in (quad.centre, quad.u, quad.v))
    a = np.linspace(-1.0, 1.0, divisions + 1)
    aa, bb = np.meshgrid(a, a, indexing="ij")
    verts = c + aa.reshape(-1, 1) * u + bb.reshape(-1, 1) * v
    idx = np.arange((divisions + 1) ** 2).reshape(divisions + 1, divisions + 1)
    q0, q1, q2, q3 = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    faces = np.concatenate([np.stack([q0, q1, q2], -1).reshape(-1, 3),
                            np.stack([q0, q2, q3], -1).reshape(-1, 3)])
    if flip_winding:
        faces = faces[:, ::-1]
    n = np.cross(u, v)
    n = n / np.linalg.norm(n) * normal_scale
    return verts, np.tile(n, (len(verts), 1)), faces


def slanted_wall_and_board() -> tuple[GBuffer, np.ndarray]:
    """A wall at 60 degrees to the view with a small facing board 5 units in
    front of it (the edge-aware filters' edge cases), 64x48; and the board's
    pixels."""
    cam = Camera(position=(0.0, 0.0, 10.0), target=(0.0, 0.0, 0.0))
    a = math.radians(60.0)
    wall = Quad((0.0, 0.0, 0.0), (30.0 * math.cos(a), 0.0, -30.0 * math.sin(a)),
                (0.0, 30.0, 0.0))
    board = Quad((0.0, 0.0, 5.0), (0.6, 0.0, 0.0), (0.0, 0.6, 0.0))
    gbuf = render(cam, 64, 48, [wall, board])
    return gbuf, gbuf.hit & (gbuf.normal_depth[..., 2] > 0.999)
