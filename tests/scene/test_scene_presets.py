"""The built-in scenes through samples.cfg: cameras, bounds, and what the camera sees."""
from __future__ import annotations

import math
import zipfile

import numpy as np
import pytest
import trimesh

from compositor.errors import CompositorError, ResourceNotFound, ScriptError, UsageError
from compositor.resource_groups import ResourceConfig, default_samples_cfg
from compositor.scene.camera import Camera
from compositor.scene.presets import load_sample, parse, sample_names, sample_spec

from scene_testlib import box_corners, cast, embree, primary, project, winding_normals


@pytest.fixture(scope="module")
def cornell():
    return load_sample("cornell")


@pytest.fixture(scope="module")
def nave():
    return load_sample("nave")


def test_sample_names():
    names = sample_names()
    assert names[:2] == ["cornell", "nave"]
    assert all(sample_spec(n).description for n in names)


def test_cornell_as_specified(cornell):
    lo, hi = cornell.bounds()
    assert np.allclose(lo, (-5, 0, -5)) and np.allclose(hi, (5, 10, 5))
    cam = cornell.camera
    assert cam.position == (0, 5, 20) and cam.target == (0, 5, 0) and cam.up == (0, 1, 0)
    assert (cam.fovy, cam.near, cam.far) == (45, 0.1, 400)
    assert cornell.background == (0.5, 0.5, 0.5, 1.0)
    assert cornell.name == "cornell" and cornell.source.endswith("cornell.glb")
    names = {m.name for m in cornell.meshes}
    assert names == {"floor", "ceiling", "back_wall", "left_wall", "right_wall",
                     "tall_block", "sphere"}
    assert all(m.material == "BaseWhite" for m in cornell.meshes)


@pytest.mark.parametrize("aspect", [4 / 3, 1.0])
def test_the_whole_cornell_room_is_in_view(cornell, aspect):
    ndc = project(cornell.camera, box_corners(*cornell.bounds()), aspect)
    assert np.all(np.abs(ndc[:, :2]) < 1.0)
    assert np.all((ndc[:, 2] > -1.0) & (ndc[:, 2] < 1.0))


def test_cornell_room_normals_face_inwards(cornell):
    inside = np.array([0.0, 5.0, 0.0])
    for m in cornell.meshes:
        if m.name.endswith("wall") or m.name in ("floor", "ceiling"):
            n = winding_normals(m.vertices, m.faces)
            centre = m.vertices.mean(axis=0)
            assert np.all(n @ (inside - centre) > 0), m.name
            assert np.allclose(m.normals, n[0], atol=1e-6), m.name      # flat


def test_cornell_solids_are_closed_and_face_out(cornell):
    for name in ("tall_block", "sphere"):
        m = next(x for x in cornell.meshes if x.name == name)
        tm = trimesh.Trimesh(m.vertices, m.faces, process=True)        # welded
        assert tm.is_watertight and tm.is_winding_consistent, name
        assert tm.volume > 0, name                                      # outward
        lo, hi = m.vertices.min(axis=0), m.vertices.max(axis=0)
        assert lo[1] == pytest.approx(0.0, abs=1e-5), f"{name} stands on the floor"
        assert np.all(lo > -5) and np.all(hi[[0, 2]] < 5), name


def test_cornell_shading(cornell):
    block = next(x for x in cornell.meshes if x.name == "tall_block")
    assert len(block.vertices) == 24                     # flat: 4 vertices per side
    sphere = next(x for x in cornell.meshes if x.name == "sphere")
    centre = (sphere.vertices.max(axis=0) + sphere.vertices.min(axis=0)) / 2
    radial = sphere.vertices - centre
    radial /= np.linalg.norm(radial, axis=1, keepdims=True)
    assert np.min(np.sum(radial * sphere.normals, axis=1)) > 0.9999  # smooth, exact
    assert len(sphere.faces) >= 5000


