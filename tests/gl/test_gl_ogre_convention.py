"""OGRE's conventions for full-screen passes, probed with textures that say
which way is up: OGRE's quad (corners at +-1, uv from sign(vertex.xy)), v = 0
at the top of images and of render targets, one-sided kernels reading the
texel below for +v; and the project's own quads left as they were."""
from __future__ import annotations

import numpy as np
import pytest
from graph_defs import (auto, compositor, material, named, output, program, quad, simple_scene,
                        target, tex, unit)
from PIL import Image

from compositor.gl.geometry import FullScreenQuad, FullScreenTriangle

H, W = 6, 4


def up_image(path) -> np.ndarray:
    """Rows with distinct colours, top row red: which way is up shows."""
    px = np.zeros((H, W, 4), np.uint8)
    px[..., 3] = 255
    px[..., 0] = np.linspace(255, 0, H).astype(np.uint8)[:, None]
    px[..., 1] = (np.arange(H) * 40).astype(np.uint8)[:, None]
    Image.fromarray(px).save(path)
    return px / 255.0


def ogre_defs():
    vp = program("T/OgreQuad_vp", "vertex", "ogre_quad_vp.glsl",
                 auto("worldViewProj", "worldviewproj_matrix"))
    below = program("T/Below_fp", "fragment", "below_fp.glsl", named("src", "int", 0),
                    auto("texel", "inverse_texture_size", 0))
    return vp, below


def test_image_through_ogres_quad_is_upright(make_resources, tmp_path):
    px = up_image(tmp_path / "up.png")
    vp, _ = ogre_defs()
    m = material("T/Show", "T/Copy_fp", unit("up.png"), vp="T/OgreQuad_vp")
    res = make_resources(vp, m, compositor("S", output(quad("T/Show"))), locations=[tmp_path])
    with res.compile(["S"], (W, H)) as g:
        assert g.executor.ogre_v and isinstance(g.executor.tri, FullScreenQuad)
        img = g.render().image
    # v = 0 is the top row of the file, and the top of the screen
    np.testing.assert_allclose(img, px, atol=1e-6)


def test_render_target_round_trip_and_one_sided_kernel(make_resources):
    vp, below = ogre_defs()
    copy = material("T/OCopy", "T/Copy_fp", unit(), vp="T/OgreQuad_vp")
    down = material("T/ODown", "T/Below_fp", unit(), vp="T/OgreQuad_vp")
    res = make_resources(vp, below, copy, down,
                         compositor("Copy", target("rt", input="previous"),
                                    output(quad("T/OCopy", (0, "rt"))), textures=[tex("rt")]),
                         compositor("Down", target("rt", input="previous"),
                                    output(quad("T/ODown", (0, "rt"))), textures=[tex("rt")]))
    scene = simple_scene()
    scene.background = (0.1, 0.2, 0.3, 1.0)
    size = (32, 24)
    with res.compile([], size) as g:
        plain = g.render(scene).image
    with res.compile(["Copy"], size, keep=["rt"]) as g:
        assert g.executor.ogre_v
        frame = g.render(scene)
        copied = frame.image
        stored = frame.texture("rt")
    # the scene went into a render target stored top row first and came out
    # upright: the same picture as the plain scene (up to the edge rasterisation
    # of a y-mirrored projection)
    assert np.mean(np.abs(copied - plain) > 1e-3) < 0.01
    assert np.mean(np.abs(stored - plain) > 1e-3) < 0.01      # Frame.texture reads upright
    with res.compile(["Down"], size) as g:
        shifted = g.render(scene).image
    # +v is down in OGRE's convention: row r shows row r + 1 (clamped at the bottom)
    np.testing.assert_allclose(shifted[:-1], copied[1:], atol=1e-6)


def test_project_quads_keep_the_triangle(make_resources, tmp_path):
    px = up_image(tmp_path / "up.png")
    m = material("T/Img", "T/Copy_fp", unit("up.png"))
    res = make_resources(m, compositor("S", output(quad("T/Img"))), locations=[tmp_path])
    with res.compile(["S"], (W, H)) as g:
        assert not g.executor.ogre_v and type(g.executor.tri) is FullScreenTriangle
        img = g.render().image
    # GL's convention: uv0's v = 0 is the bottom row, so the file's top row
    # (uploaded at v = 0) shows at the bottom, as it always has here
    np.testing.assert_allclose(img[::-1], px, atol=1e-6)


@pytest.mark.parametrize("pragma, ogre", [("#pragma compositor_convention(gl)", False),
                                          ("// #pragma compositor_convention(gl)", True)])
