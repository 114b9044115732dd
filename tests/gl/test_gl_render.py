"""The executor on llvmpipe: outputs of small chains against numpy."""
from __future__ import annotations

import numpy as np
import pytest
from graph_defs import (clear, compositor, material, named, output, quad, ref, simple_scene,
                        target, tex, unit)

from compositor.defs.model import BlendDef as BlendDef_
from compositor.errors import GraphError


def gradient(w: int, h: int) -> np.ndarray:
    """What T/Gradient writes, top row first."""
    u = (np.arange(w) + 0.5) / w
    v = 1.0 - (np.arange(h) + 0.5) / h
    img = np.empty((h, w, 4), np.float32)
    img[..., 0] = u[None, :]
    img[..., 1] = v[:, None]
    img[..., 2] = 0.25
    img[..., 3] = 1.0
    return img


def blur_x(img: np.ndarray) -> np.ndarray:
    left = np.concatenate([img[:, :1], img[:, :-1]], axis=1)
    right = np.concatenate([img[:, 1:], img[:, -1:]], axis=1)
    return (left + img + right) / 3.0


def run(res, chain, size, scene=None, **kw):
    with res.compile(chain, size, **kw) as g:
        f = g.render(scene)
        return f.image, f.stats


def test_full_screen_triangle_uv_is_y_up_at_texel_centres(make_resources):
    res = make_resources(compositor("A", output(quad("T/Gradient"))))
    img, _ = run(res, ["A"], (8, 4))
    np.testing.assert_array_equal(img, gradient(8, 4))


def test_copy_through_a_float_texture(make_resources):
    c = compositor("A", target("rt", quad("T/Gradient")), output(quad("T/Copy", (0, "rt"))),
                   textures=[tex("rt")])
    img, stats = run(make_resources(c), ["A"], (16, 8))
    np.testing.assert_array_equal(img, gradient(16, 8))
    assert list(stats["passes"]) == ["A:rt#0:render_quad", "A:output#0:render_quad"]


def test_blur_matches_numpy(make_resources):
    c = compositor("A", target("src", quad("T/Gradient")),
                   target("blur", quad("T/BlurX", (0, "src"))),
                   output(quad("T/Copy", (0, "blur"))), textures=[tex("src"), tex("blur")])
    img, _ = run(make_resources(c), ["A"], (32, 8))
    np.testing.assert_allclose(img, blur_x(gradient(32, 8)), atol=1e-6)


def test_mrt_surfaces_read_separately(make_resources):
    mrt = tex("mrt", "PF_FLOAT32_RGBA", "PF_FLOAT32_RGBA")
    c0 = compositor("M0", target("mrt", quad("T/Mrt")), output(quad("T/Copy", (0, "mrt", 0))),
                    textures=[mrt])
    c1 = compositor("M1", target("mrt", quad("T/Mrt")), output(quad("T/Copy", (0, "mrt", 1))),
                    textures=[mrt])
    res = make_resources(c0, c1)
    w, h = 8, 6
    g = gradient(w, h)
    s0, st0 = run(res, ["M0"], (w, h))
    s1, st1 = run(res, ["M1"], (w, h))
    np.testing.assert_allclose(s0[..., :2], g[..., :2], atol=1e-6)
    np.testing.assert_allclose(s1[..., 0], 1.0 - g[..., 0], atol=1e-6)
    np.testing.assert_allclose(s1[..., 2], 1.0 - g[..., 1], atol=1e-6)
    assert np.all(s1[..., 1] == 0.5)
    # Only the sampled surface is allocated: one float RGBA texture each time.
    assert st0["textures"]["allocated_bytes"] == st1["textures"]["allocated_bytes"] == w * h * 16
    assert st0["textures"]["declared_bytes"] == 2 * w * h * 16


