"""GPU programs, parameters, shared parameters."""
from __future__ import annotations

import pytest

from compositor.defs.program import param_count, parse_defines


def test_program_declaration(compile_script):
    lib = compile_script("""
vertex_program VP glsl glsles
{
    source vp.glsl
    entry_point main2
    preprocessor_defines A=1,B;C=x
    profiles vs_3_0 arbvp1
    default_params
    {
        param_named_auto wvp worldviewproj_matrix
        param_named m matrix4x4 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1
        param_named flags bool4 on off true false
        shared_params_ref Shared
    }
}
fragment_program FP unified { delegate A  }
fragment_program A glsl { source a.glsl }
shared_params Shared { shared_param_named tint float4 [2] 1 2 3 4 }
""", "x.program")
    assert lib.diagnostics == []
    vp = lib.programs["VP"]
    assert (vp.stage, vp.languages, vp.source, vp.entry_point) == \
        ("vertex", ("glsl", "glsles"), "vp.glsl", "main2")
    assert vp.defines == {"A": "1", "B": "", "C": "x"} and vp.attributes["profiles"] == \
        ("vs_3_0", "arbvp1")
    wvp, m, flags, shared = vp.default_params
    assert m.values[0] == 1.0 and len(m.values) == 16 and flags.values == (1, 0, 1, 0)
    assert (shared.kind, shared.name) == ("shared_ref", "Shared")
    fp = lib.programs["FP"]
    assert fp.is_unified and fp.delegates == ("A",)
    tint = lib.shared_params["Shared"].params[0]
    assert (tint.type, tint.values) == ("float4", (1.0, 2.0, 3.0, 4.0, 0.0, 0.0, 0.0, 0.0))


@pytest.mark.parametrize("type_name, count", [
    ("float", 1), ("float3", 3), ("int4", 4), ("float4[2]", 8), ("float16", 16),
    ("matrix4x4", 16), ("uint2", 2), ("double", 1), ("bool3", 3), ("float0", None),
    ("vec4", None), ("matrix3x3", None)])
def test_param_counts_follow_ogre(type_name, count):
    assert param_count(type_name) == count


def test_defines():
    assert parse_defines("A, B=2 ;C=") == {"A": "", "B": "2", "C": ""}


def test_parameter_errors_and_warnings(compile_script, messages):
    lib = compile_script("""
fragment_program FP glsl
{
    source f.glsl
    entry_pont main
    default_params
    {
        param_named a float4 1 2
        param_named b float 1 2
        param_named c vec3 1 2 3
        param_named d int x
        param_named_auto e worldviewprojmatrix
        param_named_auto f light_position
        param_named_auto g texture_viewproj_matrix
        param_named_auto h camera_position 3
        param_named_auto i time
        param_indexed x float 1
        param_nmed j float 1
    }
}
vertex_program NoSource glsl { }
vertex_program NoLang { }
""", "x.program")
    assert messages(lib) == [
        "unknown keyword 'entry_pont' in vertex_program; did you mean 'entry_point'?"
        .replace("vertex_program", "fragment_program"),
        "unknown parameter type 'vec3'; expected float, float2..4, int, int2..4, uint.., "
        "double.., bool.. or matrix4x4 (arrays as float4[N])",
        "'param_named' expects an integer, got 'x'",
        "unknown auto constant 'worldviewprojmatrix'; did you mean 'worldviewproj_matrix'?",
        "auto constant 'light_position' needs an extra value (an index): 'param_named_auto f "
        "light_position 0'",
        "'param_indexed' expects a parameter index, got 'x'",
        "unknown keyword 'param_nmed' in default_params; did you mean 'param_named'?",
        "vertex_program 'NoSource' has no 'source'",
        "vertex_program 'NoLang' needs a language after its name (glsl, glsles, hlsl, cg, "
        "unified, ...)",
    ]
    warns = messages(lib, "warning")
    assert warns[0] == "'param_named' float4 expects 4 values, got 2; OGRE sets the rest to 0"
    assert warns[1] == "'param_named' float takes 1 value, got 2; the rest are ignored"
    assert warns[2] == "auto constant 'camera_position' takes no extra value; '3' is ignored"
    params = lib.programs["FP"].default_params
    assert params[0].values == (1.0, 2.0, 0.0, 0.0)
    g = next(p for p in params if p.name == "g")
    i = next(p for p in params if p.name == "i")
    assert g.extra == (0,) and i.extra == (1.0,)


def test_languages_not_compiled_here_keep_unknown_properties(compile_script, messages):
    lib = compile_script("vertex_program V hlsl { source v.hlsl\n column_major_matrices off\n"
                         " custom_thing 1 }", "x.program")
    assert messages(lib) == []
    assert messages(lib, "warning")[0].startswith("unknown keyword 'custom_thing' in "
                                                  "vertex_program")
    assert lib.programs["V"].attributes["custom_thing"] == ("1",)
