"""Crease-angle normals for meshes without them."""
from __future__ import annotations

import numpy as np
import pytest
import trimesh

from compositor.scene.normals import (crease_normals, face_normals, smooth_normals, weld)

from scene_testlib import winding_normals


def check_output(v, f, src, n, nf):
    assert len(nf) == len(f)
    # same positions per corner, same winding
    assert np.allclose(v[src][nf], v[f])
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0)
    wn = winding_normals(v[src], nf)
    for k in range(3):
        assert np.all(np.sum(n[nf[:, k]] * wn, axis=1) > 0.0)


def test_box_is_flat():
    b = trimesh.creation.box()
    src, n, nf = crease_normals(b.vertices, b.faces)
    check_output(b.vertices, b.faces, src, n, nf)
    assert len(src) == 24
    wn = winding_normals(b.vertices[src], nf)
    for k in range(3):
        assert np.allclose(n[nf[:, k]], wn)


@pytest.mark.parametrize("subdivisions", [1, 2, 4])
def test_sphere_is_smooth_however_coarse(subdivisions):
    s = trimesh.creation.icosphere(subdivisions)
    src, n, nf = crease_normals(s.vertices, s.faces)
    check_output(s.vertices, s.faces, src, n, nf)
    assert len(src) == len(s.vertices)              # nothing split
    radial = s.vertices[src] / np.linalg.norm(s.vertices[src], axis=1, keepdims=True)
    assert np.min(np.sum(radial * n, axis=1)) > 0.99


def test_cylinder_smooth_side_flat_caps():
    c = trimesh.creation.cylinder(radius=1, height=2, sections=24)
    src, n, nf = crease_normals(c.vertices, c.faces)
    check_output(c.vertices, c.faces, src, n, nf)
    caps = np.abs(n[:, 2]) > 0.999
    side = np.abs(n[:, 2]) < 1e-6
    assert caps.sum() + side.sum() == len(n)
    assert side.sum() == 48                          # one copy of each rim vertex on the side


def test_crease_angle_controls_the_split():
    # a hinge of two triangles at 30 degrees: smooth at 40, sharp at 20
    a = np.radians(30)
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -np.cos(a), np.sin(a)]], float)
    f = np.array([[0, 1, 2], [0, 3, 1]])
    src_s, _, _ = crease_normals(v, f, crease_angle=40)
    src_h, _, _ = crease_normals(v, f, crease_angle=20)
    assert len(src_s) == 4 and len(src_h) == 6


def test_degenerate_faces_do_not_poison_normals():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]], float)
    f = np.array([[0, 1, 2], [0, 1, 3]])             # the second is a sliver of zero area
    fn, area = face_normals(v, f)
    assert area[1] == 0 and np.all(fn[1] == 0)
    src, n, nf = crease_normals(v, f)
    assert np.all(np.isfinite(n))
    assert np.allclose(n[nf[0]], (0, 0, 1))


def test_weld_merges_a_soup():
    s = trimesh.creation.icosphere(2)
    soup = s.vertices[s.faces].reshape(-1, 3)
    wf, first = weld(soup, np.arange(len(soup)).reshape(-1, 3))
    assert len(first) == len(s.vertices)
    assert np.allclose(soup[first][wf], s.vertices[s.faces])
    # a uv seam keeps vertices apart
    uv = np.zeros((len(soup), 2))
    uv[:3] = 0.5
    _, first_uv = weld(soup, np.arange(len(soup)).reshape(-1, 3), uv)
    assert len(first_uv) > len(first)


def test_smooth_normals_fallback():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5]], float)
    n = smooth_normals(v, np.array([[0, 1, 2]]))
    assert np.allclose(n[:3], (0, 0, 1)) and np.allclose(n[3], (0, 0, 1))