def test_both_mrt_surfaces_and_readback_of_kept_texture(make_resources):
    c = compositor("M", target("mrt", quad("T/Mrt")),
                   output(quad("T/Add", (0, "mrt", 0), (1, "mrt", 1))),
                   textures=[tex("mrt", "PF_FLOAT32_RGBA", "PF_FLOAT16_RGBA")])
    res = make_resources(c)
    with res.compile(["M"], (8, 4), keep=["mrt"]) as g:
        f = g.render()
        g0, g1 = f.texture("mrt", 0), f.texture("M:mrt", 1)
        np.testing.assert_allclose(f.image, g0 + g1, atol=1e-3)
        np.testing.assert_array_equal(g0[..., :2], gradient(8, 4)[..., :2])
        assert g1.dtype == np.float32


def test_ping_pong_on_one_target(make_resources):
    c = compositor("U", target("src", quad("T/Gradient")),
                   target("blurred", quad("T/BlurX", (0, "src"))),
                   target("blurred", quad("T/BlurX", (0, "blurred"))),
                   output(quad("T/Copy", (0, "blurred"))),
                   textures=[tex("src"), tex("blurred")])
    img, _ = run(make_resources(c), ["U"], (24, 4))
    np.testing.assert_allclose(img, blur_x(blur_x(gradient(24, 4))), atol=1e-6)


def test_half_resolution_target_point_sampled(make_resources):
    c = compositor("H", target("half", quad("T/Gradient")),
                   output(quad("T/Copy", (0, "half"))), textures=[tex("half", scale=0.5)])
    img, stats = run(make_resources(c), ["H"], (16, 8))
    half = gradient(8, 4)
    np.testing.assert_array_equal(img, half.repeat(2, axis=0).repeat(2, axis=1))
    assert stats["textures"]["allocated_bytes"] == 8 * 4 * 16


def test_texture_ref_and_input_previous_across_compositors(make_resources):
    affine = material("T/Affine2", "T/Affine_fp", unit(),
                      params=[named("scale", "float", 2.0),
                              named("offset", "float4", 0.0, 0.0, 1.0, 0.0)])
    scene = compositor("A", output(quad("T/Gradient")))
    g = compositor("G", target("shared", input="previous"),
                   textures=[tex("shared", scope="chain")])
    t = compositor("T", target("work", quad("T/Affine2", (0, "shared"))),
                   output(quad("T/Copy", (0, "work"))),
                   textures=[tex("work")], refs=[ref("shared", "G", "shared")])
    img, stats = run(make_resources(scene, g, t, affine), ["A", "G", "T"], (8, 8))
    expected = gradient(8, 8) * 2.0 + np.array([0, 0, 1, 0], np.float32)
    np.testing.assert_allclose(img, expected, atol=1e-6)
    assert "A:output#0:render_quad->G:shared" in stats["passes"]


def test_unused_branch_does_not_run(make_resources):
    c = compositor("A", target("used", quad("T/Gradient")), target("unused", quad("T/Fill")),
                   output(quad("T/Copy", (0, "used"))), textures=[tex("used"), tex("unused")])
    res = make_resources(c)
    before = res.context.tracker.counts()["texture"]
    with res.compile(["A"], (8, 8)) as g:
        st = g.render().stats
        # output + 1 pooled texture + the 1x1 placeholder
        assert res.context.tracker.counts()["texture"] - before <= 3
    assert list(st["passes"]) == ["A:used#0:render_quad", "A:output#0:render_quad"]
    assert st["culled"] == [{"name": "A:unused#0:render_quad",
                             "reason": "nothing reads what it writes to A:unused"}]
    assert st["textures"]["physical_textures"] == 1
    assert st["textures"]["allocated_bytes"] * 2 == st["textures"]["declared_bytes"]


def test_disjoint_textures_share_gl_textures(make_resources):
    c = compositor("A", target("a", quad("T/Gradient")), target("b", quad("T/Copy", (0, "a"))),
                   target("c", quad("T/Copy", (0, "b"))), target("d", quad("T/Copy", (0, "c"))),
                   output(quad("T/Copy", (0, "d"))), textures=[tex(n) for n in "abcd"])
    res = make_resources(c)
    with res.compile(["A"], (8, 4)) as g:
        f = g.render()
        np.testing.assert_array_equal(f.image, gradient(8, 4))
        assert len(set(map(id, g.executor.slot_textures))) == 2
        assert f.stats["textures"]["allocated_bytes"] == 2 * 8 * 4 * 16


