"""The reference cache: hits when nothing AO depends on changed, misses otherwise."""
from __future__ import annotations

import dataclasses
import json
import os
from pathlib import Path

import numpy as np
import pytest

from compositor import cachedir
from compositor.eval.cache import ArrayCache, cache_root, fields_key, scene_digest
from compositor.eval.reference import bake_reference
from compositor.eval.shapes import cornell_standin
from compositor.scene.camera import Camera

SIZE, R, N = (24, 18), 2.0, 8


def _bake(scene, **kw):
    args = dict(size=SIZE, radius=R, rays=N)
    args.update(kw)
    return bake_reference(scene, args.pop("size"), args.pop("radius"), args.pop("rays"), **args)


def _entries(root: Path) -> list[Path]:
    return sorted((root / "reference").glob("*.npy")) if (root / "reference").is_dir() else []


def test_second_bake_is_a_hit(cache_root):
    scene = cornell_standin()
    first = _bake(scene)
    assert not first.cached and first.rays_cast > 0 and first.cache_path
    assert Path(first.cache_path).parent == cache_root / "reference"
    again = _bake(scene)
    assert again.cached and again.rays_cast == 0
    assert again.key == first.key
    np.testing.assert_array_equal(again.ao, first.ao)
    assert again.ao.dtype == np.float32
    side = json.loads(Path(first.cache_path).with_suffix(".json").read_text())
    assert side["fields"]["rays"] == N and side["info"]["scene"] == scene.name


@pytest.mark.parametrize("change", ["radius", "rays", "falloff", "seed", "size", "camera",
                                    "vertex", "normal", "offset"])
def test_any_input_of_the_ao_changes_the_key(change, cache_root):
    scene = cornell_standin()
    first = _bake(scene)
    kw: dict = {}
    if change == "radius":
        kw["radius"] = 2.5
    elif change == "rays":
        kw["rays"] = N + 1
    elif change == "falloff":
        kw["falloff"] = "linear"
    elif change == "seed":
        kw["seed"] = 1
    elif change == "size":
        kw["size"] = (SIZE[0] + 1, SIZE[1])
    elif change == "camera":
        kw["camera"] = scene.camera.with_(fovy=44.0)
    elif change == "offset":
        kw["offset"] = 2e-5
    elif change == "vertex":
        scene.meshes[1].vertices = scene.meshes[1].vertices + np.float32(1e-3)
    elif change == "normal":
        scene.meshes[2].normals = -scene.meshes[2].normals
    other = _bake(scene, **kw)
    assert not other.cached and other.key != first.key
    assert len(_entries(cache_root)) == 2


def test_names_materials_and_background_do_not_change_the_key(cache_root):
    scene = cornell_standin()
    first = _bake(scene)
    renamed = dataclasses.replace(scene, name="another", background=(0, 0, 0, 1),
                                  source="elsewhere")
    for m in renamed.meshes:
        m.name, m.material = m.name + "_x", "SomethingElse"
    again = _bake(renamed)
    assert again.cached and again.key == first.key


def test_a_corrupt_entry_is_a_miss_and_is_rewritten(cache_root):
    scene = cornell_standin()
    first = _bake(scene)
    Path(first.cache_path).write_bytes(b"not a numpy file")
    second = _bake(scene)
    assert not second.cached
    np.testing.assert_array_equal(second.ao, first.ao)
    assert _bake(scene).cached


def test_a_sidecar_that_disagrees_is_a_miss(cache_root):
    scene = cornell_standin()
    first = _bake(scene)
    side = Path(first.cache_path).with_suffix(".json")
    meta = json.loads(side.read_text())
    meta["fields"]["rays"] = 999
    side.write_text(json.dumps(meta))
    assert not _bake(scene).cached


def test_wrong_shape_in_the_entry_is_a_miss(cache_root):
    scene = cornell_standin()
    first = _bake(scene)
    np.save(first.cache_path, np.zeros((3, 3), np.float32))
    assert not _bake(scene).cached


def test_cache_off(cache_root, monkeypatch):
    scene = cornell_standin()
    assert not _bake(scene, cache=False).cache_path
    assert _entries(cache_root) == []
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", "off")
    assert cache_root_is_none()
    res = _bake(scene)
    assert not res.cached and not res.cache_path and _entries(cache_root) == []


def cache_root_is_none() -> bool:
    return cache_root() is None and ArrayCache.default() is None


def test_an_unwritable_cache_is_not_an_error(tmp_path):
    blocker = tmp_path / "blocked"
    blocker.write_text("a file where the cache folder should be")
    res = _bake(cornell_standin(), cache=ArrayCache(blocker))
    assert not res.cached and not res.cache_path
    assert "cannot write cache entry" in res.cache_error
    assert np.isfinite(res.ao).any()


def test_cache_root_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path / "a"))
    assert cache_root() == tmp_path / "a"
    monkeypatch.delenv("COMPOSITOR_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_root() == tmp_path / "xdg" / "ogre-compositor"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache_root() == tmp_path / "home" / ".cache" / "ogre-compositor"


def test_keys_are_stable_and_order_free():
    a = fields_key({"x": 1, "y": [1, 2], "z": "q"})
    assert a == fields_key({"z": "q", "y": [1, 2], "x": 1})
    assert a != fields_key({"x": 2, "y": [1, 2], "z": "q"})
    assert len(a) == 32 and all(c in "0123456789abcdef" for c in a)


def test_scene_digest_sees_geometry_only():
    s = cornell_standin()
    d = scene_digest(s)
    s.meshes[0].material = "Other"
    s.name = "x"
    assert scene_digest(s) == d
    s.meshes[0].faces = s.meshes[0].faces[::-1].copy()
    assert scene_digest(s) != d


def test_entries_are_written_atomically(cache_root):
    """No temporary file is left behind, and both files exist after a store."""
    _bake(cornell_standin())
    folder = cache_root / "reference"
    names = sorted(n for n in os.listdir(folder) if n != cachedir.MARKER)   # the folder's mark
    assert len(names) == 2 and not any(n.startswith(".") for n in names)
    assert {Path(n).suffix for n in names} == {".npy", ".json"}


def test_camera_is_part_of_the_key_even_when_given_as_the_default(cache_root):
    """Passing the scene's own camera explicitly is the same bake (same fields)."""
    scene = cornell_standin()
    first = _bake(scene)
    explicit = _bake(scene, camera=Camera(**dataclasses.asdict(scene.camera)))
    assert explicit.cached and explicit.key == first.key
