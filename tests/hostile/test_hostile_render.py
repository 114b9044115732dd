"""render on broken or careless input: script errors of what it uses, samplers
on units without a texture, a compositor without target_output, integer
targets sampled as float, non-finite parameters and cameras. Each fails with
located lines (or, where OGRE accepts it, warns), never a silent black image.
"""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

GRAPH_DATA = Path(__file__).resolve().parents[1] / "data" / "graph"

PROGRAMS = """
fragment_program H/Fill_fp glsl
{
    source fill_fp.glsl
}
fragment_program H/Copy_fp glsl
{
    source copy_fp.glsl
}
"""


def _material(name: str, program: str, params: str, units: str = "") -> str:
    return f"""
material {name}
{{
    technique
    {{
        pass
        {{
            vertex_program_ref Ogre/Compositor/StdQuad_vp {{}}
            fragment_program_ref {program}
            {{
                {params}
            }}
            {units}
        }}
    }}
}}
"""


def _quad_compositor(name: str, material: str) -> str:
    return f"""
compositor {name}
{{
    technique
    {{
        target_output
        {{
            input none
            pass render_quad
            {{
                material {material}
            }}
        }}
    }}
}}
"""


def _location(root: Path, materials: str, compositors: str) -> Path:
    loc = root / "mine"
    loc.mkdir()
    for shader in ("fill_fp.glsl", "copy_fp.glsl"):
        shutil.copy(GRAPH_DATA / shader, loc / shader)
    (loc / "h.program").write_text(PROGRAMS)
    (loc / "h.material").write_text(materials)
    (loc / "h.compositor").write_text(compositors)
    # A 2x2 white PNG for the texture units (written by Pillow, not by hand).
    from PIL import Image
    Image.new("RGB", (2, 2), (255, 255, 255)).save(loc / "white.png")
    return loc


def _render(hostile, chain: str, *extra: str):
    return hostile("render", "--location", "mine", "--chain", chain, "--size", "8x8",
                   "-o", "out.npy", *extra)


@pytest.mark.parametrize("line, expected", [
    ("param_named colour flaot4 0.25 0.5 0.75 1",
     "h.material:11:36: error: unknown parameter type 'flaot4'"),
    ("param_named colour float4 0.25 0.5 0.75 1\n                param_named_auto k no_such_auto",
     "h.material:12:36: error: unknown auto constant 'no_such_auto'"),
])
def test_render_fails_on_script_errors_of_the_material_it_uses(hostile, tmp_path, line,
                                                                expected):
    _location(tmp_path, _material("H/M", "H/Fill_fp", line) +
              _material("H/Other", "H/Fill_fp", "param_named colour float4 1 1 1 1"),
              _quad_compositor("H/C", "H/M") + _quad_compositor("H/Good", "H/Other"))
    r = _render(hostile, "H/C")
    r.assert_clean_error(expected)
    assert not (tmp_path / "out.npy").exists()
    # check reports the same error; a chain that does not use it still renders.
    hostile("check", "mine").assert_clean_error(expected)
    _render(hostile, "H/Good").assert_ok()
    assert np.allclose(np.load(tmp_path / "out.npy")[0, 0], 1.0)


def test_pytest_fixture_fails_on_script_errors(compositor_render, tmp_path):
    from compositor import Resources
    from compositor.errors import ScriptErrors
    loc = _location(tmp_path, _material("H/M", "H/Fill_fp",
                                        "param_named colour flaot4 0.25 0.5 0.75 1"),
                    _quad_compositor("H/C", "H/M"))
    res = Resources.from_cfg()
    res.add_location(loc)
    try:
        with pytest.raises(ScriptErrors, match=r"h\.material:11:36: error: unknown parameter"):
            compositor_render("H/C", (8, 8), resources=res)
    finally:
        res.release()


def _sampler_case(tmp_path: Path, value: str) -> None:
    _location(tmp_path, _material("H/M", "H/Copy_fp", f"param_named src {value}",
                                  "texture_unit\n            {\n                texture white.png"
                                  "\n            }"),
              _quad_compositor("H/C", "H/M"))


def test_float_on_a_sampler_is_an_error(hostile, tmp_path):
    _sampler_case(tmp_path, "float 0.5")
    _render(hostile, "H/C").assert_clean_error(
        "h.material:11:17: error: param_named src float: 'src' is a sampler2D",
        "param_named src int N")


@pytest.mark.parametrize("unit", ["-1", "1000000"])
def test_a_unit_gl_does_not_have_is_an_error(hostile, tmp_path, unit):
    _sampler_case(tmp_path, f"int {unit}")
    _render(hostile, "H/C").assert_clean_error(
        f"h.material:11:17: error: param_named src int {unit}: texture unit {unit} does not "
        f"exist")


def test_a_unit_without_texture_warns(hostile, tmp_path):
    # OGRE accepts it (GL reads black there): a warning, and the render is written.
    _sampler_case(tmp_path, "int 7")
    r = _render(hostile, "H/C")
    r.assert_ok()
    assert "h.material:11:17: warning: param_named src int 7" in r.stderr
    assert "none at unit 7" in r.stderr
    # The same files with unit 0: the white texture, and no warning.
    shutil.rmtree(tmp_path / "mine")
    _sampler_case(tmp_path, "int 0")
    r = _render(hostile, "H/C")
    r.assert_ok()
    assert "warning" not in r.stderr, r.stderr
    assert np.allclose(np.load(tmp_path / "out.npy")[..., :3], 1.0)


