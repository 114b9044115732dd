"""Material translation: techniques, passes, render state, texture units."""
from __future__ import annotations

from compositor.defs.model import BlendDef


def one_pass(compile_script, body: str, extra: str = ""):
    lib = compile_script(extra + "material M\n{\n technique\n {\n  pass P\n  {\n" + body
                         + "\n  }\n }\n}\n")
    return lib, lib.materials["M"].techniques[0].passes[0]


def test_defaults_are_ogres(compile_script):
    lib, ps = one_pass(compile_script, "")
    assert lib.diagnostics == []
    assert (ps.depth_check, ps.depth_write, ps.depth_func, ps.lighting, ps.colour_write) == \
        (True, True, "less_equal", True, True)
    assert (ps.cull_hardware, ps.cull_software, ps.polygon_mode) == ("clockwise", "back", "solid")
    assert ps.ambient == ps.diffuse == (1.0, 1.0, 1.0, 1.0)
    assert ps.specular == (0.0, 0.0, 0.0, 1.0, 0.0) and ps.emissive == (0.0, 0.0, 0.0, 1.0)
    assert not ps.scene_blend.enabled and ps.iteration == ("once",)
    tech = lib.materials["M"].techniques[0]
    assert (tech.scheme, tech.lod_index, tech.name) == ("Default", 0, "")
    assert lib.materials["M"].receive_shadows is True


def test_render_state(compile_script):
    lib, ps = one_pass(compile_script, """
    depth_check off
    depth_write off
    depth_func greater_equal
    depth_bias 1.5 2
    cull_hardware anticlockwise
    cull_software none
    lighting off
    colour_write off
    polygon_mode wireframe
    scene_blend alpha_blend
    scene_blend_op reverse_subtract
    alpha_rejection greater 128
    ambient 0.1 0.2 0.3
    diffuse 0.5 0.5 0.5 0.5
    specular 1 1 1 32
    emissive vertexcolour
    iteration 4 per_light point
    shading phong""")
    assert lib.diagnostics == []
    assert (ps.depth_check, ps.depth_write, ps.depth_func, ps.depth_bias) == \
        (False, False, "greater_equal", (1.5, 2.0))
    assert (ps.cull_hardware, ps.cull_software, ps.lighting, ps.colour_write) == \
        ("anticlockwise", "none", False, False)
    assert ps.polygon_mode == "wireframe"
    assert ps.scene_blend == BlendDef("src_alpha", "one_minus_src_alpha", "reverse_subtract")
    assert ps.alpha_rejection == ("greater", 128.0)
    assert ps.ambient == (0.1, 0.2, 0.3, 1.0) and ps.diffuse == (0.5, 0.5, 0.5, 0.5)
    assert ps.specular == (1.0, 1.0, 1.0, 1.0, 32.0)
    assert ps.attributes["emissive"] == ("vertexcolour",) and ps.attributes["shading"] == ("phong",)
    assert ps.iteration == ("4", "per_light", "point")


def test_scene_blend_factors_and_separate(compile_script):
    _, ps = one_pass(compile_script, "scene_blend one one_minus_dest_alpha\n"
                                     "separate_scene_blend_op add max")
    assert (ps.scene_blend.src, ps.scene_blend.dst) == ("one", "one_minus_dest_alpha")
    assert (ps.scene_blend.op, ps.scene_blend.op_alpha) == ("add", "max")


def test_program_refs_with_params(compile_script):
    lib, ps = one_pass(compile_script, """
    vertex_program_ref VP
    {
        param_named_auto wvp worldviewproj_matrix
        param_named_auto light light_position 2
        param_named tint float3 1 0.5 0
        param_named sMap int 3
    }
    fragment_program_ref FP { param_indexed_auto 4 time_0_x 10 }""",
        "vertex_program VP glsl { source v.glsl }\nfragment_program FP glsl { source f.glsl }\n")
    assert lib.diagnostics == []
    assert (ps.vertex_program, ps.fragment_program) == ("VP", "FP")
    p = ps.programs["vertex"].params
    assert [(x.kind, x.name, x.auto, x.extra) for x in p[:2]] == [
        ("named_auto", "wvp", "worldviewproj_matrix", ()), ("named_auto", "light",
                                                             "light_position", (2,))]
    assert (p[2].type, p[2].values) == ("float3", (1.0, 0.5, 0.0))
    assert (p[3].type, p[3].values) == ("int", (3,)) and isinstance(p[3].values[0], int)
    q = ps.programs["fragment"].params[0]
    assert (q.kind, q.index, q.auto, q.extra) == ("indexed_auto", 4, "time_0_x", (10.0,))


