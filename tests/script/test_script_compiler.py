"""The compiler on the generic tree: abstract, inheritance, variables, imports."""
from __future__ import annotations

from compositor.library.load import compile_text, load_group

BASE = """
abstract material Base
{
    technique
    {
        pass Main
        {
            lighting off
            depth_write off
            texture_unit Diffuse { texture base.png }
            texture_unit { texture second.png }
        }
        pass Extra { depth_check off }
    }
}
"""


def test_abstract_objects_are_not_defined_but_serve_as_bases(compile_script):
    lib = compile_script(BASE + "material Derived : Base {}\n")
    assert set(lib.materials) == {"Derived"} and lib.diagnostics == []
    (tech,) = lib.materials["Derived"].techniques
    assert [p.name for p in tech.passes] == ["Main", "Extra"]
    main = tech.passes[0]
    assert (main.lighting, main.depth_write) == (False, False)
    assert [tu.texture for tu in main.texture_units] == ["base.png", "second.png"]


def test_child_properties_override_base_properties(compile_script):
    lib = compile_script(BASE + """
material Derived : Base
{
    technique { pass Main { lighting on } }
}
""")
    main = lib.materials["Derived"].techniques[0].passes[0]
    assert main.lighting is True and main.depth_write is False


def test_named_children_match_by_name_unnamed_by_position(compile_script):
    lib = compile_script(BASE + """
material Derived : Base
{
    technique
    {
        pass Main
        {
            texture_unit Diffuse { texture mine.png }
            texture_unit { texture unnamed_override.png }
        }
    }
}
""")
    main = lib.materials["Derived"].techniques[0].passes[0]
    assert [tu.texture for tu in main.texture_units] == ["mine.png", "unnamed_override.png"]


def test_new_children_are_added_after_the_base_ones(compile_script):
    lib = compile_script(BASE + """
material Derived : Base { technique { pass Third { } } }
""")
    names = [p.name for p in lib.materials["Derived"].techniques[0].passes]
    assert names == ["Main", "Extra", "Third"]


def test_wildcard_names_override_every_matching_child(compile_script):
    lib = compile_script(BASE + """
material Derived : Base { technique { pass * { colour_write off } } }
""")
    passes = lib.materials["Derived"].techniques[0].passes
    assert [p.name for p in passes] == ["Main", "Extra"]
    assert all(p.colour_write is False for p in passes)
    assert passes[0].depth_write is False and passes[1].depth_check is False


def test_nested_object_inherits_from_a_top_level_abstract_pass(compile_script):
    lib = compile_script("""
abstract pass Quad
{
    depth_check off
    cull_hardware none
}
material M { technique { pass : Quad { lighting off } } }
""")
    (ps,) = lib.materials["M"].techniques[0].passes
    assert (ps.depth_check, ps.cull_hardware, ps.lighting) == (False, "none", False)


def test_several_bases_apply_in_order(compile_script):
    """OGRE overlays the bases one after the other. The first base's children
    are copied in and become the object's own, so for a property inside a
    child the first base wins; a property of the object itself comes from
    the last base (the bases' properties are queued in order)."""
    lib = compile_script("""
abstract material A
{
    receive_shadows off
    technique { pass {
        depth_check off
        lighting off
    } }
}
abstract material B
{
    receive_shadows on
    technique { pass {
        lighting on
        depth_write off
    } }
}
material C : A B {}
""")
    mat = lib.materials["C"]
    (ps,) = mat.techniques[0].passes
    assert (ps.depth_check, ps.lighting, ps.depth_write) == (False, False, False)
    assert mat.receive_shadows is True


def test_base_defined_after_its_user_and_chains_of_bases(compile_script):
    lib = compile_script("""
material C : B {}
material B : A { technique { pass { lighting off } } }
material A { technique { pass { depth_check off } } }
""")
    (ps,) = lib.materials["C"].techniques[0].passes
    assert (ps.depth_check, ps.lighting) == (False, False)
    assert lib.diagnostics == []


def test_inheritance_errors(compile_script, messages):
    lib = compile_script("material A : Nope {}\nmaterial B : B {}\n"
                         "material C : D {}\nmaterial D : C {}\n")
    errs = lib.errors
    assert errs[0].message.startswith("base object 'Nope' of material 'A' not found")
    assert (errs[0].line, errs[0].column) == (1, 14)
    assert "inheritance cycle: B -> B" in messages(lib)
    assert "inheritance cycle: C -> D -> C" in messages(lib)
    assert set(lib.materials) == {"A", "B", "C", "D"}     # still built


def test_variables_scoped_lookup_and_resplit(compile_script):
    lib = compile_script("""
set $texture global.png
material M
{
    set $colour "0.5 0.25 0 1"
    technique
    {
        pass
        {
            set $texture pass.png
            diffuse $colour
            texture_unit { texture $texture }
        }
        pass { texture_unit { texture $texture } }
    }
}
""")
    assert lib.diagnostics == []
    p1, p2 = lib.materials["M"].techniques[0].passes
    assert p1.diffuse == (0.5, 0.25, 0.0, 1.0)
    assert p1.texture_units[0].texture == "pass.png" and p2.texture_units[0].texture == "global.png"