def test_viewport_size_and_texture_size_autos(make_resources):
    c = compositor("V", target("full", quad("T/Gradient")),
                   target("half", quad("T/Viewport", (0, "full"))),
                   output(quad("T/Copy", (0, "half"))),
                   textures=[tex("full"), tex("half", scale=0.5)])
    res = make_resources(c)
    with res.compile(["V"], (20, 10), keep=["half"]) as g:
        half = g.render().texture("half")
    np.testing.assert_array_equal(half[0, 0], [10, 5, 20, 10])


def test_camera_autos_on_a_quad(make_resources):
    res = make_resources(compositor("A", output(quad("T/Matrix"))))
    scene = simple_scene()
    img, _ = run(res, ["A"], (16, 8), scene)
    cam = scene.camera
    proj = cam.projection_matrix(16 / 8)
    np.testing.assert_allclose(img[0, 0], [proj[1, 1], proj[2, 3], cam.fovy_radians, cam.far],
                               rtol=1e-6)


@pytest.mark.parametrize("space", ["camera_far_corners_view_space",
                                   "camera_far_corners_world_space"])
def test_quad_normals_are_far_corner_rays(make_resources, space):
    res = make_resources(compositor("A", output(quad("T/Ray", quad_normals=space))))
    scene = simple_scene()
    cam = scene.camera.with_(position=(1.0, 2.0, 5.0), target=(0.0, 0.5, 0.0))
    w, h = 12, 8
    with res.compile(["A"], (w, h)) as g:
        img = g.render(scene, cam).image[..., :3]
    rays = cam.view_rays(w, h) * cam.far
    if space.endswith("world_space"):
        r, u, b = cam.basis()
        rays = rays[..., 0:1] * r + rays[..., 1:2] * u + rays[..., 2:3] * b
    np.testing.assert_allclose(img, rays, rtol=1e-4, atol=1e-3)


def test_ogre_glsl_120_shaders_run(make_resources):
    from graph_defs import auto, program
    vp = program("T/Old_vp", "vertex", "ogre120_vp.glsl",
                 auto("worldViewProj", "worldviewproj_matrix"))
    fp = program("T/Old_fp", "fragment", "ogre120_fp.glsl", named("src", "int", 0))
    m = material("T/Old", "T/Old_fp", unit(), vp="T/Old_vp", params=[named("gain", "float", 3)])
    c = compositor("A", target("rt", quad("T/Gradient")), output(quad("T/Old", (0, "rt"))),
                   textures=[tex("rt")])
    res = make_resources(vp, fp, m, c)
    img, _ = run(res, ["A"], (8, 4))
    # A quad vertex program written for OGRE (no compositor_convention(gl)
    # pragma) runs in OGRE's v convention: render targets are stored top row
    # first, and the gradient, drawn by the project's quad into one, reads
    # back upside down through OGRE's quad, as in OGRE.
    with res.compile(["A"], (8, 4)) as g:
        assert g.executor.ogre_v
    np.testing.assert_allclose(img, gradient(8, 4)[::-1] * 3, rtol=1e-6)


def test_include_resolves_through_the_resource_group(make_resources):
    from graph_defs import program
    fp = program("T/Inc_fp", "fragment", "include_fp.glsl")
    m = material("T/Inc", "T/Inc_fp")
    img, _ = run(make_resources(fp, m, compositor("A", output(quad("T/Inc")))), ["A"], (4, 4))
    assert np.all(img[..., 0] == 0.25)


def test_glsl_error_names_program_file_line_and_material(make_resources):
    from graph_defs import program

    from compositor.errors import ShaderError
    fp = program("T/Broken_fp", "fragment", "broken_fp.glsl")
    m = material("T/Broken", "T/Broken_fp")
    res = make_resources(fp, m, compositor("A", output(quad("T/Broken"))))
    with pytest.raises(ShaderError) as info:
        res.compile(["A"], (4, 4))
    e = info.value
    assert e.program == "T/Broken_fp" and e.material == "T/Broken"
    assert e.source_file.endswith("broken_fp.glsl") and e.source_line == 6
    assert "undefined_name" in str(e) and "broken_fp.glsl:6" in str(e)


