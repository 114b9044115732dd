"""Scene passes: BaseWhite lighting, depth, material schemes and the
specialised G-buffer (COMPOSITOR_MRT_MASK)."""
from __future__ import annotations

import numpy as np
import pytest
from graph_defs import (clear, compositor, material, named, output, quad, quad_mesh, scene_pass,
                        simple_scene, target, tex)

from compositor.defs.model import RenderScenePassDef
from compositor.errors import GraphError
from compositor.scene.model import Light, Scene


def render(res, chain, size, scene, **kw):
    with res.compile(chain, size, **kw) as g:
        f = g.render(scene)
        return f.image, f.stats


def test_plain_scene_is_lit_basewhite(make_resources):
    res = make_resources()
    scene = simple_scene()
    img, stats = render(res, [], (32, 32), scene)
    d = np.array(scene.light.direction, float)
    lambert = max(np.dot([0, 0, 1], -d / np.linalg.norm(d)), 0.0)
    expected = np.array(scene.ambient) + np.array(scene.light.diffuse) * lambert
    np.testing.assert_allclose(img[16, 16, :3], expected, atol=1e-5)
    np.testing.assert_allclose(img[0, 0], scene.background, atol=1e-7)
    assert [p["type"] for p in stats["passes"].values()] == ["clear", "render_scene"]


def test_world_space_light_moves_with_the_scene_not_the_camera(make_resources):
    res = make_resources()
    scene = simple_scene()
    scene.light = Light(direction=(0.0, 0.0, -1.0), space="world", diffuse=(1, 1, 1))
    scene.ambient = (0.0, 0.0, 0.0)
    img, _ = render(res, [], (16, 16), scene)
    np.testing.assert_allclose(img[8, 8, :3], 1.0, atol=1e-5)          # head-on
    oblique = scene.camera.with_(position=(3.0, 0.0, 4.0))
    with res.compile([], (16, 16)) as g:
        # From an oblique camera the light, fixed in the world, still meets
        # the plane head-on; a view-space light would not.
        lit = g.render(scene, oblique).image
        scene.light = Light(direction=(0.0, 0.0, -1.0), space="view", diffuse=(1, 1, 1))
        view_lit = g.render(scene, oblique).image
    np.testing.assert_allclose(lit[8, 8, :3], 1.0, atol=1e-4)
    np.testing.assert_allclose(view_lit[8, 8, :3], 4.0 / 5.0, atol=1e-4)


def scene_fill(name: str, colour) -> object:
    return material(name, "T/Fill_fp", vp="T/GBuf_vp", depth_check=True, depth_write=True,
                    cull="none", params=[named("colour", "float4", *colour)])


def test_depth_test_keeps_the_nearest_surface(make_resources):
    near = scene_fill("T/Green", (0, 1, 0, 1))
    far = scene_fill("T/Red", (1, 0, 0, 1))
    res = make_resources(near, far)
    scene = simple_scene()
    scene.meshes = [quad_mesh(0.0, 0.5, "T/Green", "near"), quad_mesh(-1.0, 2.0, "T/Red", "far")]
    img, _ = render(res, [], (32, 32), scene)
    np.testing.assert_array_equal(img[16, 16], [0, 1, 0, 1])
    np.testing.assert_array_equal(img[16, 3], [1, 0, 0, 1])


def gbuffer_chain(read: tuple[int, ...]):
    mrt = tex("mrt", "PF_FLOAT32_RGBA", "PF_FLOAT32_RGBA")
    inputs = [(i, "mrt", s) for i, s in enumerate(read)]
    mat = "T/Copy" if len(read) == 1 else "T/Add"
    return compositor("G", target("mrt", clear(), scene_pass(), scheme="GBuffer"),
                      output(quad(mat, *inputs)), textures=[mrt])


