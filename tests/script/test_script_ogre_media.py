"""What OGRE's whole media needs from the script side: `float4x4` parameters
(HardwareSkinningShadow.material), a leading `#` comment (SdkTrays.material),
two script files of one name in one group (Rigs of Rods' two grass.material),
and ignored features failing unless the caller asks to go on."""
from __future__ import annotations

import pytest

from compositor.api import Resources
from compositor.errors import GraphError
from compositor.resource_groups import ResourceConfig
from compositor.library.load import load_group


def test_float4x4_parameter_is_a_float4_as_in_ogre(compile_script, messages):
    lib = compile_script("""
vertex_program P glsl
{
    source p.glsl
    default_params { param_named m float4x4 1 2 3 4 }
}""", "x.program")
    assert messages(lib) == []
    (m,) = lib.programs["P"].default_params
    assert m.type == "float4x4" and m.values == (1.0, 2.0, 3.0, 4.0)


def test_leading_hash_comment_lines(compile_script, messages):
    lib = compile_script("""# SdkTrays: the trays of OGRE's samples
   # indented, with a colon: and {braces}
material A
{
# inside too
    technique { pass { } }
}
""")
    assert messages(lib, None) == []
    assert list(lib.materials) == ["A"]


def test_a_hash_inside_a_word_is_not_a_comment(compile_script):
    lib = compile_script("material A#1\n{\n technique { pass { } }\n}\n")
    assert list(lib.materials) == ["A#1"]


def test_two_scripts_of_one_name_in_one_group_are_both_parsed(tmp_path):
    for folder, name in (("a", "Grass/One"), ("b", "Grass/Two")):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "grass.material").write_text(
            f"material {name}\n{{\n technique {{ pass {{ }} }}\n}}\n")
    (tmp_path / "a" / "tex.png").write_bytes(b"1")
    (tmp_path / "b" / "tex.png").write_bytes(b"2")
    cfg = ResourceConfig.from_paths([tmp_path / "a", tmp_path / "b"])
    group = cfg.groups["General"]
    lib = load_group(group, cache=False)
    assert {"Grass/One", "Grass/Two"} <= set(lib.materials)
    # other resources keep OGRE's first-location-wins lookup, with the warning
    assert group.find("tex.png").read_bytes() == b"1"
    assert any("duplicate resource 'tex.png'" in d.message for d in group.diagnostics)
    assert not any("grass.material" in d.message for d in group.diagnostics)


LOGIC = """
compositor WithLogic
{
    technique
    {
        compositor_logic MyLogic
        target_output { pass render_quad { material Flat } }
    }
}
material Flat
{
    technique { pass {
        vertex_program_ref Ogre/Compositor/StdQuad_vp {}
        fragment_program_ref Flat_fp {}
        texture_unit empty { }
    } }
}
fragment_program Flat_fp glsl { source flat_fp.glsl }
"""


def test_ignored_features_fail_unless_asked(tmp_path):
    (tmp_path / "t.compositor").write_text(LOGIC)
    (tmp_path / "flat_fp.glsl").write_text(
        "#version 330 core\nuniform sampler2D empty;\nout vec4 c;\n"
        "void main() { c = vec4(0.5) + texture(empty, vec2(0.5)); }\n")
    from compositor.resource_groups import data_root
    res = Resources.from_paths(tmp_path, data_root() / "materials", data_root() / "shaders")
    with pytest.raises(GraphError, match=r"t.compositor:6:9: error: .*unknown compositor_logic "
                                         r"'MyLogic' \(registered: GaussianBlur, HDR, Temporal; register "
                                         r"it with compositor.logic.register or --logic FILE.py\)"
                                         r".*allow_ignored=True"):
        res.plan(["WithLogic"], (8, 8))
    plan = res.plan(["WithLogic"], (8, 8), allow_ignored=True)
    warnings = [str(w) for w in plan.warnings]
    assert any("compositor_logic 'MyLogic'" in w for w in warnings)
    assert any("texture unit 0 has no texture" in w for w in warnings)


def test_render_cli_allow_ignored(tmp_path, capsys):
    from compositor.cli import main
    (tmp_path / "t.compositor").write_text(LOGIC)
    (tmp_path / "flat_fp.glsl").write_text(
        "#version 330 core\nuniform sampler2D empty;\nout vec4 c;\n"
        "void main() { c = vec4(0.5) + texture(empty, vec2(0.5)); }\n")
    out = tmp_path / "o.png"
    assert main(["render", "--location", str(tmp_path), "--chain", "WithLogic",
                 "--size", "8x8", "-o", str(out)]) != 0
    assert "allow_ignored" in capsys.readouterr().err and not out.exists()
    assert main(["render", "--location", str(tmp_path), "--chain", "WithLogic",
                 "--size", "8x8", "--allow-ignored", "-o", str(out)]) == 0
    assert "compositor_logic 'MyLogic'" in capsys.readouterr().err and out.exists()


def test_graph_cli_allow_ignored(tmp_path, capsys):
    from compositor.cli import main
    (tmp_path / "t.compositor").write_text(LOGIC)
    (tmp_path / "flat_fp.glsl").write_text(
        "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1); }\n")
    assert main(["graph", "--location", str(tmp_path), "WithLogic"]) != 0
    assert "t.compositor:6:9" in capsys.readouterr().err
    assert main(["graph", "--location", str(tmp_path), "WithLogic", "--allow-ignored"]) == 0