def test_inline_program_is_defined_and_used(compile_script):
    lib, ps = one_pass(compile_script, "fragment_program Inline glsl { source i.glsl }")
    assert "Inline" in lib.programs and ps.fragment_program == "Inline"


def test_texture_units(compile_script):
    lib, ps = one_pass(compile_script, """
    texture_unit Diffuse
    {
        texture wall.png 2d 4 PF_A8R8G8B8 gamma
        tex_address_mode clamp mirror
        tex_border_colour 1 0 0
        filtering trilinear
        max_anisotropy 8
        tex_coord_set 1
        binding_type vertex
        colour_op_ex blend_manual src_texture src_current 0.2
    }
    texture_unit G
    {
        content_type compositor SSAO/GBuffer mrt 1
        filtering none
    }
    texture_unit { texture sky.dds cubic }""")
    assert lib.diagnostics == []
    d, g, s = ps.texture_units
    assert (d.name, d.texture, d.texture_type, d.mipmaps, d.pixel_format, d.hw_gamma) == \
        ("Diffuse", "wall.png", "2d", 4, "PF_A8R8G8B8", True)
    assert d.address_mode == ("clamp", "mirror", "clamp") and d.border_colour == (1, 0, 0, 1)
    assert d.filtering == ("linear", "linear", "linear") and d.max_anisotropy == 8
    assert (d.tex_coord_set, d.binding_type) == (1, "vertex")
    assert d.attributes["colour_op_ex"] == ("blend_manual", "src_texture", "src_current", "0.2")
    assert g.content_type == "compositor" and g.filtering == ("point", "point", "none")
    ref = g.compositor_ref
    assert (ref.compositor, ref.texture, ref.mrt) == ("SSAO/GBuffer", "mrt", 1)
    assert (s.texture, s.texture_type) == ("sky.dds", "cubic")


def test_sampler_objects_and_sampler_ref(compile_script):
    lib, ps = one_pass(compile_script, "texture_unit\n{\n texture a.png\n sampler_ref Clamp\n"
                                       " max_anisotropy 4\n}",
                       "sampler Clamp\n{\n tex_address_mode clamp\n filtering none\n"
                       " max_anisotropy 2\n}\n")
    assert lib.diagnostics == []
    tu = ps.texture_units[0]
    assert tu.sampler_ref == "Clamp" and tu.address_mode == ("clamp",) * 3
    assert tu.filtering == ("point", "point", "none") and tu.max_anisotropy == 4


def test_technique_properties_and_schemes(compile_script):
    lib = compile_script("material M {\n technique T {\n  scheme GBuffer\n  lod_index 2\n"
                         "  shadow_caster_material Caster\n }\n technique {}\n}\n")
    t1, t2 = lib.materials["M"].techniques
    assert (t1.name, t1.scheme, t1.lod_index) == ("T", "GBuffer", 2)
    assert t1.attributes["shadow_caster_material"] == ("Caster",)
    assert lib.materials["M"].technique_for("GBuffer") is t1
    assert lib.materials["M"].technique_for() is t2


def test_material_errors(compile_script, messages):
    lib = compile_script("""material M
{
    technique
    {
        pass
        {
            depth_chek off
            depth_check on off
            depth_check maybe
            cull_hardware sideways
            ambient 1 x 0
            texture_unit { texture a.png cubik }
            texture_unti { }
            alpha_rejection greater 300
        }
    }
    lod_values 10 far
}
material { }
""")
    assert messages(lib) == [
        "unknown keyword 'depth_chek' in pass; did you mean 'depth_check'?",
        "'depth_check' expects 1 argument (on|off), got 2",
        "'depth_check' expects on or off, got 'maybe'",
        "'cull_hardware' expects clockwise|anticlockwise|none, got 'sideways'",
        "'ambient' expects a number, got 'x'",
        "'texture' does not take 'cubik'; expected a texture type (1d|2d|3d|cubic|2darray), a "
        "mipmap count, 'unlimited', 'gamma' or a pixel format; did you mean 'cubic'?",
        "unknown object 'texture_unti' in pass of material 'M'; did you mean 'texture_unit'?",
        "'alpha_rejection' value must be 0..255, got 300",
        "'lod_values' expects a number, got 'far'",
        "material needs a name: 'material NAME { ... }'",
    ]
    e = lib.errors[0]
    assert (e.line, e.column) == (7, 13) and e.loc.excerpt().splitlines()[1].strip() == "^"
    assert lib.errors[1].column == 28          # points at the first extra argument