def test_gbuffer_scheme_uses_the_fallback_material_and_mrt_mask(make_resources):
    res = make_resources(gbuffer_chain((1,)), scheme_materials={"GBuffer": "T/GBuffer"})
    img, stats = render(res, ["G"], (16, 16), simple_scene())
    # Surface 1 = (-view z, COMPOSITOR_MRT_MASK, 0, 1): only surface 1 is used.
    np.testing.assert_allclose(img[8, 8], [5.0, 2.0, 0.0, 1.0], rtol=1e-6)
    np.testing.assert_array_equal(img[0, 0], [0, 0, 0, 0])           # cleared background
    # surface 1 + depth; surface 0 never allocated
    assert stats["textures"]["allocated_bytes"] == 16 * 16 * (16 + 4)
    assert stats["textures"]["declared_bytes"] == 16 * 16 * (16 + 16 + 4)


def test_gbuffer_with_every_surface_used_is_not_specialised(make_resources):
    res = make_resources(gbuffer_chain((0, 1)), scheme_materials={"GBuffer": "T/GBuffer"})
    img, _ = render(res, ["G"], (16, 16), simple_scene())
    # surface 0 (normal (0,0,1), 1) + surface 1 (5, -1 = no define, 0, 1)
    np.testing.assert_allclose(img[8, 8], [5.0, -1.0, 1.0, 2.0], rtol=1e-6)


def test_gbuffer_depth_only_specialisation(make_resources):
    res = make_resources(gbuffer_chain((0,)), scheme_materials={"GBuffer": "T/GBuffer"})
    img, stats = render(res, ["G"], (16, 16), simple_scene())
    np.testing.assert_allclose(img[8, 8], [0.0, 0.0, 1.0, 1.0], atol=1e-6)
    assert stats["textures"]["allocated_bytes"] == 16 * 16 * (16 + 4)


def test_material_with_the_scheme_is_drawn_with_its_own_technique(make_resources):
    from compositor.defs.model import TechniqueDef
    own = scene_fill("T/Own", (0.5, 0.5, 0.5, 1))
    gb = scene_fill("T/OwnG", (0.0, 0.25, 0.0, 1)).techniques[0]
    own.techniques.append(TechniqueDef(scheme="GBuffer", passes=gb.passes))
    c = compositor("S", target("rt", clear(), scene_pass(), scheme="GBuffer"),
                   output(quad("T/Copy", (0, "rt"))), textures=[tex("rt")])
    res = make_resources(own, c, scheme_materials={"GBuffer": "T/GBuffer"})
    scene = simple_scene("T/Own")
    img, _ = render(res, ["S"], (8, 8), scene)
    np.testing.assert_array_equal(img[4, 4], [0.0, 0.25, 0.0, 1.0])


def test_render_queue_outside_the_range_draws_nothing(make_resources):
    p = RenderScenePassDef(first_render_queue=60, last_render_queue=95)
    c = compositor("Q", target("rt", clear((0, 0, 0, 1)), p), output(quad("T/Copy", (0, "rt"))),
                   textures=[tex("rt")])
    img, _ = render(make_resources(c), ["Q"], (8, 8), simple_scene())
    np.testing.assert_array_equal(img[4, 4], [0, 0, 0, 1])


def test_scene_is_uploaded_once_and_again_when_changed(make_resources):
    res = make_resources()
    scene = simple_scene()
    with res.compile([], (8, 8)) as g:
        g.render(scene)
        buffers = res.context.tracker.counts()["buffer"]
        for _ in range(3):
            g.render(scene)
        assert res.context.tracker.counts()["buffer"] == buffers
        scene.meshes.append(quad_mesh(-2.0, 3.0, name="back"))
        g.render(scene)
        assert res.context.tracker.counts()["buffer"] == buffers + 2


def test_mesh_with_unknown_material_is_named_and_drawn_basewhite(make_resources):
    # OGRE draws a mesh whose material is unknown with BaseWhite; so does this,
    # with a warning naming the mesh, the scene and the material
    res = make_resources()
    scene = Scene("mine", [quad_mesh(material="Nope/White", name="floor")],
                  camera=simple_scene().camera)
    with res.compile([], (8, 8)) as g:
        img = g.render(scene).image
        (warning,) = g.executor.scene_warnings
        assert warning.startswith("mesh 'floor' of scene 'mine' uses material 'Nope/White'")
        good = simple_scene()
        assert np.allclose(img[4, 4], g.render(good).image[4, 4])
        assert not np.allclose(img[4, 4], good.background)