def test_derived_object_sets_variables_its_base_uses(compile_script):
    lib = compile_script("""
abstract material Textured { technique { pass { texture_unit { texture $Albedo } } } }
material Red : Textured { set $Albedo red.png }
material Blue : Textured { set $Albedo blue.png }
""")
    tex = {n: m.techniques[0].passes[0].texture_units[0].texture for n, m in lib.materials.items()}
    assert tex == {"Red": "red.png", "Blue": "blue.png"} and lib.diagnostics == []


def test_variable_errors(compile_script):
    lib = compile_script("""
material M
{
    set $a $b
    set $loop "x $loop"
    technique { pass { texture_unit { texture $missing } } }
    technique { pass { texture_unit { texture $loop } } }
    set $c
}
""")
    msgs = [(e.line, e.message) for e in lib.errors]
    assert (4, "'set' expects a word or a quoted string as the value, not a variable") in msgs
    assert any(line == 6 and m == "undefined variable '$missing'" for line, m in msgs)
    assert any(line == 7 and m.startswith("variable expansion loops: $loop") for line, m in msgs)
    assert any(line == 8 and m.startswith("'set' expects a variable and one value") for line, m in msgs)


def test_import_named_and_star(make_group):
    group = make_group({
        "base.material": "abstract material A { technique { pass { lighting off } } }\n"
                         "abstract material B { technique { pass { depth_check off } } }\n",
        "user.material": "import A from base.material\nimport * from \"base.material\"\n"
                         "material UA : A {}\nmaterial UB : B {}\n",
    })
    lib = load_group(group)
    assert lib.diagnostics == []
    assert set(lib.materials) == {"UA", "UB"}      # imported objects are not re-created
    assert lib.materials["UA"].techniques[0].passes[0].lighting is False
    assert lib.materials["UB"].techniques[0].passes[0].depth_check is False


def test_imports_of_imports_and_cycles(make_group):
    group = make_group({
        "a.material": "import * from b.material\nmaterial X : Y {}\n",
        "b.material": "import * from c.material\nabstract material Y : Z {}\n",
        "c.material": "import * from a.material\nabstract material Z "
                      "{ technique { pass { lighting off } } }\n",
    })
    lib = load_group(group)
    assert lib.materials["X"].techniques[0].passes[0].lighting is False
    cycles = sorted({e.message for e in lib.errors})
    assert "import cycle: a.material -> b.material -> c.material -> a.material" in cycles
    e = next(e for e in lib.errors if e.message.startswith("import cycle: a.material"))
    assert e.loc.file.endswith("c.material") and (e.line, e.column) == (1, 15)


def test_import_errors(make_group):
    group = make_group({
        "a.material": "import X from missing.material\nimport Y from ../x.material\n"
                      "import Q from b.material\nimport too few\nmaterial M { import * from b }\n",
        "b.material": "abstract material P {}\n",
    })
    lib = load_group(group)
    errs = [(e.line, e.message) for e in lib.errors]
    assert errs[0][0] == 1 and errs[0][1].startswith(
        "cannot import 'X' from 'missing.material': script 'missing.material' not found in "
        "resource group 'General'; searched: ")
    assert (2, "cannot import from '../x.material': scripts can only import resources of their "
               "group (by file name, without a path)") in errs
    assert (3, "'Q' is not defined in 'b.material'") in errs
    assert any(line == 4 and m.startswith("'import' expects 'import NAME from FILE'")
               for line, m in errs)
    assert (5, "'import' is only allowed at the top level of a script") in errs
    assert "M" in lib.materials


def test_absolute_import_path_is_refused(make_group):
    lib = load_group(make_group({"a.material": "import * from /etc/passwd\n"}))
    assert lib.errors[0].message.startswith("cannot import from '/etc/passwd': scripts can only "
                                            "import resources of their group")


def test_compile_text_imports_from_the_given_group(make_group):
    group = make_group({"base.material": "abstract material B { technique { pass { lighting off } } }\n"})
    lib = compile_text("import B from base.material\nmaterial M : B {}\n", "mine.material",
                       group=group)
    assert lib.materials["M"].techniques[0].passes[0].lighting is False
    lone = compile_text("import B from base.material\nmaterial M : B {}\n")
    assert lone.errors[0].message == ("cannot import from 'base.material': this script was "
                                      "compiled without a resource group to look in")


def test_pass_inside_a_compositor_has_a_type_not_a_name(compile_script):
    lib = compile_script("compositor C { technique { target_output { pass clear { } } } }",
                         "c.compositor")
    (ps,) = lib.compositors["C"].techniques[0].targets[0].passes
    assert ps.type == "clear"
