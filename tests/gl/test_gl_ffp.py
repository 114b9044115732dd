"""Fixed-function passes rendered (compositor.ffp's programs from
shaders/FFP), each against an image computed here with numpy: lit and unlit
quads, vertex colours, texture units' colour operations, alpha rejection,
scene blending and OGRE 1.12's RTSS G-buffer layouts."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from graph_defs import quad_mesh, simple_scene

from compositor.api import Resources
from compositor.errors import CompositorError
from compositor.resource_groups import ResourceConfig
from compositor.scene.model import Light

CFG = Path(__file__).resolve().parents[1] / "data" / "ffp" / "resources.cfg"
W, H = 16, 8


def _a() -> np.ndarray:
    """Texture a: red ramps along u, green constant, blue and alpha ramp
    down; constant along v, so it reads the same in either v convention."""
    u = (np.arange(W) + 0.5) / W
    img = np.zeros((H, W, 4), np.uint8)
    img[..., 0] = np.round(u * 255)[None, :]
    img[..., 1] = 64
    img[..., 2] = np.round((1 - u) * 255)[None, :]
    img[..., 3] = np.round((1 - u) * 255)[None, :]
    return img


def _b() -> np.ndarray:
    img = np.zeros((H, W, 4), np.uint8)
    img[...] = (128, 255, 32, 192)
    img[:, ::2, 0] = 255
    return img


@pytest.fixture(scope="module")
def textures(tmp_path_factory):
    from PIL import Image
    folder = tmp_path_factory.mktemp("ffp_textures")
    Image.fromarray(_a(), "RGBA").save(folder / "a.png")
    Image.fromarray(_b(), "RGBA").save(folder / "b.png")
    return folder


@pytest.fixture(scope="module")
def res(glctx, textures):
    cfg = ResourceConfig.parse(CFG)
    cfg.groups["General"].add_location("FileSystem", textures)
    r = Resources(cfg, context=glctx)
    assert not [d for d in r.diagnostics() if d.severity == "error"]
    yield r
    r.release()


def tex(img: np.ndarray) -> np.ndarray:
    return img.astype(np.float64) / 255.0


def quad(res, name: str) -> np.ndarray:
    with res.compile([name], (W, H)) as g:
        return g.render().image.astype(np.float64)


def lit(scene, ambient, diffuse, emissive, n=(0.0, 0.0, 1.0)) -> np.ndarray:
    """OGRE's per-pixel lighting of a directional light, clamped."""
    d = np.array(scene.light.direction, float)
    lambert = max(np.dot(n, -d / np.linalg.norm(d)), 0.0)
    c = (np.array(scene.ambient) * ambient[:3] + emissive[:3]
         + np.array(scene.light.diffuse) * diffuse[:3] * lambert)
    return np.clip(c, 0.0, 1.0)


# -- lighting and colours ------------------------------------------------------
def test_a_lit_pass_is_ambient_emissive_and_lambert(res):
    scene = simple_scene("FFP/Lit")
    with res.compile([], (32, 32)) as g:
        img = g.render(scene).image
    expected = lit(scene, np.array([0.5, 0.25, 1]), np.array([0.8, 0.6, 0.4]),
                   np.array([0.1, 0, 0]))
    np.testing.assert_allclose(img[16, 16, :3], expected, atol=2e-6)
    assert img[16, 16, 3] == pytest.approx(0.5)          # the diffuse alpha
    np.testing.assert_allclose(img[0, 0], scene.background, atol=1e-7)


def test_lighting_clamps_as_ogre_does(res):
    scene = simple_scene("FFP/Lit")
    scene.ambient = (1.0, 1.0, 1.0)
    scene.light = Light(direction=(0.0, 0.0, -1.0), diffuse=(1.0, 1.0, 1.0))
    with res.compile([], (32, 32)) as g:
        img = g.render(scene).image
    # 0.5 + 0.1 + 0.8 = 1.4 red: clamped to 1
    np.testing.assert_allclose(img[16, 16, :3], [1.0, 0.85, 1.0], atol=2e-6)


def test_specular_is_blinn_phong_of_the_half_vector(res):
    scene = simple_scene("FFP/Shiny")
    scene.light = Light(direction=(0.0, -0.6, -0.8), diffuse=(0.5, 0.5, 0.5),
                        specular=(1.0, 1.0, 1.0))
    scene.ambient = (0.0, 0.0, 0.0)
    with res.compile([], (32, 32)) as g:
        img = g.render(scene).image.astype(np.float64)
    # the pixel whose view ray is the axis sees the quad at (0, 0) of view depth 5
    c = img[15:17, 15:17, :3].mean(axis=(0, 1))
    l = np.array([0.0, 0.6, 0.8])
    h = (l + [0, 0, 1]) / np.linalg.norm(l + [0, 0, 1])
    spec = np.array([1.0, 0.5, 0.25]) * h[2] ** 8
    diffuse = 0.5 * 0.5 * 0.8
    np.testing.assert_allclose(c, diffuse + spec, atol=3e-3)