def test_default_camera_comes_from_the_scene(make_resources):
    res = make_resources()
    scene = simple_scene()
    far_away = scene.camera.with_(position=(0.0, 0.0, 40.0))
    with res.compile([], (16, 16)) as g:
        near = g.render(scene).image[8, 8].copy()
        small = g.render(scene, far_away).image
    assert not np.allclose(near, scene.background)
    np.testing.assert_allclose(small[2, 8], scene.background, atol=1e-7)


def _behind(material: str = "BaseWhite") -> Scene:
    """simple_scene seen from behind (the camera at z = -5)."""
    scene = simple_scene(material)
    scene.camera = scene.camera.with_(position=(0.0, 0.0, -5.0))
    return scene


def test_basewhite_culls_the_back_of_a_mesh_whose_winding_agrees(make_resources):
    # OGRE's BaseWhite culls back faces: a square seen from behind is not drawn
    res = make_resources()
    scene = _behind()
    img, _ = render(res, [], (16, 16), scene)
    np.testing.assert_allclose(img[8, 8], scene.background, atol=1e-7)


def test_a_mesh_whose_winding_disagrees_is_drawn_with_both_faces(make_resources):
    # normals towards -z, faces counter-clockwise towards +z: culling would
    # drop the side its normals light, so both faces are drawn, lit
    res = make_resources()
    for scene in (simple_scene(), _behind()):
        scene.meshes[0].normals[:] = (0.0, 0.0, -1.0)
        img, _ = render(res, [], (16, 16), scene)
        assert not np.allclose(img[8, 8, :3], scene.background[:3])
        assert np.all(img[8, 8, :3] >= np.array(scene.ambient) - 1e-5)


def test_a_technique_drawing_both_sides_itself_is_not_changed(make_resources):
    # one pass culling back faces (green), one culling front faces (red): a
    # mesh whose winding disagrees keeps the material's culling, so from the
    # front only green is drawn and from behind only red
    from compositor.defs.model import TechniqueDef
    front = material("T/TwoSide", "T/Fill_fp", vp="T/GBuf_vp", depth_check=True,
                     depth_write=True, cull="clockwise",
                     params=[named("colour", "float4", 0, 1, 0, 1)])
    back = material("T/Back", "T/Fill_fp", vp="T/GBuf_vp", depth_check=True,
                    depth_write=True, cull="anticlockwise",
                    params=[named("colour", "float4", 1, 0, 0, 1)])
    front.techniques = [TechniqueDef(passes=front.techniques[0].passes
                                     + back.techniques[0].passes)]
    res = make_resources(front)
    for scene, colour in ((simple_scene("T/TwoSide"), [0, 1, 0, 1]),
                          (_behind("T/TwoSide"), [1, 0, 0, 1])):
        scene.meshes[0].normals[:] = (0.0, 0.0, -1.0)
        img, _ = render(res, [], (16, 16), scene)
        np.testing.assert_array_equal(img[8, 8], colour)


@pytest.mark.parametrize("bad", [0.0, np.nan, np.inf])
def test_basewhite_lights_zero_or_non_finite_normals_as_facing_the_viewer(make_resources, bad):
    # lit per vertex: a vertex has no face normal to fall back to, so a broken
    # normal is lit as the direction to the eye (here the plane's own, nearly)
    res = make_resources()
    good, _ = render(res, [], (32, 32), simple_scene())
    scene = simple_scene()
    scene.meshes[0].normals[:] = bad
    img, _ = render(res, [], (32, 32), scene)
    assert np.isfinite(img).all()
    np.testing.assert_allclose(img[16, 16, :3], good[16, 16, :3], atol=0.02)
