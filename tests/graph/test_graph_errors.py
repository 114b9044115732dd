"""Every build-time error names the script line of the offending declaration."""
from __future__ import annotations

import pytest
from graph_defs import (LOCATIONS, compositor, library, material, named, output, program, quad,
                        scene_pass, target, tex, unit)

from compositor.defs.model import ComputePassDef, StencilPassDef
from compositor.errors import GraphError, ResourceNotFound
from compositor.frontend import BuildOptions, Catalog, build_graph
from compositor.graph import Limits
from compositor.resource_groups import ResourceConfig


def build(*defs, chain=("A",), size=(32, 16), **kw):
    cfg = ResourceConfig.from_paths(LOCATIONS)
    return build_graph(Catalog(library(*defs), cfg.groups), list(chain), size, BuildOptions(**kw))


def error(*defs, cls=GraphError, **kw):
    with pytest.raises(cls) as info:
        build(*defs, **kw)
    e = info.value
    assert e.loc is not None and e.loc.line > 0, f"no location in: {e}"
    assert str(e).startswith(f"{e.loc.file}:{e.loc.line}:{e.loc.column}: error: ")
    return e


def test_unknown_target_texture():
    t = target("rtt", quad("T/Gradient"))
    e = error(compositor("A", t, textures=[tex("rt")]))
    assert e.loc == t.loc and "'rtt' is not a texture" in e.message and "'rt'" in e.message


def test_unknown_input_texture():
    q = quad("T/Copy", (0, "nope"))
    e = error(compositor("A", output(q), textures=[tex("rt")]))
    assert e.loc == q.inputs[0].loc and "input 0 'nope'" in e.message


def test_mrt_index_out_of_range():
    q = quad("T/Copy", (0, "mrt", 2))
    e = error(compositor("A", target("mrt", quad("T/Mrt")), output(q),
                         textures=[tex("mrt", "PF_FLOAT32_RGBA", "PF_FLOAT32_RGBA")]))
    assert e.loc == q.inputs[0].loc and "MRT index 2 is out of range (0..1)" in e.message


def test_input_unit_not_used_by_material():
    q = quad("T/Copy", (0, "rt"), (3, "rt"))
    e = error(compositor("A", target("rt", quad("T/Gradient")), output(q),
                         textures=[tex("rt")]))
    assert e.loc == q.inputs[1].loc
    assert "material 'T/Copy' has no texture unit 3" in e.message


def test_unknown_pixel_format():
    t = tex("rt", "PF_FLOAT32_RGBB")
    e = error(compositor("A", target("rt", quad("T/Gradient")), output(quad("T/Gradient")),
                         textures=[t]))
    assert e.loc == t.loc and "unknown pixel format 'PF_FLOAT32_RGBB'" in e.message
    assert "did you mean 'PF_FLOAT32_RGB" in e.message


def test_unrenderable_format():
    t = tex("rt", "PF_DXT5")
    e = error(compositor("A", target("rt", quad("T/Gradient")), output(quad("T/Gradient")),
                         textures=[t]))
    assert e.loc == t.loc and "cannot be a render target" in e.message


def test_texture_larger_than_gl_limit():
    t = tex("big", w=8192, h=4)
    e = error(compositor("A", target("big", quad("T/Gradient")), output(quad("T/Gradient")),
                         textures=[t]), limits=Limits(max_texture_size=4096))
    assert e.loc == t.loc and "larger than this GL's maximum texture size 4096" in e.message


def test_too_many_mrt_surfaces():
    t = tex("mrt", *["PF_BYTE_RGBA"] * 5)
    e = error(compositor("A", target("mrt", quad("T/Mrt")), output(quad("T/Gradient")),
                         textures=[t]), limits=Limits(max_color_attachments=4))
    assert e.loc == t.loc and "at most 4" in e.message


def test_missing_material():
    q = quad("T/Gradiant")
    e = error(compositor("A", output(q)))
    assert e.loc == q.loc and "material 'T/Gradiant' is not defined" in e.message
    assert "did you mean 'T/Gradient'" in e.message


def test_missing_program():
    m = material("T/Bad", "T/Nothing_fp")
    e = error(compositor("A", output(quad("T/Bad"))), m)
    assert e.loc == m.techniques[0].passes[0].programs["fragment"].loc
    assert "fragment program 'T/Nothing_fp'" in e.message and "not defined" in e.message


def test_missing_program_source_file():
    p = program("T/Missing_fp", "fragment", "no_such_file.glsl")
    m = material("T/M", "T/Missing_fp")
    e = error(compositor("A", output(quad("T/M"))), p, m, cls=ResourceNotFound)
    assert e.loc == p.loc and "no_such_file.glsl" in str(e) and "searched" in str(e)


def test_missing_texture_file():
    u = unit("no_such_image.png")
    m = material("T/Tex", "T/Copy_fp", u)
    e = error(compositor("A", output(quad("T/Tex"))), m, cls=ResourceNotFound)
    assert e.loc == u.loc and "texture 'no_such_image.png' not found" in str(e)


