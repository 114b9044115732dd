"""Building meshes from primitives: the scene generators' toolkit, also handy
for tests that need a known piece of geometry (a plane, a box, a sphere).

Every primitive is told which way it faces and winds its triangles to match,
so a face's counter-clockwise winding and its vertex normals always agree
(the :class:`~compositor.scene.model.Mesh` contract): flat faces get their own
vertices and one normal, curved surfaces share vertices along the surface and
get the analytic normal.
"""
from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np

from compositor.scene.model import Mesh

Vec3 = Sequence[float] | np.ndarray


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n > 0.0, n, 1.0)


class MeshBuilder:
    """Accumulates vertices, normals and triangles; :meth:`mesh` makes the Mesh."""

    def __init__(self) -> None:
        self._vertices: list[np.ndarray] = []
        self._normals: list[np.ndarray] = []
        self._faces: list[np.ndarray] = []
        self._count = 0

    @property
    def vertex_count(self) -> int:
        return self._count

    @property
    def triangle_count(self) -> int:
        return int(sum(len(f) for f in self._faces))

    def add(self, vertices: np.ndarray, normals: np.ndarray, faces: np.ndarray) -> None:
        """Add triangles whose ``faces`` index the given ``vertices`` (from 0)."""
        vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
        normals = _unit(np.asarray(normals, dtype=np.float64).reshape(-1, 3))
        faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
        if len(vertices) != len(normals):
            raise ValueError("one normal per vertex")
        if len(faces) and (faces.min() < 0 or faces.max() >= len(vertices)):
            raise ValueError("face index out of range")
        self._vertices.append(vertices)
        self._normals.append(normals)
        self._faces.append(faces + self._count)
        self._count += len(vertices)

    def add_mesh(self, mesh: Mesh) -> None:
        self.add(mesh.vertices, mesh.normals, mesh.faces)

    # -- flat pieces ---------------------------------------------------------
    def polygon(self, points: Sequence[Vec3], facing: Vec3 | None = None) -> None:
        """A flat convex polygon (fan triangulated) with one normal.

        The normal is the polygon's winding normal, flipped to point along
        ``facing`` when that is given (then the order of ``points`` does not
        matter, only their cyclic order)."""
        p = np.asarray(points, dtype=np.float64)
        if len(p) < 3:
            raise ValueError("a polygon needs 3 points")
        # Newell's method: robust winding normal of a planar polygon
        q = np.roll(p, -1, axis=0)
        n = np.array([np.sum((p[:, 1] - q[:, 1]) * (p[:, 2] + q[:, 2])),
                      np.sum((p[:, 2] - q[:, 2]) * (p[:, 0] + q[:, 0])),
                      np.sum((p[:, 0] - q[:, 0]) * (p[:, 1] + q[:, 1]))])
        if np.linalg.norm(n) == 0.0:
            raise ValueError("degenerate polygon")
        if facing is not None and np.dot(n, facing) < 0.0:
            p = p[::-1]
            n = -n
        faces = [(0, k, k + 1) for k in range(1, len(p) - 1)]
        self.add(p, np.repeat(_unit(n)[None, :], len(p), axis=0), np.array(faces))

    def quad(self, a: Vec3, b: Vec3, c: Vec3, d: Vec3, facing: Vec3 | None = None) -> None:
        self.polygon([a, b, c, d], facing)

    # -- curved pieces -------------------------------------------------------
    def surface(self, position: Callable[[np.ndarray, np.ndarray], np.ndarray],
                normal: Callable[[np.ndarray, np.ndarray], np.ndarray],
                us: np.ndarray, vs: np.ndarray) -> None:
        """A smooth parametric patch on the grid ``us`` x ``vs`` with the given
        normals; each quad is wound to agree with the normals."""
        uu, vv = np.meshgrid(np.asarray(us, float), np.asarray(vs, float), indexing="ij")
        p = position(uu, vv).reshape(-1, 3)
        n = _unit(normal(uu, vv).reshape(-1, 3))
        nu, nv = uu.shape
        idx = np.arange(nu * nv).reshape(nu, nv)
        a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
        c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
        tri = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
        self.add(p, n, orient(p, n, tri))

    def mesh(self, name: str, material: str = "BaseWhite") -> Mesh:
        """The Mesh of everything added (vertices no triangle uses are left out)."""
        if self._vertices:
            v = np.concatenate(self._vertices)
            n = np.concatenate(self._normals)
            f = np.concatenate(self._faces)
            used = np.zeros(len(v), dtype=bool)
            used[f.ravel()] = True
            remap = np.cumsum(used) - 1
            v, n, f = v[used], n[used], remap[f]
        else:
            v = np.zeros((0, 3))
            n = np.zeros((0, 3))
            f = np.zeros((0, 3), dtype=np.int64)
        return Mesh(name=name, vertices=v.astype(np.float32), normals=n.astype(np.float32),
                    faces=f.astype(np.uint32), material=material)


