"""The benchmark cathedral: as heavy, textured and covering as its docstring
says, and the checked-in file loads back with its texture coordinates."""
from __future__ import annotations

import numpy as np
import pytest

from compositor.scene.presets import load_sample
from tools import scene_cathedral


@pytest.fixture(scope="module")
def cathedral():
    return load_sample("cathedral")


def test_size_of_a_users_scene(cathedral):
    assert cathedral.triangle_count >= 80_000
    assert cathedral.triangle_count == scene_cathedral.build().triangle_count


def test_the_floor_is_textured_and_the_material_samples_the_texture(cathedral):
    floor = next(m for m in cathedral.meshes if m.name == "floor")
    assert floor.material == scene_cathedral.STONE
    assert floor.uvs is not None and floor.uvs.shape == (len(floor.vertices), 2)
    # one repeat per flagstone: the floor spans many repeats
    assert np.ptp(floor.uvs[:, 1]) >= 50.0


def test_seeded_build_is_deterministic():
    a, b = scene_cathedral.build(), scene_cathedral.build()
    for ma, mb in zip(a.meshes, b.meshes):
        assert np.array_equal(ma.vertices, mb.vertices)
    assert np.array_equal(scene_cathedral.stone_texture(), scene_cathedral.stone_texture())