def test_lenient_numbers_warn(compile_script, messages):
    lib, ps = one_pass(compile_script, "ambient 0.5f 0x1 1")
    assert ps.ambient == (0.5, 0.0, 1.0, 1.0)
    assert messages(lib, "warning") == [
        "'0.5f' is read as 0.5: OGRE ignores the trailing 'f'",
        "'0x1' is read as 0: OGRE ignores the trailing 'x1'"]


def test_unknown_plugin_object_is_kept_and_warned_once(compile_script, messages):
    lib, ps = one_pass(compile_script, "particle_system { quota 10 }\n"
                                       "particle_system { }")
    assert len(lib.unknown) == 2 and lib.unknown[0].cls == "particle_system"
    assert lib.unknown[0].parent == "pass of material 'M'"
    (w,) = messages(lib, "warning")
    assert w.startswith("unknown object class 'particle_system' in pass of material 'M': kept")
    assert lib.errors == []


def test_rtshader_system_is_kept_per_scheme(compile_script, messages):
    lib, ps = one_pass(compile_script, "rtshader_system GBuffer\n{\n"
                                       "    lighting_stage gbuffer normal_viewdepth viewpos\n}\n"
                                       "rtshader_system { lighting_stage per_pixel }\n"
                                       "rtshader_system GBuffer { light_count 1 }")
    assert lib.unknown == [] and lib.errors == [] and messages(lib, "warning") == []
    gb, default = ps.rtshader
    assert (gb.scheme, default.scheme) == ("GBuffer", "")
    assert [(p.name, p.values) for p in gb.properties] == [
        ("lighting_stage", ("gbuffer", "normal_viewdepth", "viewpos")), ("light_count", ("1",))]
    assert gb.properties[0].loc.column == 5 and default.properties[0].values == ("per_pixel",)


_INHERITED_REF = """
fragment_program A_fp glsl { source a.glsl }
fragment_program B_fp glsl { source b.glsl }
abstract material Root { technique { pass { texture_unit occ { } } } }
abstract material Base : Root { technique { pass { fragment_program_ref A_fp { } } } }
material Late : Base
{
 technique
 {
  pass
  {
   %s
  }
 }
}
"""


def test_base_program_ref_placed_after_the_own_one_is_warned(compile_script, messages):
    """OGRE's overlay puts the base's ``fragment_program_ref A_fp`` after
    the derived pass's ``texture_unit occ`` (which overrides the base's), so
    the derived pass's own ``B_fp`` written before it is replaced: OGRE 1.12
    itself keeps A_fp (checked with Debian's python3-ogre-1.12:
    ``Pass.getFragmentProgramName()``). We keep OGRE's result and say so."""
    lib = compile_script(_INHERITED_REF % "fragment_program_ref B_fp { }\n   texture_unit occ { }")
    ps = lib.materials["Late"].techniques[0].passes[0]
    assert ps.programs["fragment"].name == "A_fp"
    (w,) = messages(lib, "warning")
    assert w.startswith("fragment_program_ref 'B_fp' has no effect: inheritance places the "
                        "base's fragment_program_ref 'A_fp' (test.material:5:")
    (d,) = [d for d in lib.diagnostics if d.severity == "warning"]
    assert (d.line, d.column) == (12, 25)          # at the lost reference's name


def test_own_program_ref_written_after_the_override_wins_quietly(compile_script, messages):
    for body in ("texture_unit occ { }\n   fragment_program_ref B_fp { }",
                 "fragment_program_ref B_fp { }",
                 "fragment_program_ref A_fp { }\n   texture_unit occ { }"):
        lib = compile_script(_INHERITED_REF % body)
        ps = lib.materials["Late"].techniques[0].passes[0]
        assert ps.programs["fragment"].name == ("A_fp" if "A_fp" in body else "B_fp"), body
        assert messages(lib, None) == [], body
