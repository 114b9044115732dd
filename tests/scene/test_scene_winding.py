"""compositor.scene.winding: does a mesh's winding agree with its normals."""
from __future__ import annotations

import numpy as np

from compositor.scene.model import Mesh
from compositor.scene.presets import load_sample
from compositor.scene.winding import winding_agrees


def square(normal_z: float = 1.0, faces=((0, 1, 2), (0, 2, 3))) -> Mesh:
    v = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float32)
    n = np.tile(np.array([0, 0, normal_z], np.float32), (4, 1))
    return Mesh("sq", v, n, np.array(faces, np.uint32))


def test_counter_clockwise_towards_the_normals_agrees():
    assert winding_agrees(square(1.0))


def test_normals_on_the_clockwise_side_disagree():
    assert not winding_agrees(square(-1.0))


def test_one_reversed_triangle_is_enough_to_disagree():
    assert not winding_agrees(square(1.0, faces=((0, 1, 2), (0, 3, 2))))


def test_degenerate_triangles_and_zero_or_nan_normals_say_nothing():
    m = square(1.0, faces=((0, 1, 2), (0, 0, 1)))          # a zero-area triangle
    assert winding_agrees(m)
    m = square(1.0)
    m.normals[:] = 0.0
    assert winding_agrees(m)
    m.normals[:] = np.nan
    assert winding_agrees(m)
    assert winding_agrees(Mesh("empty", np.zeros((0, 3), np.float32),
                               np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint32)))


def test_the_sample_scenes_agree():
    """Every mesh of the Cornell box and the cathedral: culled as BaseWhite
    says (the plain scene's speed depends on it)."""
    for name in ("cornell", "cathedral"):
        assert all(winding_agrees(m) for m in load_sample(name).meshes), name
