"""compositor.ffp: what OGRE's RTSS would generate for a pass without
programs, as template defines and parameters (no GL here; tests/gl/test_gl_ffp.py
renders them)."""
from __future__ import annotations

import math

import pytest

from compositor.ffp import Unsupported, generate
from compositor.ffp.programs import _texture_matrix


def one_pass(compile_script, body: str, units: str = ""):
    lib = compile_script("material M\n{\n technique\n {\n  pass\n  {\n" + body + "\n" + units
                         + "\n  }\n }\n}\n")
    assert lib.errors == [], [e.message for e in lib.errors]
    m = lib.materials["M"]
    return m, m.techniques[0].passes[0]


def params(prog):
    return {p.name: (p.auto or p.type, p.extra or p.values) for p in prog.default_params}


def test_a_lit_pass_gets_per_pixel_lighting_of_the_scene_light(compile_script):
    m, p = one_pass(compile_script, "ambient 0.5 0.5 0.5\ndiffuse 1 0 0")
    progs = generate(m, p)
    f, v = progs.fragment, progs.vertex
    assert (v.source, f.source) == ("FFP_vp.glsl", "FFP_fp.glsl")
    assert "FFP_LIGHTING" in f.defines and "FFP_VIEW_SPACE" in v.defines
    assert "FFP_SPECULAR" not in f.defines            # black specular: none, as OGRE
    fp = params(f)
    assert fp["ffpLightDiffuse"] == ("light_diffuse_colour", (0,))
    assert fp["ffpSurfaceAmbient"][0] == "surface_ambient_colour"
    assert params(v)["ffpWorldViewProj"][0] == "worldviewproj_matrix"
    assert f.defines["FFP_UNITS"] == "0" and f.defines["FFP_GBUFFER"] == "0"


def test_lighting_off_is_unlit_and_specular_needs_colour_and_shininess(compile_script):
    m, p = one_pass(compile_script, "lighting off")
    f = generate(m, p).fragment
    assert "FFP_LIGHTING" not in f.defines and "FFP_VIEW_SPACE" not in f.defines
    m, p = one_pass(compile_script, "specular 1 1 1 1 0")
    assert "FFP_SPECULAR" not in generate(m, p).fragment.defines
    m, p = one_pass(compile_script, "specular 1 1 1 1 12")
    assert "FFP_SPECULAR" in generate(m, p).fragment.defines


def test_vertexcolour_tracks_the_vertex_colour(compile_script):
    m, p = one_pass(compile_script, "diffuse vertexcolour\nambient vertexcolour")
    progs = generate(m, p)
    assert "FFP_VERTEX_COLOUR" in progs.vertex.defines
    assert {"FFP_TRACK_DIFFUSE", "FFP_TRACK_AMBIENT"} <= set(progs.fragment.defines)
    assert "FFP_TRACK_EMISSIVE" not in progs.fragment.defines


def test_equal_states_give_equal_programs_and_different_ones_do_not(compile_script):
    # the executor caches programs by text: one program per state combination
    m1, p1 = one_pass(compile_script, "diffuse 1 0 0")
    m2, p2 = one_pass(compile_script, "diffuse 0 1 0")
    assert generate(m1, p1).fragment.defines == generate(m2, p2).fragment.defines
    m3, p3 = one_pass(compile_script, "lighting off")
    assert generate(m1, p1).fragment.defines != generate(m3, p3).fragment.defines


def test_colour_ops_and_their_codes(compile_script):
    m, p = one_pass(compile_script, "lighting off", """
    texture_unit { }
    texture_unit
    {
        colour_op replace
    }
    texture_unit
    {
        colour_op_ex blend_manual src_texture src_manual 0.25 0.1 0.2 0.3
        alpha_op_ex source2 src_texture src_manual 0.5
        tex_coord_set 1
    }""".replace("texture_unit { }", "texture_unit\n    {\n    }"))
    progs = generate(m, p)
    f = progs.fragment
    # (colour op, source 1, source 2, alpha op, source 1, source 2)
    assert f.defines["FFP_OP0"] == "2, 1, 0, 2, 1, 0"        # OGRE's default: modulate
    assert f.defines["FFP_OP1"] == "0, 1, 0, 2, 1, 0"        # replace = source1 texture
    assert f.defines["FFP_OP2"] == "12, 1, 4, 1, 1, 4"
    assert f.defines["FFP_FACTOR2"] == "vec4(0.25, 0, 0, 0)"
    assert f.defines["FFP_MANUAL2_2"] == "vec4(0.1, 0.2, 0.3, 0.5)"
    # samplers are the only named parameters: nothing a user would take for a
    # setting (the scene fog's colour is an auto constant)
    named = {q.name: (q.type, q.values) for q in f.default_params if q.kind == "named"}
    assert named == {f"ffpTex{k}": ("int", (k,)) for k in range(3)}
    assert params(f)["ffpFogColour"] == ("fog_colour", ())
    assert progs.vertex.defines["FFP_UV2"] == "vec3(uv1.xy, 0.0)" and progs.vertex.defines["FFP_UV_SETS"] == "2"