def test_glsl_error_in_an_include_points_into_it(make_resources):
    from graph_defs import program

    from compositor.errors import ShaderError
    fp = program("T/BI_fp", "fragment", "broken_include_fp.glsl")
    m = material("T/BI", "T/BI_fp")
    res = make_resources(fp, m, compositor("A", output(quad("T/BI"))))
    with pytest.raises(ShaderError) as info:
        res.compile(["A"], (4, 4))
    assert info.value.source_file.endswith("broken_helpers.glsl")
    assert info.value.source_line == 3


def test_param_for_an_undeclared_uniform_names_its_line(make_resources):
    p = named("colur", "float4", 1, 0, 0, 1)
    m = material("T/Typo", "T/Fill_fp", params=[p])
    res = make_resources(m, compositor("A", output(quad("T/Typo"))))
    with pytest.raises(GraphError) as info:
        res.compile(["A"], (4, 4))
    assert info.value.loc == p.loc and "declares no uniform 'colur'" in info.value.message


def test_unsupported_auto_constant_names_its_line(make_resources):
    from graph_defs import auto
    p = auto("colour", "shadow_extrusion_distance")
    m = material("T/BadAuto", "T/Fill_fp", params=[p])
    res = make_resources(m, compositor("A", output(quad("T/BadAuto"))))
    with pytest.raises(GraphError) as info:
        res.compile(["A"], (4, 4))
    assert info.value.loc == p.loc and "not supported" in info.value.message


def _png(path, pixels: np.ndarray) -> None:
    from PIL import Image
    Image.fromarray(pixels).save(path)


def test_image_texture_from_file_rows_in_file_order(make_resources, tmp_path):
    pixels = np.arange(4 * 3 * 4, dtype=np.uint8).reshape(3, 4, 4) * 5
    _png(tmp_path / "ramp.png", pixels)
    m = material("T/Img", "T/Fetch_fp", unit("ramp.png"))
    res = make_resources(m, compositor("A", output(quad("T/Img"))), locations=[tmp_path])
    img, _ = run(res, ["A"], (4, 3))
    # texel (x, y) is file column x, row y; images come back top row first.
    np.testing.assert_allclose(img[::-1], pixels / 255.0, atol=1e-7)


def test_filtering_and_addressing_of_a_unit(make_resources, tmp_path):
    _png(tmp_path / "two.png", np.array([[[0, 0, 0, 255], [255, 255, 255, 255]]], np.uint8))
    shift = named("shift", "float2", 0.25, 0.0)
    point = ("point", "point", "none")
    mats = {
        "PC": material("T/PC", "T/Shift_fp", unit("two.png", filtering=point), params=[shift]),
        "PW": material("T/PW", "T/Shift_fp", unit("two.png", filtering=point,
                                                  address=("wrap", "wrap", "wrap")),
                       params=[shift]),
        "LW": material("T/LW", "T/Shift_fp",
                       unit("two.png", filtering=("linear", "linear", "none"),
                            address=("wrap", "wrap", "wrap")), params=[shift]),
    }
    comps = [compositor(k, output(quad(m.name))) for k, m in mats.items()]
    res = make_resources(*mats.values(), *comps, locations=[tmp_path])
    out = {k: run(res, [k], (4, 1))[0][0, :, 0] for k in mats}
    # u + 0.25 at texel centres: 0.375, 0.625, 0.875, 1.125.
    np.testing.assert_array_equal(out["PC"], [0, 1, 1, 1])      # clamped
    np.testing.assert_array_equal(out["PW"], [0, 1, 1, 0])      # wrapped: 1.125 -> 0.125
    expected = []
    for u in (np.arange(4) + 0.5) / 4 + 0.25:
        x = u * 2 - 0.5
        i0 = int(np.floor(x))
        t = x - i0
        expected.append((i0 % 2) * (1 - t) + ((i0 + 1) % 2) * t)
    np.testing.assert_allclose(out["LW"], expected, atol=2 / 255)