@pytest.mark.parametrize("name", ["cornell", "nave"])
def test_what_the_camera_sees_faces_the_camera(name, cornell, nave):
    scene = {"cornell": cornell, "nave": nave}[name]
    hits, dirs, _ = primary(scene, 200, 150)
    hit = hits["geomID"] >= 0
    assert hit.mean() > (0.4 if name == "cornell" else 0.999)
    geom, prim = hits["geomID"][hit], hits["primID"][hit]
    facing = []
    shading = []
    for g in np.unique(geom):
        m = scene.meshes[g]
        sel = geom == g
        n = winding_normals(m.vertices, m.faces[prim[sel]])
        facing.append(np.sum(n * dirs[hit][sel], axis=1))
        # interpolated vertex normals (at the triangle centre) agree with the winding
        vn = m.normals[m.faces[prim[sel]]].mean(axis=1)
        shading.append(np.sum(vn * n, axis=1))
    facing = np.concatenate(facing)
    assert np.all(facing < 0.0), f"{np.sum(facing >= 0)} visible back faces"
    assert np.all(np.concatenate(shading) > 0.0)


def test_normals_agree_with_winding_everywhere(cornell, nave):
    for scene in (cornell, nave):
        for m in scene.meshes:
            n = winding_normals(m.vertices, m.faces)
            for k in range(3):
                agree = np.sum(m.normals[m.faces[:, k]] * n, axis=1)
                assert agree.min() > 0.0, (scene.name, m.name)