def orient(vertices: np.ndarray, normals: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Faces re-wound where their winding normal disagrees with their vertex normals.
    Zero-area triangles are dropped."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    w = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    area2 = np.linalg.norm(w, axis=1)
    keep = area2 > 1e-12 * max(1.0, float(np.max(area2, initial=0.0)))
    f, w = f[keep], w[keep]
    avg = normals[f[:, 0]] + normals[f[:, 1]] + normals[f[:, 2]]
    flip = np.sum(w * avg, axis=1) < 0.0
    f[flip] = f[flip][:, [0, 2, 1]]
    return f


def transform_points(points: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    p = np.asarray(points, dtype=np.float64)
    return p @ matrix[:3, :3].T + matrix[:3, 3]


def rotation_y(degrees: float) -> np.ndarray:
    a = math.radians(degrees)
    c, s = math.cos(a), math.sin(a)
    m = np.identity(4)
    m[0, 0], m[0, 2], m[2, 0], m[2, 2] = c, s, -s, c
    return m


def translation(offset: Vec3) -> np.ndarray:
    m = np.identity(4)
    m[:3, 3] = offset
    return m


# --------------------------------------------------------------------------
# Solids
# --------------------------------------------------------------------------

def box(builder: MeshBuilder, lo: Vec3, hi: Vec3, matrix: np.ndarray | None = None,
        faces: str = "xXyYzZ") -> None:
    """An axis-aligned box [lo, hi] (then moved by ``matrix``), flat-shaded,
    facing out. ``faces`` picks the sides: x/X = -x/+x, y/Y, z/Z."""
    lo = np.asarray(lo, dtype=np.float64)
    hi = np.asarray(hi, dtype=np.float64)
    m = np.identity(4) if matrix is None else np.asarray(matrix, dtype=np.float64)
    corners = np.array([[hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1],
                         hi[2] if i & 4 else lo[2]] for i in range(8)])
    world = transform_points(corners, m)
    centre = transform_points(((lo + hi) / 2.0)[None, :], m)[0]
    sides = {"x": (0, 2, 6, 4), "X": (1, 3, 7, 5), "y": (0, 1, 5, 4),
             "Y": (2, 3, 7, 6), "z": (0, 1, 3, 2), "Z": (4, 5, 7, 6)}
    for key in faces:
        quad = world[list(sides[key])]
        builder.polygon(quad, facing=quad.mean(axis=0) - centre)


def cylinder(builder: MeshBuilder, base: Vec3, radius: float, height: float,
             segments: int = 32, caps: tuple[bool, bool] = (True, True),
             inward: bool = False, arc: tuple[float, float] = (0.0, 360.0)) -> None:
    """A vertical (y) cylinder from ``base`` up ``height``: smooth side, flat caps.

    ``arc`` (degrees; angle a is the direction (cos a, 0, -sin a): 0 is +x,
    90 is -z) limits it to part of the circle (at most 180 degrees with caps);
    ``inward`` turns the side's normals to the axis (a room's curved wall)."""
    base = np.asarray(base, dtype=np.float64)
    a0, a1 = (math.radians(a) for a in arc)
    full = abs((a1 - a0) - 2.0 * math.pi) < 1e-9
    angles = np.linspace(a0, a1, segments + 1)
    sign = -1.0 if inward else 1.0

    def pos(t, h):
        return np.stack([base[0] + radius * np.cos(t), base[1] + h,
                         base[2] - radius * np.sin(t)], axis=-1)

    def nrm(t, h):
        return sign * np.stack([np.cos(t), np.zeros_like(t), -np.sin(t)], axis=-1)

    builder.surface(pos, nrm, angles, np.array([0.0, height]))
    for cap, h, facing in ((caps[0], 0.0, (0, -1, 0)), (caps[1], height, (0, 1, 0))):
        if not cap:
            continue
        ring = pos(angles[:-1] if full else angles, np.full(len(angles) - (1 if full else 0), h))
        if not full:
            ring = np.vstack([ring, [base[0], base[1] + h, base[2]]])
        builder.polygon(ring, facing=np.asarray(facing) * (-1.0 if inward else 1.0))
    if not full and any(caps):
        # the two cut faces through the axis close the part-cylinder
        axis0, axis1 = base, base + np.array([0.0, height, 0.0])
        for a, out in ((a0, (math.sin(a0), 0.0, math.cos(a0))),
                       (a1, (-math.sin(a1), 0.0, -math.cos(a1)))):
            rim = np.array([math.cos(a), 0.0, -math.sin(a)]) * radius
            builder.quad(axis0, axis0 + rim, axis1 + rim, axis1,
                         facing=np.asarray(out) * (-1.0 if inward else 1.0))


def sphere(builder: MeshBuilder, centre: Vec3, radius: float, subdivisions: int = 4) -> None:
    """An icosphere (uniform triangles, exact normals), facing out."""
    verts, faces = icosphere(subdivisions)
    c = np.asarray(centre, dtype=np.float64)
    builder.add(c + radius * verts, verts, orient(c + radius * verts, verts, faces))


def icosphere(subdivisions: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit icosphere: (vertices, faces); each subdivision splits a triangle in four."""
    t = (1.0 + math.sqrt(5.0)) / 2.0
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
         (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    verts = [np.array(p, dtype=np.float64) / math.sqrt(1.0 + t * t) for p in v]
    faces = list(f)
    for _ in range(subdivisions):
        cache: dict[tuple[int, int], int] = {}

        def mid(i: int, j: int) -> int:
            key = (min(i, j), max(i, j))
            if key not in cache:
                m = verts[i] + verts[j]
                verts.append(m / np.linalg.norm(m))
                cache[key] = len(verts) - 1
            return cache[key]

        new = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    return np.array(verts), np.array(faces, dtype=np.int64)


def sphere_patch(builder: MeshBuilder, centre: Vec3, radius: float,
                 polar: tuple[float, float], azimuth: tuple[float, float],
                 segments: tuple[int, int], inward: bool = False,
                 axis: str = "y") -> None:
    """Part of a sphere: polar angle from the +``axis`` pole and azimuth, in
    degrees; smooth; ``inward`` for a dome seen from inside."""
    c = np.asarray(centre, dtype=np.float64)
    sign = -1.0 if inward else 1.0

    def direction(p, a):
        st, ct = np.sin(p), np.cos(p)
        if axis == "y":
            return np.stack([st * np.cos(a), ct, -st * np.sin(a)], axis=-1)
        if axis == "z":
            return np.stack([st * np.cos(a), st * np.sin(a), ct], axis=-1)
        if axis == "-z":
            return np.stack([st * np.cos(a), st * np.sin(a), -ct], axis=-1)
        raise ValueError(f"axis {axis!r}")

    ps = np.radians(np.linspace(polar[0], polar[1], segments[0] + 1))
    az = np.radians(np.linspace(azimuth[0], azimuth[1], segments[1] + 1))
    builder.surface(lambda p, a: c + radius * direction(p, a),
                    lambda p, a: sign * direction(p, a), ps, az)