def test_the_gl_pragma_decides(make_resources, tmp_path, pragma, ogre):
    src = (tmp_path / "mine_vp.glsl")
    src.write_text("#version 330 core\n" + pragma + "\nuniform mat4 worldViewProj;\n"
                   "in vec4 vertex;\nin vec2 uv0;\nout vec2 oUv0;\n"
                   "void main() { gl_Position = worldViewProj * vertex; oUv0 = uv0; }\n")
    vp = program("T/Mine_vp", "vertex", "mine_vp.glsl",
                 auto("worldViewProj", "worldviewproj_matrix"))
    up_image(tmp_path / "up.png")
    m = material("T/Mine", "T/Copy_fp", unit("up.png"), vp="T/Mine_vp")
    res = make_resources(vp, m, compositor("S", output(quad("T/Mine"))), locations=[tmp_path])
    with res.compile(["S"], (W, H)) as g:
        assert g.executor.ogre_v is ogre


@pytest.mark.parametrize("through_target", [False, True])
def test_quad_normals_of_ogres_quad_are_far_corner_rays(make_resources, through_target):
    vp = program("T/OgreRay_vp", "vertex", "ogre_ray_vp.glsl",
                 auto("worldViewProj", "worldviewproj_matrix"))
    ray = material("T/ORay", "T/Ray_fp", vp="T/OgreRay_vp")
    copy = material("T/OCopy2", "T/Copy_fp", unit(), vp="T/OgreQuad_vp")
    space = "camera_far_corners_view_space"
    if through_target:       # the rays drawn into a target stored top row first, then shown
        comp = compositor("R", target("rt", quad("T/ORay", quad_normals=space)),
                          output(quad("T/OCopy2", (0, "rt"))), textures=[tex("rt")])
    else:
        comp = compositor("R", output(quad("T/ORay", quad_normals=space)))
    res = make_resources(vp, ogre_defs()[0], ray, copy, comp)
    scene = simple_scene()
    cam = scene.camera.with_(position=(1.0, 2.0, 5.0), target=(0.0, 0.5, 0.0))
    w, h = 12, 8
    with res.compile(["R"], (w, h)) as g:
        assert g.executor.ogre_v
        img = g.render(scene, cam).image[..., :3]
    np.testing.assert_allclose(img, cam.view_rays(w, h) * cam.far, rtol=1e-4, atol=1e-3)


def test_a_project_shader_keeps_gls_convention_without_the_pragma(make_resources, tmp_path,
                                                                  monkeypatch):
    (tmp_path / "shaders").mkdir()
    (tmp_path / "shaders" / "plain_vp.glsl").write_text(
        "#version 330 core\nuniform mat4 worldViewProj;\nin vec4 vertex;\nin vec2 uv0;\n"
        "out vec2 oUv0;\nvoid main() { gl_Position = worldViewProj * vertex; oUv0 = uv0; }\n")
    vp = program("T/Plain_vp", "vertex", "plain_vp.glsl",
                 auto("worldViewProj", "worldviewproj_matrix"))
    up_image(tmp_path / "up.png")
    m = material("T/Plain", "T/Copy_fp", unit("up.png"), vp="T/Plain_vp")
    res = make_resources(vp, m, compositor("S", output(quad("T/Plain"))),
                         locations=[tmp_path / "shaders", tmp_path])
    with res.compile(["S"], (W, H)) as g:
        assert g.executor.ogre_v                   # outside the project: OGRE's
    # the catalog answers which shaders are the project's own
    monkeypatch.setattr("compositor.frontend.catalog.data_root", lambda: tmp_path)
    with res.compile(["S"], (W, H)) as g:
        assert not g.executor.ogre_v               # the project's own shaders/: GL's


def test_ogres_output_is_rasterised_from_its_top_row(make_resources, tmp_path):
    # OGRE draws its output into a window, which Mesa stores and rasterises top
    # row first; the output here is made so too (GL_MESA_framebuffer_flip_y),
    # and still reads back upright
    px = up_image(tmp_path / "up.png")
    vp, _ = ogre_defs()
    m = material("T/Show", "T/Copy_fp", unit("up.png"), vp="T/OgreQuad_vp")
    res = make_resources(vp, m, compositor("S", output(quad("T/Show"))), locations=[tmp_path])
    with res.compile(["S"], (W, H), output_format="PF_BYTE_RGBA") as g:
        ex = g.executor
        if not ex.glctx.raw.has_flip_y:
            pytest.skip("this GL has no GL_MESA_framebuffer_flip_y")
        assert ex.output_top_first
        frame = g.render()
        stored = np.frombuffer(ex.framebuffers.output_texture.read(alignment=1), np.uint8).reshape(H, W, 4)
        np.testing.assert_allclose(frame.image, px, atol=1e-6)
        np.testing.assert_allclose(frame.texture("<output>"), px, atol=1e-6)
    np.testing.assert_array_equal(stored[0], np.round(px[0] * 255))     # memory row 0: top


def test_project_quads_keep_gls_output(make_resources, tmp_path):
    up_image(tmp_path / "up.png")
    m = material("T/Img", "T/Copy_fp", unit("up.png"))
    res = make_resources(m, compositor("S", output(quad("T/Img"))), locations=[tmp_path])
    with res.compile(["S"], (W, H)) as g:
        assert not g.executor.ogre_v and not g.executor.output_top_first