def test_alpha_rejection_becomes_a_discard_test(compile_script):
    m, p = one_pass(compile_script, "alpha_rejection greater_equal 128")
    assert generate(m, p).fragment.defines["FFP_ALPHA_PASSES(a)"] == "((a) >= 0.501960784)"
    m, p = one_pass(compile_script, "alpha_rejection always_fail")
    assert generate(m, p).fragment.defines["FFP_ALPHA_PASSES(a)"] == "(false)"


def test_texture_matrix_is_ogres_scale_scroll_rotate():
    from compositor.defs.model import TextureUnitDef
    assert _texture_matrix(TextureUnitDef()) == ((1, 0, 0, 0), (0, 1, 0, 0))
    u, v = _texture_matrix(TextureUnitDef(attributes={"scale": ("2", "4"),
                                                      "scroll": ("0.1", "0")}))
    # scaled by 1/scale about the centre, then moved
    assert u == (0.5, 0.0, 0.0, pytest.approx(0.35)) and v == (0.0, 0.25, 0.0, 0.375)
    u, v = _texture_matrix(TextureUnitDef(attributes={"rotate": ("90",)}))
    # a quarter turn about (0.5, 0.5): (1, 0.5) -> (0.5, 1)
    at = (u[0] * 1 + u[1] * 0.5 + u[3], v[0] * 1 + v[1] * 0.5 + v[3])
    assert at == (pytest.approx(0.5), pytest.approx(1.0))
    assert math.isclose(u[1], -1.0)


def test_the_gbuffer_lighting_stage_of_the_scheme_drawn(compile_script):
    m, p = one_pass(compile_script, "rtshader_system GBuffer\n{\n"
                                    "    lighting_stage gbuffer normal_viewdepth viewpos\n}")
    gb = generate(m, p, "GBuffer").fragment
    assert (gb.defines["FFP_GBUFFER"], gb.defines["FFP_GBUFFER_0"],
            gb.defines["FFP_GBUFFER_1"]) == ("2", "4", "3")
    # the GBuffer sub-render state replaces lighting
    assert "FFP_LIGHTING" not in gb.defines and "FFP_VIEW_SPACE" in gb.defines
    assert params(gb)["ffpFarClip"][0] == "far_clip_distance"
    # drawn in another scheme, the block is not used: the plain lit pass
    plain = generate(m, p, "Default").fragment
    assert plain.defines["FFP_GBUFFER"] == "0" and "FFP_LIGHTING" in plain.defines


@pytest.mark.parametrize("body, line, col, message", [
    ("rtshader_system\n{\n    lighting_stage normal_map rock.png\n}", 9, 5,
     "rtshader_system lighting_stage 'normal_map' is not supported "
     "(supported: ffp, per_pixel, gbuffer)"),
    ("rtshader_system\n{\n    triplanarTexturing 1 2 3\n}", 9, 5,
     "rtshader_system 'triplanarTexturing' is not supported"),
    ("rtshader_system\n{\n    lighting_stage gbuffer depht\n}", 9, 5,
     "unknown GBuffer layout 'depht' (OGRE 1.12's layouts: depth, normal, "
     "viewpos, normal_viewdepth, diffuse_specular)"),
])
def test_rtss_stages_not_supported_are_located(compile_script, body, line, col, message):
    m, p = one_pass(compile_script, body)
    with pytest.raises(Unsupported) as exc:
        generate(m, p)
    assert exc.value.message.startswith(message)
    assert (exc.value.loc.line, exc.value.loc.column) == (line, col)


@pytest.mark.parametrize("unit, what, line", [
    # the texture unit's line (its properties are kept without a location),
    # the texture's own line for its type
    ("texture ramp.png 1d\nenv_map planar", "'env_map planar' on a 1d texture", 8),
    ("texture a.png\nenv_map cubic_reflection", "'env_map cubic_reflection' on a 2d texture", 8),
    ("texture a.png\nenv_map cubic_normal", "'env_map cubic_normal' on a 2d texture", 8),
    ("unordered_access_mip 0", "'unordered_access_mip' (unordered access)", 8),
    ("texture layers.dds 2darray", "a 2darray texture", 10),
    ("texture a.png\nwave_xform scale_x sine 1 1 0 1\ntransform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1",
     "'transform' with scroll_anim, rotate_anim or wave_xform", 8),
])
def test_fixed_function_features_not_emulated_are_located(compile_script, unit, what, line):
    m, p = one_pass(compile_script, "", "texture_unit\n{\n" + unit + "\n}")
    with pytest.raises(Unsupported) as exc:
        generate(m, p)
    assert exc.value.message == (f"{what} in a pass without programs is not supported (give "
                                 f"the pass GLSL programs)")
    assert exc.value.loc.line == line


def test_cube_units_read_three_coordinates(compile_script):
    m, p = one_pass(compile_script, "lighting off", "texture_unit\n{\ntexture sky.jpg cubic\n}\n"
                    "texture_unit\n{\ntexture env.jpg cubic\nenv_map cubic_reflection\n}")
    progs = generate(m, p)
    v, f = progs.vertex.defines, progs.fragment.defines
    # a sky box reads its mesh's (u, v, w); a reflection is generated per vertex
    assert (v["FFP_UV0"], v["FFP_UV1"]) == ("uv0.xyz", "ffpCubeReflect()")
    assert "FFP_CUBE0" in v and "FFP_ENV_CUBE" in v
    assert f["FFP_SAMPLER0"] == f["FFP_SAMPLER1"] == "samplerCube"