def test_lighting_off_is_white_whatever_the_diffuse(res):
    img = None
    with res.compile([], (32, 32)) as g:
        img = g.render(simple_scene("FFP/Unlit")).image
    np.testing.assert_allclose(img[16, 16], [1, 1, 1, 1], atol=1e-7)


def _coloured_scene(material: str):
    scene = simple_scene(material)
    m = scene.meshes[0]
    m.attributes["colour"] = np.tile(np.array([[0.2, 0.4, 0.6, 1.0]], np.float32), (4, 1))
    return scene


def test_vertexcolour_without_lighting_is_the_vertex_colour(res):
    with res.compile([], (32, 32)) as g:
        img = g.render(_coloured_scene("FFP/VertexColour")).image
    np.testing.assert_allclose(img[16, 16], [0.2, 0.4, 0.6, 1.0], atol=1e-6)


def test_vertexcolour_tracks_ambient_and_diffuse_when_lit(res):
    scene = _coloured_scene("FFP/LitVertexColour")
    with res.compile([], (32, 32)) as g:
        img = g.render(scene).image
    colour = np.array([0.2, 0.4, 0.6])
    np.testing.assert_allclose(img[16, 16, :3], lit(scene, colour, colour, np.zeros(3)),
                               atol=2e-6)


# -- texture units ---------------------------------------------------------------
def test_colour_op_replace_is_the_texture(res):
    np.testing.assert_allclose(quad(res, "FFP/Replace"), tex(_a()), atol=1e-6)


def test_colour_op_modulate_multiplies_the_units(res):
    # unit 0 modulates white (lighting off), unit 1 modulates unit 0
    np.testing.assert_allclose(quad(res, "FFP/ModulateTwo"), tex(_a()) * tex(_b()), atol=1e-6)


def test_colour_op_add_adds_colour_and_modulates_alpha(res):
    a, b = tex(_a()), tex(_b())
    expected = np.concatenate([a[..., :3] + b[..., :3], a[..., 3:] * b[..., 3:]], axis=-1)
    # the output is float: nothing clamps the sum
    np.testing.assert_allclose(quad(res, "FFP/Add"), expected, atol=1e-6)


def test_colour_op_alpha_blend_mixes_by_the_texture_alpha(res):
    a, b = tex(_a()), tex(_b())
    rgb = a[..., :3] * a[..., 3:] + b[..., :3] * (1 - a[..., 3:])
    expected = np.concatenate([rgb, a[..., 3:] * b[..., 3:]], axis=-1)
    np.testing.assert_allclose(quad(res, "FFP/AlphaBlend"), expected, atol=1e-6)


def test_colour_op_ex_with_manual_colours_and_factors(res):
    a, b = tex(_a()), tex(_b())
    first = np.concatenate([a[..., :3] + [0.25, 0.5, 0.75] - 0.5, a[..., 3:]], axis=-1)
    rgb = b[..., :3] * 0.25 + first[..., :3] * 0.75
    expected = np.concatenate([rgb, np.full_like(a[..., 3:], 0.75)], axis=-1)
    np.testing.assert_allclose(quad(res, "FFP/OpEx"), expected, atol=1e-6)


def test_scroll_moves_the_texture(res):
    # scroll 0.25 0: u + 0.25, wrapping (4 of the 16 texels)
    np.testing.assert_allclose(quad(res, "FFP/Scrolled"), np.roll(tex(_a()), -4, axis=1),
                               atol=1e-6)


def test_alpha_rejection_keeps_what_was_there(res):
    a = tex(_a())
    img = quad(res, "FFP/Rejected")
    passes = np.round(a[..., 3] * 255) >= 128
    np.testing.assert_allclose(img[passes], a[passes], atol=1e-6)
    np.testing.assert_allclose(img[~passes], np.tile([0.25, 0.5, 0.75, 1.0], (int((~passes).sum()), 1)),
                               atol=1e-6)
    assert passes.any() and (~passes).any()


def test_scene_blend_add_adds_to_the_target(res):
    expected = tex(_b()) + [0.25, 0.5, 0.75, 1.0]
    np.testing.assert_allclose(quad(res, "FFP/AddBlend"), expected, atol=1e-6)


