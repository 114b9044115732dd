"""The scene generator: deterministic, and the checked-in GLBs are its output."""
from __future__ import annotations

import numpy as np
import pytest

from tools import make_scenes


def test_checked_in_scenes_match_the_generators():
    assert make_scenes.check() == []
    assert make_scenes.main(["--check"]) == 0


def test_rerun_writes_identical_bytes(tmp_path):
    a = make_scenes.generate(tmp_path / "a")
    b = make_scenes.generate(tmp_path / "b")
    assert [p.name for p in a] == ["cornell.glb", "nave.glb", "cathedral.glb"]
    for pa, pb in zip(a, b):
        assert pa.read_bytes() == pb.read_bytes()


def test_check_notices_a_changed_scene(tmp_path, monkeypatch):
    from compositor.scene.export import save_glb
    from tools import scene_cornell

    make_scenes.generate(tmp_path)
    scene = scene_cornell.build()
    scene.meshes[-1].vertices = scene.meshes[-1].vertices + np.float32(0.01)
    save_glb(scene.meshes, tmp_path / "cornell.glb")
    (tmp_path / "nave.glb").unlink()
    problems = make_scenes.check(tmp_path)
    assert any("cornell.glb" in p and "sphere" in p for p in problems)
    assert any("nave.glb" in p and "missing" in p for p in problems)
    assert make_scenes.main(["--check", "--out", str(tmp_path)]) == 1


def test_check_notices_changed_texture_coordinates(tmp_path):
    from compositor.scene.export import save_glb
    from tools import scene_cathedral

    make_scenes.generate(tmp_path)
    scene = scene_cathedral.build()
    floor = next(m for m in scene.meshes if m.name == "floor")
    floor.uvs = floor.uvs + np.float32(0.25)
    save_glb(scene.meshes, tmp_path / "cathedral.glb")
    problems = make_scenes.check(tmp_path)
    assert any("cathedral.glb" in p and "floor" in p and "texture" in p for p in problems)


@pytest.mark.parametrize("build", [make_scenes.scene_cornell.build, make_scenes.scene_nave.build,
                                   make_scenes.scene_cathedral.build])
def test_stats_lists_every_mesh(build):
    scene = build()
    text = make_scenes.stats(scene)
    for m in scene.meshes:
        assert m.name in text
    assert f"{scene.triangle_count} triangles" in text