def test_nave_is_moderate_and_closed(nave):
    assert 5_000 < nave.triangle_count < 50_000
    lo, hi = nave.bounds()
    assert hi[2] - lo[2] > 60 and hi[1] > 19
    es = embree(nave)
    rng = np.random.default_rng(4)
    inside = [(0, 3, 25), (0, 10, 0), (0, 16, -20), (8.5, 4, 0), (-8.5, 8, 20),
              (0, 5, -32), (3, 1.6, -27), nave.camera.position]
    for p in inside:
        d = rng.normal(size=(20000, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        hits = cast(es, np.array(p, dtype=np.float32)[None, :], d)
        assert np.all(hits["geomID"] >= 0), f"rays escape the nave from {p}"


def test_nave_camera_sees_a_large_depth_range(nave):
    hits, dirs, cam = primary(nave, 160, 120)
    assert np.all(hits["geomID"] >= 0)
    forward = -cam.basis()[2]
    depth = hits["tfar"] * (dirs @ forward)
    assert depth.min() < 5.0 and depth.max() > 50.0
    assert depth.max() / depth.min() > 10
    # the thin balusters are in view
    bal = [i for i, m in enumerate(nave.meshes) if m.name == "balustrade"][0]
    assert np.any(hits["geomID"] == bal)


def test_nave_has_thin_pillars(nave):
    bal = next(m for m in nave.meshes if m.name == "balustrade")
    assert len(bal.faces) > 200


# -- errors and lookup -------------------------------------------------------

def test_unknown_sample_lists_the_known_ones():
    with pytest.raises(UsageError) as err:
        load_sample("cornel")
    msg = str(err.value)
    assert "'cornel'" in msg and "did you mean 'cornell'" in msg and "nave" in msg


def _cfg(tmp_path, text: str):
    path = tmp_path / "samples.cfg"
    path.write_text(text)
    return path


@pytest.mark.parametrize("text, line, col, words", [
    ("Scene=a\nMesh=x.glb\nCamra=0,0,5,0,0,0\n", 3, 1, ["unknown key 'Camra'", "'Camera'"]),
    ("Mesh=x.glb\n", 1, 1, ["outside a scene"]),
    ("Scene=a\nCamera=0,0,5,0,0,0\n", 1, 7, ["has no Mesh"]),
    ("Scene=a\nMesh=x.glb\nCamera=0,0,5, 0,zero,0\n", 3, 8, ["Camera expects numbers"]),
    ("Scene=a\nMesh=x.glb\nCamera=0,0,5,0,0,5\n", 3, 8, ["coincide"]),
    ("Scene=a\nMesh=x.glb\nScene=a\nMesh=y.glb\n", 3, 7, ["defined twice"]),
    ("Scene=a\nMesh=x.glb\nMesh=y.glb\n", 3, 1, ["given twice"]),
    ("Scene=a\nMesh=x.glb\nBackground=2,0,0\n", 3, 12, ["[0, 1]"]),
    ("Scene=a\nMesh=x.glb\nBackground=1,1\n", 3, 12, ["r,g,b"]),
    ("Scene=a b\nMesh=x.glb\n", 1, 7, ["without spaces"]),
    ("Scene=a\nMesh=x.glb\nCamera=0,5,0,0,0,0\nUp=0,1,0\n", 4, 4, ["parallel"]),
    ("Scene=a\nMesh=x.glb\nno equals sign\n", 3, 1, ["Key=Value"]),
])
def test_samples_cfg_errors_have_locations(tmp_path, text, line, col, words):
    path = _cfg(tmp_path, text)
    with pytest.raises(ScriptError) as err:
        parse(path)
    e = err.value
    assert e.file == str(path) and e.line == line and e.column == col, e.headline()
    for w in words:
        assert w in e.message, e.message


def test_samples_cfg_keys(tmp_path):
    path = _cfg(tmp_path, "# c\nSampleFolder=.\nscene=a\nmesh=x.glb\nUp=0,0,1\n"
                          "Camera=0,5,0, 0,0,0, 60\nBackground=0,0.25,1,0.5\nMaterial=M\n"
                          "Group=G\nDescription=hello world\nScene=b\nMesh=y.glb\n")
    cfg = parse(path)
    a = cfg.scenes["a"]
    assert a.camera == Camera((0, 5, 0), (0, 0, 0), (0, 0, 1), 60.0)
    assert a.background == (0.0, 0.25, 1.0, 0.5)
    assert (a.material, a.group, a.description) == ("M", "G", "hello world")
    assert cfg.scenes["b"].camera is None and cfg.globals == {"SampleFolder": "."}


def test_missing_samples_cfg(tmp_path):
    with pytest.raises(UsageError, match="not found"):
        sample_names(tmp_path / "nope.cfg")


def test_mesh_relative_to_samples_cfg_and_framed_without_camera(tmp_path):
    trimesh.creation.box().export(tmp_path / "b.glb")
    path = _cfg(tmp_path, "Scene=box\nMesh=b.glb\nBackground=1,0,0\n")
    scene = load_sample("box", path)
    assert scene.name == "box" and scene.background == (1.0, 0.0, 0.0, 1.0)
    ndc = project(scene.camera, box_corners(*scene.bounds()), 1.0)
    assert np.all(np.abs(ndc) < 1.0)


def test_mesh_found_in_the_resource_group_also_in_a_zip(tmp_path):
    path = _cfg(tmp_path, "Scene=s\nMesh=zipped.glb\nCamera=0,0,5,0,0,0\n")
    with zipfile.ZipFile(tmp_path / "pack.zip", "w") as zf:
        zf.writestr("meshes/zipped.glb", trimesh.creation.icosphere(2).export(file_type="glb"))
    res = tmp_path / "resources.cfg"
    res.write_text("[General]\nZip=pack.zip\n")
    scene = load_sample("s", path, ResourceConfig.parse(res))
    assert scene.triangle_count == 320 and "pack.zip!meshes/zipped.glb" in scene.source


def test_missing_mesh_says_where_it_looked(tmp_path):
    path = _cfg(tmp_path, "Scene=s\nMesh=gone.glb\n")
    res = tmp_path / "resources.cfg"
    (tmp_path / "m").mkdir()
    res.write_text("[General]\nFileSystem=m\n")
    with pytest.raises(ResourceNotFound) as err:
        load_sample("s", path, ResourceConfig.parse(res))
    msg = str(err.value)
    assert "mesh 'gone.glb'" in msg and str(tmp_path) in msg and str(tmp_path / "m") in msg
    assert isinstance(err.value, CompositorError)
    assert err.value.loc.line == 1


def test_the_shipped_samples_cfg_parses():
    cfg = parse(default_samples_cfg())
    assert cfg.globals["SamplePlugin"] == "Sample_SSAO"
    nave_cam = cfg.scenes["nave"].camera
    assert nave_cam.fovy == 45 and nave_cam.near == 0.1 and nave_cam.far == 400
    assert math.isclose(nave_cam.position[2], 24.2)


def test_the_former_module_name_still_works_and_says_the_new_one():
    import importlib
    import sys

    from compositor.scene import presets
    sys.modules.pop("compositor.scene.samples", None)
    with pytest.warns(DeprecationWarning, match="compositor.scene.presets"):
        old = importlib.import_module("compositor.scene.samples")
    assert old.load_sample is presets.load_sample and old.sample_names is presets.sample_names
