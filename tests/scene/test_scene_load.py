"""load_mesh: every format it promises, normals kept or made, scene graphs, framing, errors."""
from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from compositor.errors import CompositorError
from compositor.scene.camera import Camera
from compositor.scene.load import MeshError, load_mesh, load_mesh_bytes, supported_formats

from scene_testlib import box_corners, project, winding_normals


def sphere_with_normals() -> trimesh.Trimesh:
    s = trimesh.creation.icosphere(subdivisions=2, radius=2.0)
    _ = s.vertex_normals                  # cached: exporters write them
    return s


def tilted_normals_box() -> trimesh.Trimesh:
    """A flat box whose authored normals are deliberately not the computed ones."""
    b = trimesh.creation.box(extents=(2, 1, 1))
    v = b.vertices[b.faces].reshape(-1, 3)
    f = np.arange(len(v)).reshape(-1, 3)
    n = np.repeat(b.face_normals, 3, axis=0) + np.array([0.0, 0.2, 0.0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return trimesh.Trimesh(v, f, vertex_normals=n, process=False)


def assert_mesh_contract(scene):
    for m in scene.meshes:
        assert m.vertices.dtype == np.float32 and m.vertices.shape[1] == 3
        assert m.normals.dtype == np.float32 and m.normals.shape == m.vertices.shape
        assert m.faces.dtype == np.uint32 and m.faces.max() < len(m.vertices)
        assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-5)
        assert np.all(np.isfinite(m.vertices))


@pytest.mark.parametrize("ext", ["obj", "ply", "glb", "gltf", "off"])
def test_formats_keep_positions(tmp_path, ext):
    src = trimesh.creation.icosphere(subdivisions=2, radius=2.0)
    path = tmp_path / f"ball.{ext}"
    src.export(path)
    scene = load_mesh(path)
    assert_mesh_contract(scene)
    assert scene.triangle_count == len(src.faces)
    lo, hi = scene.bounds()
    assert np.allclose(lo, src.bounds[0], atol=1e-5) and np.allclose(hi, src.bounds[1], atol=1e-5)
    assert scene.name == "ball" and scene.source == str(path)


@pytest.mark.parametrize("ext", ["obj", "ply", "glb"])
def test_authored_normals_are_kept(tmp_path, ext):
    src = tilted_normals_box()
    path = tmp_path / f"box.{ext}"
    src.export(path)
    m = load_mesh(path).meshes[0]
    # each loaded vertex carries the tilted normal of its face, not a computed one
    wn = winding_normals(m.vertices, m.faces)
    tilted = wn + np.array([0.0, 0.2, 0.0])
    tilted /= np.linalg.norm(tilted, axis=1, keepdims=True)
    for k in range(3):
        assert np.allclose(m.normals[m.faces[:, k]], tilted, atol=1e-5)


def test_stl_gets_crease_normals(tmp_path):
    # STL: a triangle soup without vertex normals; sphere smooth, box flat
    ball = trimesh.creation.icosphere(subdivisions=3)
    ball.export(tmp_path / "ball.stl")
    m = load_mesh(tmp_path / "ball.stl").meshes[0]
    assert len(m.vertices) == len(ball.vertices)                  # welded, not split
    radial = m.vertices / np.linalg.norm(m.vertices, axis=1, keepdims=True)
    assert np.min(np.sum(radial * m.normals, axis=1)) > 0.995
    trimesh.creation.box().export(tmp_path / "box.stl")
    b = load_mesh(tmp_path / "box.stl").meshes[0]
    assert len(b.vertices) == 24
    wn = winding_normals(b.vertices, b.faces)
    assert np.allclose(b.normals[b.faces[:, 0]], wn, atol=1e-6)


def test_obj_without_normals_gets_them_and_keeps_objects(tmp_path):
    text = ["o Left"] + [f"v {x} {y} {z}" for x, y, z in
                         [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]]
    text += ["f 1 2 3 4", "o Right"] + [f"v {x + 3} {y} {z}" for x, y, z in
                                       [(0, 0, 0), (1, 0, 0), (1, 1, 0)]] + ["f 5 6 7"]
    (tmp_path / "two.obj").write_text("\n".join(text) + "\n")
    scene = load_mesh(tmp_path / "two.obj")
    assert {m.name for m in scene.meshes} == {"Left", "Right"}
    for m in scene.meshes:
        assert np.allclose(m.normals, (0, 0, 1), atol=1e-6)       # CCW seen from +z


def test_obj_with_per_corner_normals(tmp_path):
    # a cube with 8 positions and 6 normals indexed per corner (v//vn)
    v = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    lines = ["o Cube"] + [f"v {a} {b} {c}" for a, b, c in v]
    lines += ["vn -1 0 0", "vn 1 0 0", "vn 0 -1 0", "vn 0 1 0", "vn 0 0 -1", "vn 0 0 1"]
    quads = [((1, 2, 4, 3), 1), ((5, 7, 8, 6), 2), ((1, 5, 6, 2), 3), ((3, 4, 8, 7), 4),
             ((1, 3, 7, 5), 5), ((2, 6, 8, 4), 6)]
    lines += ["f " + " ".join(f"{i}//{n}" for i in q) for q, n in quads]
    (tmp_path / "cube.obj").write_text("\n".join(lines) + "\n")
    m = load_mesh(tmp_path / "cube.obj").meshes[0]
    assert m.name == "Cube" and len(m.vertices) == 24 and len(m.faces) == 12
    wn = winding_normals(m.vertices, m.faces)
    assert np.allclose(m.normals[m.faces[:, 1]], wn, atol=1e-6)


def test_glb_scene_graph_is_flattened(tmp_path):
    ball = sphere_with_normals()
    box = tilted_normals_box()
    sc = trimesh.Scene()
    move = trimesh.transformations.translation_matrix([10, 0, 0])
    turn = trimesh.transformations.rotation_matrix(math.pi / 2, [0, 0, 1])
    mirror = np.diag([-1.0, 1.0, 1.0, 1.0]) @ trimesh.transformations.translation_matrix([5, 0, 0])
    stretch = np.diag([3.0, 1.0, 1.0, 1.0])
    sc.add_geometry(ball, node_name="ball_moved", geom_name="ball", transform=move)
    sc.add_geometry(ball, node_name="ball_again", geom_name="ball")      # instanced
    sc.add_geometry(box, node_name="box_turned", geom_name="box", transform=turn)
    sc.add_geometry(box, node_name="box_mirrored", geom_name="box2", transform=mirror)
    sc.add_geometry(ball, node_name="ball_stretched", geom_name="ball3", transform=stretch)
    path = tmp_path / "graph.glb"
    sc.export(path)
    scene = load_mesh(path)
    assert_mesh_contract(scene)
    by = {m.name: m for m in scene.meshes}
    assert set(by) == {"ball_moved", "ball_again", "box_turned", "box_mirrored", "ball_stretched"}
    assert np.allclose(by["ball_moved"].vertices.mean(axis=0), (10, 0, 0), atol=1e-5)
    assert np.allclose(by["ball_again"].vertices.mean(axis=0), (0, 0, 0), atol=1e-5)
    # a 90-degree turn about z turns the box's long x side into y
    ext = by["box_turned"].vertices.max(axis=0) - by["box_turned"].vertices.min(axis=0)
    assert np.allclose(ext, (1, 2, 1), atol=1e-5)
    # winding and normals still agree after every transform, the mirror included
    for name in ("box_turned", "box_mirrored"):
        m = by[name]
        assert np.all(np.sum(m.normals[m.faces[:, 0]] * winding_normals(m.vertices, m.faces),
                             axis=1) > 0.9), name
    # normals of a non-uniform scale use the inverse transpose: still radial
    m = by["ball_stretched"]
    grad = m.vertices / np.array([9.0, 1.0, 1.0])          # gradient of x^2/9 + y^2 + z^2
    grad /= np.linalg.norm(grad, axis=1, keepdims=True)
    assert np.min(np.sum(grad * m.normals, axis=1)) > 0.99
    # the mirrored box still faces out
    tm = trimesh.Trimesh(m.vertices, m.faces, process=True)
    b = by["box_mirrored"]
    tb = trimesh.Trimesh(b.vertices, b.faces, process=True)
    assert tb.volume > 0 and tm.volume > 0


def test_uvs_are_kept(tmp_path):
    plane = trimesh.Trimesh(vertices=[[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
                            faces=[[0, 1, 2], [0, 2, 3]], process=False)
    plane.visual = trimesh.visual.TextureVisuals(uv=[[0, 0], [1, 0], [1, 1], [0, 1]])
    plane.export(tmp_path / "p.glb")
    m = load_mesh(tmp_path / "p.glb").meshes[0]
    assert m.uvs is not None and m.uvs.shape == (len(m.vertices), 2)
    # uv follows position: u = x, v = y (glTF flips v; trimesh flips it back)
    assert np.allclose(m.uvs[:, 0], m.vertices[:, 0], atol=1e-6)


def test_bad_normals_are_repaired(tmp_path):
    plane = trimesh.Trimesh(vertices=[[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
                            faces=[[0, 1, 2], [0, 2, 3]],
                            vertex_normals=[[0, 0, 1], [0, 0, 0], [0, 0, 1], [0, 0, 1]],
                            process=False)
    plane.export(tmp_path / "p.ply")
    m = load_mesh(tmp_path / "p.ply").meshes[0]
    assert np.allclose(m.normals, (0, 0, 1), atol=1e-6)


def test_material_and_given_camera(tmp_path):
    trimesh.creation.box().export(tmp_path / "b.glb")
    cam = Camera((0, 0, 9), (0, 0, 0), fovy=30, near=1, far=20)
    scene = load_mesh(tmp_path / "b.glb", camera=cam, material="SSAO/Debug")
    assert scene.camera is cam
    assert all(m.material == "SSAO/Debug" for m in scene.meshes)


@pytest.mark.parametrize("extents", [(1, 1, 1), (100, 0.01, 3), (0.001, 0.002, 0.003)])
def test_framing_sees_the_whole_box(tmp_path, extents):
    b = trimesh.creation.box(extents=extents)
    b.apply_translation((50, -20, 7))
    b.export(tmp_path / "b.ply")
    scene = load_mesh(tmp_path / "b.ply")
    cam = scene.camera
    assert cam.fovy == 45
    for aspect in (1.0, 4 / 3, 16 / 9):
        ndc = project(cam, box_corners(*scene.bounds()), aspect)
        assert np.all(np.abs(ndc) < 1.0), aspect
    assert cam.far / cam.near < 4                 # tight near/far: precise depth


def test_a_file_of_another_format_inside_bytes():
    data = trimesh.creation.icosphere(1).export(file_type="glb")
    scene = load_mesh_bytes(data, "x.glb", display="pack.zip!x.glb")
    assert scene.triangle_count == 80 and scene.source == "pack.zip!x.glb"


def test_supported_formats_cover_the_promise():
    assert {"obj", "ply", "glb", "gltf", "stl", "off"} <= set(supported_formats())


# -- errors -------------------------------------------------------------------

def error_of(path) -> MeshError:
    with pytest.raises(MeshError) as err:
        load_mesh(path)
    assert isinstance(err.value, CompositorError)
    assert str(path) in str(err.value)
    return err.value


def test_missing_file(tmp_path):
    assert "no such file" in str(error_of(tmp_path / "none.obj"))


def test_folder(tmp_path):
    assert "not a file" in str(error_of(tmp_path))


def test_unsupported_format(tmp_path):
    (tmp_path / "m.fbx").write_bytes(b"Kaydara FBX Binary")
    msg = str(error_of(tmp_path / "m.fbx"))
    assert "unsupported mesh format '.fbx'" in msg and ".obj" in msg


def test_empty_file(tmp_path):
    (tmp_path / "e.obj").write_text("\n  \n")
    assert "empty" in str(error_of(tmp_path / "e.obj"))


@pytest.mark.parametrize("name, data", [("bad.glb", b"glTF\x02\x00\x00\x00garbage"),
                                        ("bad.ply", b"ply\nformat nonsense\n"),
                                        ("bad.stl", b"\x00" * 10)])
def test_unreadable(tmp_path, name, data):
    (tmp_path / name).write_bytes(data)
    msg = str(error_of(tmp_path / name))
    assert "cannot read" in msg or "no triangles" in msg or "empty" in msg


def test_point_cloud(tmp_path):
    trimesh.PointCloud(np.random.default_rng(0).random((20, 3))).export(tmp_path / "pc.ply")
    msg = str(error_of(tmp_path / "pc.ply"))
    assert "no triangles" in msg and "point cloud" in msg


def test_only_vertices_in_obj(tmp_path):
    (tmp_path / "v.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n")
    assert "no triangles" in str(error_of(tmp_path / "v.obj"))


def test_lines_only(tmp_path):
    (tmp_path / "l.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n")
    assert "no triangles" in str(error_of(tmp_path / "l.obj"))


def test_degenerate_triangles_only(tmp_path):
    (tmp_path / "d.obj").write_text("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")
    assert "degenerate" in str(error_of(tmp_path / "d.obj"))


def test_non_finite_vertices(tmp_path):
    (tmp_path / "n.obj").write_text("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")
    msg = str(error_of(tmp_path / "n.obj"))
    assert msg.endswith("vertex positions are not finite (NaN or Inf)")
    assert msg.count("n.obj") == 1


def test_face_index_out_of_range(tmp_path):
    (tmp_path / "o.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    msg = str(error_of(tmp_path / "o.obj"))
    # trimesh notices first; either way the file and the bad index are named
    assert "does not exist" in msg or ("cannot read" in msg and "out of bounds" in msg)


def test_gltf_with_external_buffers(tmp_path):
    from trimesh.exchange.gltf import export_gltf

    files = export_gltf(trimesh.Scene(trimesh.creation.icosphere(2)))
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    assert load_mesh(tmp_path / "model.gltf").triangle_count == 320
    for name in files:
        if name.endswith(".bin"):
            (tmp_path / name).unlink()
    msg = str(error_of(tmp_path / "model.gltf"))
    assert "cannot read" in msg and ".bin" in msg