# -- OGRE's RTSS G-buffer ------------------------------------------------------------
def test_gbuffer_layouts_normal_viewdepth_and_viewpos(res):
    scene = simple_scene("FFP/Lit")
    # a second quad, tilted: its normal in view space is not the axis
    tilt = quad_mesh(z=0.0, size=0.4, material="FFP/Lit", name="tilted")
    c, s = np.cos(0.5), np.sin(0.5)
    rot = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]], np.float32)
    tilt.vertices = (tilt.vertices @ rot.T + [0.0, 0.0, 1.0]).astype(np.float32)
    tilt.normals = (tilt.normals @ rot.T).astype(np.float32)
    scene.meshes.append(tilt)
    with res.compile(["FFP/GBuffer"], (32, 32), keep=["mrt"]) as g:
        frame = g.render(scene)
        n_depth = frame.texture("mrt", 0).astype(np.float64)
        pos = frame.texture("mrt", 1).astype(np.float64)
    far = scene.camera.far
    # the big quad (z = 0, facing the camera at z = 5) above the tilted one
    np.testing.assert_allclose(n_depth[9, 16, :3], [0, 0, 1], atol=1e-6)
    np.testing.assert_allclose(n_depth[9, 16, 3], np.linalg.norm(pos[9, 16, :3]) / far,
                               rtol=1e-5)
    assert pos[9, 16, 2] == pytest.approx(-5.0, abs=1e-4) and pos[9, 16, 3] == 0.0
    # the tilted quad in front, in the middle
    n = rot @ [0, 0, 1]
    np.testing.assert_allclose(n_depth[16, 16, :3], n, atol=1e-5)
    # its position lies on its plane (through (0, 0, 1), 4 in front of the camera)
    assert np.dot(pos[16, 16, :3] - [0, 0, -4], n) == pytest.approx(0.0, abs=1e-4)
    np.testing.assert_allclose(n_depth[16, 16, 3], np.linalg.norm(pos[16, 16, :3]) / far,
                               rtol=1e-5)


def test_gbuffer_scheme_falls_back_to_the_gbuffer_material(res):
    # the scene's material has no GBuffer technique: the scheme's material
    # (FFP/GBuffer, as OGRE's SSAO sample hands SSAO/GBuffer out) draws it
    with res.compile(["FFP/GBuffer"], (8, 8)) as g:
        assert [p.payload.scheme_fallback for p in g.plan.passes if p.type == "render_scene"
                and p.payload.scheme == "GBuffer"] == ["FFP/GBuffer"]


def test_an_unsupported_rtss_stage_is_one_located_error(glctx, tmp_path):
    (tmp_path / "m.material").write_text(
        "material Bad\n{\n technique\n {\n  pass\n  {\n   rtshader_system\n   {\n"
        "    lighting_stage normal_map rock.png\n   }\n  }\n }\n}\n")
    (tmp_path / "c.compositor").write_text(
        "compositor C\n{\n technique\n {\n  target_output\n  {\n   input none\n"
        "   pass render_quad\n   {\n    material Bad\n   }\n  }\n }\n}\n")
    res = Resources.from_paths(tmp_path, context=glctx)
    with pytest.raises(CompositorError) as exc:
        res.compile(["C"], (8, 8))
    text = str(exc.value)
    assert text.splitlines()[0] == (
        f"{tmp_path / 'm.material'}:9:5: error: material 'Bad' has no technique this renderer "
        f"supports: rtshader_system lighting_stage 'normal_map' is not supported (supported: "
        f"ffp, per_pixel, gbuffer)")
    res.release()


def test_scroll_anim_moves_with_time(res):
    with res.compile(["FFP/ScrollAnim"], (W, H)) as g:
        still = g.render(time=0.0).image.astype(np.float64)
        later = g.render(time=1.5).image.astype(np.float64)
    np.testing.assert_allclose(still, tex(_a()), atol=1e-6)
    # -0.5 per second for 1.5 s: OGRE's scroller sets a scroll of wrap(+0.75)
    # (it negates the speed: the image moves the way the speed says), u + 0.75
    np.testing.assert_allclose(later, np.roll(tex(_a()), -12, axis=1), atol=1e-6)


def test_rotate_anim_turns_about_the_centre(res):
    a = tex(_a())
    with res.compile(["FFP/RotateAnim"], (W, H)) as g:
        # a quarter turn per second: after 2 s half a turn, (u, v) -> (1-u, 1-v),
        # which lands on texel centres again
        half = g.render(time=2.0).image.astype(np.float64)
        quarter = g.render(time=1.0).image.astype(np.float64)
    np.testing.assert_allclose(half, a[::-1, ::-1], atol=1e-5)
    # a quarter turn maps u to v: the texture's u ramp now runs along the rows
    assert not np.allclose(quarter, a, atol=0.05) and np.ptp(quarter[:, 8, 0]) > 0.3


def test_many_states_at_once_compile_and_draw(res):
    scene = _coloured_scene("FFP/Everything")
    m = scene.meshes[0]
    m.attributes["uv1"] = np.tile(np.array([[0.25, 0.75]], np.float32), (4, 1))
    m.uvs = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], np.float32)
    with res.compile([], (32, 32)) as g:
        img = g.render(scene, time=1.0).image
    centre = img[16, 16]
    assert np.all(np.isfinite(img)) and not np.allclose(centre, scene.background, atol=1e-3)


def test_a_unit_of_manual_colours_needs_no_texture(res):
    # no texture and no --allow-ignored: the unit samples nothing
    img = quad(res, "FFP/ManualOnly")
    np.testing.assert_allclose(img, np.broadcast_to((1.0, 0.5, 0.25, 0.75), img.shape),
                               atol=1e-6)


def test_a_wave_through_scale_zero_draws_finite_coordinates(res):
    with res.compile(["FFP/WaveZeroScale"], (W, H)) as g:
        img = g.render(time=0.7).image.astype(np.float64)
    assert np.isfinite(img).all()
    np.testing.assert_allclose(img, tex(_a()), atol=1e-6)