def test_mirrored_addressing_of_a_unit(make_resources, tmp_path):
    # Mirror is set through raw GL on the sampler's GL name (compositor.compat);
    # moderngl 5.13's Sampler has no public glo, and this render raised before.
    _png(tmp_path / "two.png", np.array([[[0, 0, 0, 255], [255, 255, 255, 255]]], np.uint8))
    shift = named("shift", "float2", 0.75, 0.0)
    point = ("point", "point", "none")
    mats = {mode: material(f"T/P{mode}", "T/Shift_fp",
                           unit("two.png", filtering=point, address=(mode, mode, mode)),
                           params=[shift]) for mode in ("mirror", "wrap", "clamp")}
    comps = [compositor(k, output(quad(m.name))) for k, m in mats.items()]
    res = make_resources(*mats.values(), *comps, locations=[tmp_path])
    out = {k: run(res, [k], (4, 1))[0][0, :, 0] for k in mats}
    # u + 0.75 at texel centres: 0.875, 1.125, 1.375, 1.625.
    np.testing.assert_array_equal(out["mirror"], [1, 1, 1, 0])   # 1.625 -> 0.375
    np.testing.assert_array_equal(out["wrap"], [1, 0, 0, 1])
    np.testing.assert_array_equal(out["clamp"], [1, 1, 1, 1])


def test_set_param_changes_following_frames(make_resources):
    res = make_resources(compositor("A", output(quad("T/Fill"))))
    with res.compile(["A"], (4, 4)) as g:
        assert np.allclose(g.render().image[0, 0], [0.25, 0.5, 0.75, 1.0])
        g.set_param("colour", (1.0, 0.0, 0.0, 1.0))
        assert np.allclose(g.render().image[0, 0], [1, 0, 0, 1])
        g.set_param("T/Fill:colour", [0.0, 2.0, 0.0, 1.0])
        assert np.allclose(g.render().image[0, 0], [0, 2, 0, 1])
        assert "colour" in g.params and "T/Fill:colour" in g.params
        with pytest.raises(GraphError, match="unknown parameter 'color'.*colour"):
            g.set_param("color", 1.0)
        with pytest.raises(GraphError, match="takes 4 values, got 5"):
            g.set_param("colour", (1, 2, 3, 4, 5))
        g.rebuild()          # overrides survive a rebuild
        assert np.allclose(g.render().image[0, 0], [0, 2, 0, 1])


def test_float_readback_is_not_clamped(make_resources):
    m = material("T/Big", "T/Fill_fp", params=[named("colour", "float4", 2.5, -1.0, 1000.0, 1)])
    img, _ = run(make_resources(m, compositor("A", output(quad("T/Big")))), ["A"], (2, 2))
    np.testing.assert_array_equal(img[1, 1], [2.5, -1.0, 1000.0, 1.0])


def test_blending_pass_state(make_resources):
    add = material("T/AddFill", "T/Fill_fp", blend=BlendDef_("one", "one"),
                   params=[named("colour", "float4", 0.25, 0.25, 0.25, 0.0)])
    c = compositor("A", target("rt", quad("T/Fill"), quad("T/AddFill"), quad("T/AddFill")),
                   output(quad("T/Copy", (0, "rt"))), textures=[tex("rt")])
    img, _ = run(make_resources(add, c), ["A"], (2, 2))
    np.testing.assert_allclose(img[0, 0], [0.75, 1.0, 1.25, 1.0])


def test_clear_values_and_colour_only_clear(make_resources):
    c = compositor("A", output(clear((0.1, 0.2, 0.3, 0.4), buffers=("colour",))))
    img, _ = run(make_resources(c), ["A"], (3, 2))
    np.testing.assert_allclose(img, np.broadcast_to([0.1, 0.2, 0.3, 0.4], (2, 3, 4)), atol=1e-7)


def test_only_initial_target_renders_once(make_resources):
    c = compositor("A", target("rt", quad("T/Fill"), only_initial=True),
                   output(quad("T/Copy", (0, "rt"))), textures=[tex("rt")])
    res = make_resources(c)
    with res.compile(["A"], (2, 2)) as g:
        first = g.render()
        assert "A:rt#0:render_quad" in first.stats["passes"]
        g.set_param("colour", (1, 1, 1, 1))
        second = g.render()
        assert "A:rt#0:render_quad" not in second.stats["passes"]
        np.testing.assert_allclose(second.image[0, 0], [0.25, 0.5, 0.75, 1.0])