def test_a_compositor_without_target_output_warns(hostile, tmp_path):
    _location(tmp_path, _material("H/M", "H/Fill_fp", "param_named colour float4 1 1 1 1"),
              """
compositor H/NoOutput
{
    technique
    {
        texture rt target_width target_height PF_FLOAT32_RGBA
        target rt
        {
            input none
            pass render_quad
            {
                material H/M
            }
        }
    }
}
""")
    r = _render(hostile, "H/NoOutput")
    r.assert_ok()
    assert "h.compositor:4:5: warning: compositor 'H/NoOutput' has no target_output" in r.stderr


SINT_COMPOSITOR = """
compositor H/Sint
{
    technique
    {
        texture rt target_width target_height PF_R8_SINT
        target rt
        {
            input none
            pass render_quad
            {
                material H/M
            }
        }
        target_output
        {
            input none
            pass render_quad
            {
                material H/Copy
                input 0 rt
            }
        }
    }
}
"""

#: A tiny test shader: an integer target needs an integer output.
INTEGER_FILL = """#version 330 core
out ivec4 fragColour;
void main() { fragColour = ivec4(1, 2, 3, 4); }
"""


def test_an_integer_target_sampled_as_float_warns(hostile, tmp_path):
    _location(tmp_path,
              _material("H/M", "H/Fill_fp", "param_named colour float4 1 1 1 1")
              + _material("H/Copy", "H/Copy_fp", "", "texture_unit\n            {\n"
                                                     "            }"),
              SINT_COMPOSITOR)
    r = _render(hostile, "H/Sint")
    r.assert_ok()
    assert "renders into PF_R8_SINT but program 'H/Fill_fp' writes no integer output" \
        in r.stderr, r.stderr
    assert "warning: sampler 'src' is a sampler2D but texture unit 0 of material 'H/Copy' " \
           "holds an integer texture" in r.stderr, r.stderr


def test_an_integer_target_written_as_integer_does_not_warn_of_it(hostile, tmp_path):
    loc = _location(tmp_path,
                    _material("H/M", "H/IntFill_fp", "")
                    + _material("H/Copy", "H/Copy_fp", "", "texture_unit\n            {\n"
                                                           "            }"),
                    SINT_COMPOSITOR)
    (loc / "int_fill_fp.glsl").write_text(INTEGER_FILL)
    (loc / "h.program").write_text(PROGRAMS + "fragment_program H/IntFill_fp glsl\n{\n"
                                   "    source int_fill_fp.glsl\n}\n")
    r = _render(hostile, "H/Sint", "--texture", "H/Sint:rt")
    r.assert_ok()
    assert "writes no integer output" not in r.stderr, r.stderr
    assert np.load(tmp_path / "out.npy")[0, 0, 0] == 1


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "1,nan"])
def test_non_finite_set_is_an_error(hostile, value):
    r = hostile("render", "--sample", "cornell", "--technique", "Crytek", "--size", "16x12",
                "--set", f"cSampleLengthWorldSpace={value}", "-o", "out.npy")
    r.assert_clean_error("--set value must be finite numbers")


def test_set_param_refuses_non_finite_values():
    from compositor import Resources
    from compositor.errors import UsageError
    res = Resources.from_cfg()
    try:
        with res.compile("SSAO/Crytek/NoFilter", (8, 6)) as graph:
            with pytest.raises(UsageError, match="must be finite"):
                graph.set_param("cSampleLengthWorldSpace", float("nan"))
    finally:
        res.release()


@pytest.mark.parametrize("camera, expected", [
    ("1e308,0,0,-1e308,0,0", "does not fit GL's 32-bit floats"),
    ("3e38,0,0,-3e38,0,0", "too far apart for GL's 32-bit floats"),
    ("0,5,20,0,5,0,1e-300", "fovy 1e-300 is too small"),
    ("0,5,20,0,5,0,45,0.1,1e308", "does not fit GL's 32-bit floats"),
])
def test_cameras_that_overflow_are_refused(hostile, camera, expected):
    for command in (("render", "-o", "out.npy"), ("reference", "--radius", "1", "-o", "r.npy")):
        r = hostile(command[0], "--sample", "cornell", "--size", "16x12",
                    f"--camera={camera}", *command[1:])
        r.assert_clean_error(expected)
        assert "RuntimeWarning" not in r.output, r.output


def test_stability_case_typo_is_an_error_naming_the_cases(hostile):
    r = hostile("stability", "--case", "typo")
    r.assert_clean_error("--case typo: no case name contains it", "nominal", "grazing 45 deg")


def test_pytest_fixture_shows_graph_warnings(compositor_render, tmp_path):
    from compositor import Resources
    from compositor.testing import CompositorWarning
    loc = _location(tmp_path, _material("H/M", "H/Copy_fp", "param_named src int 7",
                                        "texture_unit\n            {\n                texture "
                                        "white.png\n            }"),
                    _quad_compositor("H/C", "H/M"))
    res = Resources.from_cfg()
    res.add_location(loc)
    try:
        with pytest.warns(CompositorWarning, match="none at unit 7"):
            compositor_render("H/C", (8, 8), resources=res)
    finally:
        res.release()


def test_render_fails_on_script_errors_a_material_inherits(hostile, tmp_path):
    base = _material("H/Base", "H/Fill_fp", "param_named colour flaot4 1 1 1 1")
    _location(tmp_path, base + "\nmaterial H/Child : H/Base\n{\n}\n",
              _quad_compositor("H/C", "H/Child"))
    _render(hostile, "H/C").assert_clean_error(
        "h.material:11:36: error: unknown parameter type 'flaot4'")


def test_graph_fails_on_script_errors_of_what_it_plans(hostile, tmp_path):
    _location(tmp_path, _material("H/M", "H/Fill_fp", "param_named colour flaot4 1 1 1 1"),
              _quad_compositor("H/C", "H/M"))
    r = hostile("graph", "H/C", "--location", "mine")
    r.assert_clean_error("h.material:11:36: error: unknown parameter type 'flaot4'")