def test_program_without_glsl_variant():
    p = program("T/Cg_fp", "fragment", "copy_fp.glsl", languages=("cg",))
    m = material("T/Cg", "T/Cg_fp")
    e = error(compositor("A", output(quad("T/Cg"))), p, m)
    assert "no technique this renderer supports" in e.message and "not GLSL" in e.message
    assert e.loc == p.loc


def test_unified_program_picks_its_glsl_delegate():
    cg = program("T/X_cg", "fragment", "copy_fp.glsl", languages=("cg",))
    gl = program("T/X_glsl", "fragment", "gradient_fp.glsl")
    from compositor.defs.model import GpuProgramDef
    uni = GpuProgramDef("T/X", "fragment", ("unified",), delegates=("T/X_cg", "T/X_glsl"))
    m = material("T/Uni", "T/X")
    g = build(compositor("A", output(quad("T/Uni"))), cg, gl, uni, m)
    rp = g.live_passes[0].payload.passes[0]
    assert rp.programs["fragment"].defn.name == "T/X_glsl"


def test_fixed_function_pass_gets_generated_programs():
    from compositor.defs.model import MaterialDef, PassDef, TechniqueDef
    m = MaterialDef("T/FF", [TechniqueDef(passes=[PassDef(loc=__import__("graph_defs").loc())])])
    g = build(compositor("A", output(quad("T/FF"))), m)
    progs = g.live_passes[0].payload.passes[0].programs
    assert (progs["vertex"].source, progs["fragment"].source) == ("FFP_vp.glsl", "FFP_fp.glsl")


def test_a_pass_with_one_program_only():
    from compositor.defs.model import MaterialDef, PassDef, ProgramRefDef, TechniqueDef
    gl = program("T/Only_fp", "fragment", "copy_fp.glsl")
    ps = PassDef(programs={"fragment": ProgramRefDef("fragment", "T/Only_fp")},
                 loc=__import__("graph_defs").loc())
    e = error(compositor("A", output(quad("T/Half"))), gl, MaterialDef("T/Half", [TechniqueDef(passes=[ps])]))
    assert "has a pass without a vertex program; a pass with programs needs both" in e.message


def test_stage_mismatch():
    m = material("T/Swapped", "Ogre/Compositor/StdQuad_vp")
    e = error(compositor("A", output(quad("T/Swapped"))), m)
    assert "declared as a vertex_program" in e.message


def test_unknown_compositor_in_chain():
    with pytest.raises(GraphError) as info:
        build(compositor("A", output(quad("T/Gradient"))), chain=["B", "A"])
    assert "unknown compositor 'B'" in info.value.message


def test_a_stencil_pass_in_a_target_without_depth_is_an_error_at_its_line():
    p = StencilPassDef(check=True, loc=__import__("graph_defs").loc())
    rt = tex("rt")
    rt.depth_pool = 0
    e = error(compositor("A", target("rt", p), output(quad("T/Copy", (0, "rt"))), textures=[rt]))
    assert e.loc == p.loc and "depth_pool 0" in e.message and "stencil" in e.message


def test_compute_pass_without_material():
    p = ComputePassDef(loc=__import__("graph_defs").loc())
    e = error(compositor("A", output(p)))
    assert e.loc == p.loc and e.message == "compute pass has no material"


def test_render_quad_without_material():
    q = quad("")
    e = error(compositor("A", output(q)))
    assert e.loc == q.loc and "no material" in e.message


def test_duplicate_texture():
    t2 = tex("rt")
    e = error(compositor("A", output(quad("T/Gradient")), textures=[tex("rt"), t2]))
    assert e.loc == t2.loc and "twice" in e.message


def test_texture_ref_name_clash():
    from graph_defs import ref
    gb = compositor("G", target("x", quad("T/Gradient")), textures=[tex("x", scope="chain")])
    r = ref("x", "G", "x")
    a = compositor("A", output(quad("T/Copy", (0, "x"))), textures=[tex("x")], refs=[r])
    e = error(gb, a, chain=["G", "A"])
    assert e.loc == r.loc and "clashes" in e.message


def test_bad_viewport_size():
    with pytest.raises(GraphError, match="positive"):
        build(compositor("A", output(quad("T/Gradient"))), size=(0, 10))


def test_scheme_fallback_material_errors_at_build():
    c = compositor("A", target("rt", scene_pass("GBuffer")), output(quad("T/Copy", (0, "rt"))),
                   textures=[tex("rt")])
    m = material("GBuffer", "T/Nothing_fp")        # the scheme's material, broken
    e = error(c, m)
    assert "T/Nothing_fp" in e.message


def test_sampler_param_in_material_is_kept():
    m = material("T/P", "T/Fill_fp", params=[named("colour", "float4", 1, 2, 3, 4)])
    g = build(compositor("A", output(quad("T/P"))), m)
    params = g.live_passes[0].payload.passes[0].programs["fragment"].params
    assert params[-1].values == (1, 2, 3, 4)
