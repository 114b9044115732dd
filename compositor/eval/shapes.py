"""Meshes with known ambient occlusion, to validate the reference baker against analysis.

Planes, rooms, boxes, bowls and spheres as :class:`Mesh` objects (float32
vertices, unit normals, counter-clockwise faces whose winding agrees with the
normals), plus :func:`cornell_standin`, the Cornell box of the SSAO sample's
description (a 10-unit room open at the front with a tall block and a
sphere), built from these primitives. The benchmark and the tests use them;
the real sample scenes come from :mod:`compositor.scene.presets`.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from compositor.scene.camera import Camera
from compositor.scene.model import Mesh, Scene

Vec = Sequence[float]


def _orient(vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Flip faces whose winding disagrees with their vertex normals (CCW = front)."""
    p0, p1, p2 = (vertices[faces[:, i]] for i in range(3))
    wind = np.cross(p1 - p0, p2 - p0)
    want = normals[faces].sum(axis=1)
    flip = np.einsum("ij,ij->i", wind, want) < 0.0
    out = faces.copy()
    out[flip] = out[flip][:, [0, 2, 1]]
    return out


def make_mesh(name: str, vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray,
              material: str = "BaseWhite") -> Mesh:
    """A :class:`Mesh` from float64 data: normals normalised, winding made to agree."""
    v = np.asarray(vertices, dtype=np.float64)
    n = np.asarray(normals, dtype=np.float64)
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    f = _orient(v, np.asarray(faces, dtype=np.int64), n)
    return Mesh(name, v.astype(np.float32), n.astype(np.float32), f.astype(np.uint32),
                material=material)


def quad(name: str, center: Vec, half_u: Vec, half_v: Vec, divisions: int = 1,
         material: str = "BaseWhite") -> Mesh:
    """A flat rectangle ``center + a half_u + b half_v`` (a, b in [-1, 1]), normal u x v.

    ``divisions`` splits it into a grid of ``divisions^2`` cells (two triangles each).
    """
    c, u, v = (np.asarray(x, dtype=np.float64) for x in (center, half_u, half_v))
    k = max(1, int(divisions))
    a = np.linspace(-1.0, 1.0, k + 1)
    aa, bb = np.meshgrid(a, a, indexing="ij")
    verts = c + aa.reshape(-1, 1) * u + bb.reshape(-1, 1) * v
    idx = np.arange((k + 1) ** 2).reshape(k + 1, k + 1)
    q0, q1, q2, q3 = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    faces = np.concatenate([np.stack([q0, q1, q2], -1).reshape(-1, 3),
                            np.stack([q0, q2, q3], -1).reshape(-1, 3)])
    n = np.cross(u, v)
    return make_mesh(name, verts, faces, np.tile(n, (len(verts), 1)), material)


def box(name: str, lo: Vec, hi: Vec, inward: bool = False, open_faces: Sequence[str] = (),
        material: str = "BaseWhite") -> Mesh:
    """An axis-aligned box of six quads with hard (per-face) normals.

    ``inward=True`` makes a room (normals into the box); ``open_faces`` leaves
    out faces by name: ``-x +x -y +y -z +z``.
    """
    lo_, hi_ = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    c, h = (lo_ + hi_) / 2.0, (hi_ - lo_) / 2.0
    verts: list[np.ndarray] = []
    faces: list[np.ndarray] = []
    norms: list[np.ndarray] = []
    for axis in range(3):
        for sign, label in ((-1.0, "-"), (1.0, "+")):
            if f"{label}{'xyz'[axis]}" in open_faces:
                continue
            e = np.zeros(3)
            e[axis] = 1.0
            u = np.roll(e, 1) * h
            v = np.roll(e, 2) * h
            fc = c + sign * h[axis] * e
            base = sum(len(x) for x in verts)
            verts.append(np.array([fc - u - v, fc + u - v, fc + u + v, fc - u + v]))
            faces.append(np.array([[0, 1, 2], [0, 2, 3]]) + base)
            out = sign * e * (-1.0 if inward else 1.0)
            norms.append(np.tile(out, (4, 1)))
    return make_mesh(name, np.concatenate(verts), np.concatenate(faces),
                     np.concatenate(norms), material)


def bowl(name: str, center: Vec, radius: float, segments: int = 128, rings: int = 32,
         material: str = "BaseWhite") -> Mesh:
    """The lower half of a sphere, seen from inside: normals point at ``center``.

    The rim is the horizontal circle through ``center``; the bottom pole is
    ``center - (0, radius, 0)``. Vertices lie on the sphere (faces slightly
    inside it: a sagitta of about ``radius * (pi / (2 rings))^2 / 8``).
    """
    c = np.asarray(center, dtype=np.float64)
    theta = np.linspace(0.0, math.pi / 2.0, rings + 1)[1:]       # from the bottom axis
    phi = np.linspace(0.0, 2.0 * math.pi, segments, endpoint=False)
    tt, pp = np.meshgrid(theta, phi, indexing="ij")
    dirs = np.stack([np.sin(tt) * np.cos(pp), -np.cos(tt), np.sin(tt) * np.sin(pp)], -1)
    dirs = np.concatenate([[[0.0, -1.0, 0.0]], dirs.reshape(-1, 3)])
    verts = c + radius * dirs
    faces = []
    ring = lambda i, j: 1 + i * segments + (j % segments)  # noqa: E731
    for j in range(segments):
        faces.append([0, ring(0, j), ring(0, j + 1)])
    for i in range(rings - 1):
        for j in range(segments):
            a, b, cc, d = ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)
            faces += [[a, b, cc], [a, cc, d]]
    return make_mesh(name, verts, np.array(faces), -dirs, material)


def sphere(name: str, center: Vec, radius: float, subdivisions: int = 4,
           material: str = "BaseWhite") -> Mesh:
    """An icosphere with smooth outward normals."""
    import trimesh  # only needed here

    s = trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)
    verts = np.asarray(s.vertices, dtype=np.float64)
    return make_mesh(name, verts + np.asarray(center, dtype=np.float64),
                     np.asarray(s.faces), verts, material)


CORNELL_CAMERA = Camera(position=(0.0, 5.0, 20.0), target=(0.0, 5.0, 0.0), fovy=45.0,
                        near=0.1, far=400.0)


def cornell_standin() -> Scene:
    """The SSAO sample's Cornell box, as described (not the sample's own mesh).

    Room: x and z from -5 to 5, y from 0 to 10, open at the front (+z);
    a tall block and a sphere on the floor; camera at (0, 5, 20) looking at
    (0, 5, 0), 45 degrees, near 0.1, far 400.
    """
    meshes = [
        box("room", (-5, 0, -5), (5, 10, 5), inward=True, open_faces=("+z",)),
        box("tall_block", (-3.5, 0, -3.0), (-0.5, 6.0, 0.0)),
        sphere("sphere", (2.2, 1.6, 1.2), 1.6, subdivisions=4),
    ]
    return Scene("cornell-standin", meshes, CORNELL_CAMERA, source="compositor.eval.shapes")
