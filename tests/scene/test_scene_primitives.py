"""Primitives: winding agrees with normals, solids close and face out."""
from __future__ import annotations

import numpy as np
import pytest
import trimesh

from compositor.scene import primitives as P

from scene_testlib import winding_normals


def built(fn) -> "P.Mesh":
    b = P.MeshBuilder()
    fn(b)
    return b.mesh("m")


def agrees(m) -> bool:
    wn = winding_normals(m.vertices, m.faces)
    return all(np.all(np.sum(m.normals[m.faces[:, k]] * wn, axis=1) > 0.0) for k in range(3))


@pytest.mark.parametrize("make, closed", [
    (lambda b: P.box(b, (0, 0, 0), (1, 2, 3)), True),
    (lambda b: P.box(b, (-1, 0, -1), (1, 1, 1), P.translation((4, 0, 0)) @ P.rotation_y(30)),
     True),
    (lambda b: P.sphere(b, (1, 2, 3), 0.5, 3), True),
    (lambda b: P.cylinder(b, (0, 0, 0), 1.0, 2.0, 20), True),
    (lambda b: P.cylinder(b, (0, 0, 0), 1.0, 2.0, 20, arc=(0, 180)), True),
    (lambda b: P.cylinder(b, (0, 0, 0), 1.0, 2.0, 20, caps=(False, False), inward=True), False),
    (lambda b: P.sphere_patch(b, (0, 0, 0), 2.0, (0, 90), (0, 180), (8, 16), inward=True),
     False),
])
def test_primitives(make, closed):
    m = built(make)
    assert m.vertices.dtype == np.float32 and m.faces.dtype == np.uint32
    assert agrees(m)
    assert len(np.unique(m.faces)) == len(m.vertices)        # no unused vertices
    if closed:
        tm = trimesh.Trimesh(m.vertices, m.faces, process=True)
        assert tm.is_watertight and tm.volume > 0


def test_box_volume_and_rotation():
    m = built(lambda b: P.box(b, (0, 0, 0), (1, 2, 3), P.rotation_y(90)))
    tm = trimesh.Trimesh(m.vertices, m.faces, process=True)
    assert tm.volume == pytest.approx(6.0)
    ext = m.vertices.max(axis=0) - m.vertices.min(axis=0)
    assert np.allclose(ext, (3, 2, 1), atol=1e-6)           # x and z swapped


def test_inward_surfaces_face_their_axis():
    m = built(lambda b: P.cylinder(b, (0, 0, 0), 2.0, 1.0, 16, caps=(False, False),
                                   inward=True))
    radial = m.vertices[:, [0, 2]] / np.linalg.norm(m.vertices[:, [0, 2]], axis=1,
                                                    keepdims=True)
    assert np.allclose(np.sum(radial * m.normals[:, [0, 2]], axis=1), -1.0, atol=1e-6)


def test_polygon_facing_overrides_point_order():
    b = P.MeshBuilder()
    b.quad((0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0), facing=(0, 0, 1))  # clockwise from +z
    m = b.mesh("q")
    assert np.allclose(m.normals, (0, 0, 1)) and agrees(m)


def test_builder_rejects_bad_input():
    b = P.MeshBuilder()
    with pytest.raises(ValueError):
        b.add(np.zeros((3, 3)), np.zeros((2, 3)), [[0, 1, 2]])
    with pytest.raises(ValueError):
        b.add(np.zeros((3, 3)), np.ones((3, 3)), [[0, 1, 3]])
    with pytest.raises(ValueError):
        b.polygon([(0, 0, 0), (1, 0, 0), (2, 0, 0)])
    assert b.mesh("empty").faces.shape == (0, 3)


def test_icosphere_counts():
    v, f = P.icosphere(3)
    assert len(f) == 20 * 4 ** 3 and len(v) == 642
    assert np.allclose(np.linalg.norm(v, axis=1), 1.0)