def test_frame_texture_explains_what_it_cannot_read(make_resources):
    c = compositor("A", target("a", quad("T/Gradient")), target("b", quad("T/Copy", (0, "a"))),
                   target("c", quad("T/Copy", (0, "b"))), target("u", quad("T/Fill")),
                   output(quad("T/Copy", (0, "c"))), textures=[tex(n) for n in "abcu"])
    res = make_resources(c)
    with res.compile(["A"], (4, 4)) as g:
        f = g.render()
        with pytest.raises(GraphError, match="never allocated.*keep="):
            f.texture("u")
        with pytest.raises(GraphError, match="shares its memory.*keep="):
            f.texture("a")
        np.testing.assert_array_equal(f.texture("c"), gradient(4, 4))
        with pytest.raises(GraphError, match="no texture 'zz'"):
            f.texture("zz")
        g.render()
        with pytest.raises(GraphError, match="stale"):
            f.texture("c")


def test_timing_modes(make_resources):
    res = make_resources(compositor("A", output(quad("T/Gradient"))))
    for mode in ("fenced", "query", "off"):
        with res.compile(["A"], (4, 4), timing=mode) as g:
            st = g.render().stats
            assert st["timing"] == mode
            p = st["passes"]["A:output#0:render_quad"]
            assert p["cpu_ms"] >= 0
            if mode == "off":
                assert p["gpu_ms"] is None and st["gpu_ms"] is None
            else:
                assert p["gpu_ms"] >= 0
    with res.compile(["A"], (4, 4)) as g:
        assert g.timing == ("fenced" if res.context.is_software else "query")


def test_render_into_a_given_framebuffer(make_resources, glctx):
    from compositor.gl.readback import read_framebuffer
    res = make_resources(compositor("A", output(quad("T/Gradient"))))
    ctx = glctx.ctx
    colour = ctx.renderbuffer((8, 4), 4)
    depth = ctx.depth_renderbuffer((8, 4))
    fbo = ctx.framebuffer([colour], depth)
    try:
        with res.compile(["A"], (8, 4), target=fbo) as g:
            img = g.render().image
        np.testing.assert_allclose(img, read_framebuffer(fbo))
        np.testing.assert_allclose(img, gradient(8, 4), atol=0.5 / 255 + 1e-6)
    finally:
        fbo.release()
        colour.release()
        depth.release()


def test_global_scope_texture_is_shared_by_chains(make_resources):
    prod = compositor("Prod", target("g", quad("T/Gradient")), output(quad("T/Fill")),
                      textures=[tex("g", scope="global")])
    cons = compositor("Cons", output(quad("T/Copy", (0, "g"))), refs=[ref("g", "Prod", "g")])
    res = make_resources(prod, cons)
    with res.compile(["Prod"], (4, 4)) as gp, res.compile(["Cons"], (4, 4)) as gc:
        gp.render()
        np.testing.assert_array_equal(gc.render().image, gradient(4, 4))


def test_preprocessor_defines_are_inserted_after_version(make_resources):
    from graph_defs import program
    fp = program("T/Def_fp", "fragment", "define_fp.glsl")
    fp.defines = {"GAIN": "4"}
    m = material("T/Def", "T/Def_fp")
    img, _ = run(make_resources(fp, m, compositor("A", output(quad("T/Def")))), ["A"], (2, 2))
    assert np.all(img == 4.0)


def test_error_lines_stay_right_with_inserted_defines(make_resources):
    from graph_defs import program

    from compositor.errors import ShaderError
    fp = program("T/BrokenDef_fp", "fragment", "broken_fp.glsl")
    fp.defines = {"A": "1", "B": ""}
    m = material("T/BrokenDef", "T/BrokenDef_fp")
    res = make_resources(fp, m, compositor("A", output(quad("T/BrokenDef"))))
    with pytest.raises(ShaderError) as info:
        res.compile(["A"], (4, 4))
    assert info.value.source_line == 6
