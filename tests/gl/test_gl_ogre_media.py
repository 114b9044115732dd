"""OGRE's media as OGRE's users bring it: cornell.mesh drawn with OGRE's
built-in BaseWhite (no script of OGRE's media defines it), and a scene's
material names mapped to script materials by name."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh
from graph_defs import material, named, simple_scene

from compositor.builtin import BUILTIN_GROUP
from compositor.scene.load import load_mesh
from ogre_scene import MEDIA, ogre_resources, ogre_scene, psnr, reference


#: OGRE 1.12's render of cornell.mesh with its built-in BaseWhite (README there)
OGRE_BASEWHITE = (Path(__file__).resolve().parents[1] / "data" / "ogre-basewhite"
                  / "cornell_BaseWhite_800x600.png")


@pytest.fixture
def media():
    if not MEDIA.is_dir():
        pytest.skip(f"OGRE's media is not at {MEDIA} (../shared is absent)")
    return MEDIA


def test_cornell_mesh_with_builtin_basewhite_looks_as_ogre_draws_it(glctx, media):
    res = ogre_resources(glctx)
    try:
        assert BUILTIN_GROUP in res.catalog.libraries
        assert {"BaseWhite", "BaseWhiteNoLighting"} <= set(res.catalog.materials)
        scene = ogre_scene()
        assert [m.material for m in scene.meshes] == ["BaseWhite"]
        with res.compile([], (800, 600)) as g:
            frame = g.render(scene)
            assert g.executor.scene_warnings == []
            image = frame.image
        # OGRE's own BaseWhite (tests/data/ogre-basewhite): both cull back
        # faces; measured 68.2 dB, one pixel of an edge column differs
        from PIL import Image
        own = np.asarray(Image.open(OGRE_BASEWHITE).convert("RGB"), dtype=np.float64) / 255.0
        assert psnr(image, own) > 60.0
        # none.png draws Compat/White, both faces: it has the one column of a
        # grazing back face of the tall block that OGRE's BaseWhite culls, and
        # so does this
        none = reference("none.png")
        differ = np.abs(np.round(np.clip(image[..., :3], 0, 1) * 255)
                        - np.round(none * 255)).max(axis=2) > 0
        own_differ = np.abs(np.round(own * 255) - np.round(none * 255)).max(axis=2) > 0
        assert own_differ.sum() > 100
        assert (differ & own_differ).sum() >= own_differ.sum() - 2
    finally:
        res.release()


def test_basewhite_nolighting_is_unlit_white(glctx, media):
    res = ogre_resources(glctx)
    try:
        with res.compile([], (80, 60)) as g:
            img = g.render(ogre_scene("BaseWhiteNoLighting")).image
        assert np.allclose(img[30, 40, :3], 1.0)           # the back wall, unlit white
        assert np.allclose(img[0, 0, :3], 0.5)             # background
    finally:
        res.release()


def test_a_users_basewhite_wins(make_resources):
    red = material("BaseWhite", "T/Fill_fp", vp="T/GBuf_vp", cull="none",
                     params=[named("colour", "float4", 1, 0, 0, 1)])
    res = make_resources(red)
    with res.compile([], (16, 16)) as g:
        img = g.render(simple_scene()).image
    assert np.allclose(img[8, 8], [1, 0, 0, 1])
    # the built-in group still brings BaseWhiteNoLighting, which the user lacks
    assert res.catalog.group_of_material("BaseWhite") == "General"
    assert res.catalog.group_of_material("BaseWhiteNoLighting") == BUILTIN_GROUP


def _gltf_quad(tmp_path, material_name: str):
    quad = trimesh.Trimesh([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]],
                           [[0, 1, 2], [0, 2, 3]], process=False)
    quad.visual = trimesh.visual.TextureVisuals(
        material=trimesh.visual.material.PBRMaterial(name=material_name))
    path = tmp_path / "quad.glb"
    quad.export(path)
    return path


def test_gltf_material_names_map_to_script_materials(tmp_path, make_resources):
    path = _gltf_quad(tmp_path, "My/Green")
    scene = load_mesh(path)
    assert [m.material for m in scene.meshes] == ["My/Green"]
    scene.camera = simple_scene().camera
    green = material("My/Green", "T/Fill_fp", vp="T/GBuf_vp", cull="none",
                     params=[named("colour", "float4", 0, 1, 0, 1)])
    res = make_resources(green)
    with res.compile([], (16, 16)) as g:
        img = g.render(scene).image
        assert g.executor.scene_warnings == []
    assert np.allclose(img[8, 8], [0, 1, 0, 1])


def test_missing_material_is_a_warning_then_basewhite(tmp_path, make_resources):
    path = _gltf_quad(tmp_path, "My/Gren")
    scene = load_mesh(path)
    scene.camera = simple_scene().camera
    green = material("My/Green", "T/Fill_fp", vp="T/GBuf_vp", cull="none",
                     params=[named("colour", "float4", 0, 1, 0, 1)])
    res = make_resources(green)
    with res.compile([], (16, 16)) as g:
        img = g.render(scene).image
        (warning,) = g.executor.scene_warnings
    assert "material 'My/Gren', which is not defined" in warning
    assert "My/Green" in warning and "drawn with BaseWhite" in warning
    # BaseWhite: lit white, not green
    assert img[8, 8, 0] > 0.5 and np.allclose(img[8, 8, 0], img[8, 8, 1])


def test_render_cli_prints_the_material_warning(tmp_path, capsys):
    from compositor.cli import main
    path = _gltf_quad(tmp_path, "Nowhere/Material")
    rc = main(["render", "--mesh", str(path), "--size", "16x16", "-o", str(tmp_path / "o.png")])
    assert rc == 0
    err = capsys.readouterr().err
    assert "uses material 'Nowhere/Material', which is not defined" in err


def test_obj_usemtl_names_map_to_script_materials(tmp_path, make_resources):
    (tmp_path / "two.mtl").write_text("newmtl My/Red\nKd 1 0 0\nnewmtl My/Blue\nKd 0 0 1\n")
    (tmp_path / "two.obj").write_text(
        "mtllib two.mtl\no left\nv -1 -1 0\nv 0 -1 0\nv 0 1 0\nv -1 1 0\nusemtl My/Red\n"
        "f 1 2 3\nf 1 3 4\no right\nv 0 -1 0\nv 1 -1 0\nv 1 1 0\nv 0 1 0\nusemtl My/Blue\n"
        "f 5 6 7\nf 5 7 8\n")
    scene = load_mesh(tmp_path / "two.obj")
    assert sorted(m.material for m in scene.meshes) == ["My/Blue", "My/Red"]
    scene.camera = simple_scene().camera
    red = material("My/Red", "T/Fill_fp", vp="T/GBuf_vp", cull="none",
                   params=[named("colour", "float4", 1, 0, 0, 1)])
    blue = material("My/Blue", "T/Fill_fp", vp="T/GBuf_vp", cull="none",
                    params=[named("colour", "float4", 0, 0, 1, 1)])
    res = make_resources(red, blue)
    with res.compile([], (32, 32)) as g:
        img = g.render(scene).image
    assert np.allclose(img[16, 12], [1, 0, 0, 1]) and np.allclose(img[16, 20], [0, 0, 1, 1])


def test_render_cli_mesh_material_override(media, tmp_path, capsys):
    from compositor.cli import main
    from PIL import Image
    base = ["render", "--resources", str(media / "resources.cfg"),
            "--mesh", str(media / "models" / "ogrehead.mesh"), "--size", "40x30"]
    out = tmp_path / "head.png"
    # ogrehead's own materials (Ogre/Eyes, ...) are fixed-function: generated programs
    assert main(base + ["-o", str(out)]) == 0 and out.exists()
    own = np.asarray(Image.open(out).convert("RGB"))
    assert main(base + ["--material", "BaseWhite", "-o", str(out)]) == 0 and out.exists()
    white = np.asarray(Image.open(out).convert("RGB"))
    # where the head is (not the grey background) its skin is green; BaseWhite
    # is grey: the override took
    head = np.any(own != own[0, 0], axis=-1)
    assert head.sum() > 50
    assert own[head][:, 1].astype(int).sum() > 1.3 * own[head][:, 0].astype(int).sum()
    grey = white[head].astype(int)
    assert np.abs(grey[:, 1] - grey[:, 0]).max() <= 1


def test_render_cli_time_freezes_the_time_constants(media, tmp_path, capsys):
    # Old TV reads time_0_x and sintime_0_x: with --time its frames are one
    # picture whatever the wall clock, and another time is another picture
    from compositor.cli import main
    from PIL import Image
    base = ["render", "--resources", str(media / "resources.cfg"), "--chain", "Old TV",
            "--mesh", str(media / "models" / "cornell.mesh"), "--size", "80x60", "-q"]

    def image(name: str, *extra: str) -> np.ndarray:
        out = tmp_path / name
        assert main(base + list(extra) + ["-o", str(out)]) == 0
        return np.asarray(Image.open(out).convert("RGB"), dtype=int)

    at0 = image("a.png", "--time", "0")
    assert np.array_equal(image("b.png", "--time", "0", "--frames", "3"), at0)
    assert np.abs(image("c.png", "--time", "7.3") - at0).max() > 10
    assert main(base + ["--time", "inf", "-o", str(tmp_path / "d.png")]) == 2
    assert "--time inf: expected a finite number of seconds" in capsys.readouterr().err