def test_wave_xform_lines_one_per_transform_type(compile_script):
    m, p = one_pass(compile_script, "lighting off", "texture_unit\n{\ntexture a.png\n"
                    "wave_xform scale_x sine 1 2 0 3\nwave_xform scroll_y square 0 1 0.5 1\n"
                    "wave_xform scale_x triangle 0.5 0.25 0.1 0.2\n}")
    v = generate(m, p).vertex.defines
    # OGRE's setTransformAnimation replaces the earlier scale_x wave: two waves,
    # (transform, waveform, base, frequency) and (phase, amplitude) columns
    assert v["FFP_TEXWAVE_A0"] == ("mat4(1, 2, 0, 1, 2, 1, 0.5, 0.25, "
                                   "-1, 0, 0, 0, -1, 0, 0, 0)")
    assert v["FFP_TEXWAVE_B0"].startswith("mat4(0.5, 1, 0, 0, 0.1, 0.2, 0, 0,")
    assert "FFP_TEXANIM0" in v and params(generate(m, p).vertex)["ffpTime"][0] == "time"


def test_anim_texture_frames_as_ogre_names_them(compile_script):
    from compositor.ffp import anim_frames
    m, p = one_pass(compile_script, "lighting off",
                    "texture_unit\n{\nanim_texture walk.png 3 1.5\n}\n"
                    "texture_unit\n{\nanim_texture a.png b.jpg 2\n}")
    short, long_ = p.texture_units
    assert anim_frames(short) == ("walk_0.png", "walk_1.png", "walk_2.png")
    assert anim_frames(long_) == ("a.png", "b.jpg")
    progs = generate(m, p)
    # frames after the first bind the units after the pass's own two
    assert progs.frames == ((0, "walk_1.png"), (0, "walk_2.png"), (1, "b.jpg"))
    fp = params(progs.fragment)
    assert (fp["ffpTex0_1"], fp["ffpTex0_2"], fp["ffpTex1_1"]) == (
        ("int", (2,)), ("int", (3,)), ("int", (4,)))
    f = progs.fragment.defines
    assert (f["FFP_FRAMES0"], f["FFP_FRAMETIME0"], f["FFP_FRAMES1"]) == ("3", "1.5", "2")
    assert progs.samples == {0, 1, 2, 3, 4}


def test_anim_texture_of_no_duration_shows_its_first_frame(compile_script):
    m, p = one_pass(compile_script, "lighting off",
                    "texture_unit\n{\nanim_texture walk.png 3 0\n}")
    progs = generate(m, p)
    # OGRE makes no animator for a duration of 0
    assert progs.frames == () and "FFP_FRAMES0" not in progs.fragment.defines


def test_fog_override_and_scene_fog(compile_script):
    m, p = one_pass(compile_script, "fog_override true exp2 0.1 0.2 0.3 0.02 0 0")
    progs = generate(m, p)
    v, f = progs.vertex.defines, progs.fragment.defines
    assert v["FFP_FOG_MODE"] == f["FFP_FOG_MODE"] == "3"
    assert f["FFP_FOG_COLOUR"] == "vec4(0.1, 0.2, 0.3, 1)"
    assert v["FFP_FOG_PARAMS"] == "vec4(0.02, 0, 0, 0)"
    assert "FFP_FOG_SCENE" not in v
    # 'fog_override true' alone: no fog, whatever the scene's
    m, p = one_pass(compile_script, "fog_override true")
    progs = generate(m, p)
    assert not {"FFP_FOG_MODE", "FFP_FOG_SCENE"} & set(progs.fragment.defines)
    # no override: the scene's fog, through OGRE's auto constants
    m, p = one_pass(compile_script, "")
    progs = generate(m, p)
    assert "FFP_FOG_SCENE" in progs.vertex.defines
    assert params(progs.vertex)["ffpFogParams"][0] == "fog_params"


def test_a_cube_environment_map_without_texture_is_a_cube_unit(compile_script):
    # OGRE's Examples/DynamicCubeMap: its sample assigns a cube render texture
    m, p = one_pass(compile_script, "", "texture_unit\n{\ntex_address_mode clamp\n"
                    "env_map cubic_reflection\n}")
    progs = generate(m, p)
    assert progs.fragment.defines["FFP_SAMPLER0"] == "samplerCube"
    assert progs.vertex.defines["FFP_UV0"] == "ffpCubeReflect()"


def test_too_many_frames_is_located_at_the_texture(compile_script):
    m, p = one_pass(compile_script, "", "texture_unit\n{\nanim_texture walk.png 17 2\n}")
    with pytest.raises(Unsupported) as exc:
        generate(m, p)
    assert exc.value.message.startswith("'anim_texture' of 17 frames (at most 16)")
    assert (exc.value.loc.line, exc.value.loc.column) == (10, 14)
