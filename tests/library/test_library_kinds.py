"""The registry of object kinds: every table reads it, and a new kind is one
``register`` call (compiled, merged, dumped, cached, looked up)."""
from __future__ import annotations

from dataclasses import dataclass

import pytest

from compositor.errors import SourceLoc
from compositor.frontend.catalog import Catalog
from compositor.library import KINDS, Library
from compositor.library.dump import dump_libraries
from compositor.library.kinds import Kind, register, unregister
from compositor.library.load import compile_text, load_group
from compositor.library.translate import Definitions
from compositor.script.nodes import Prop
from compositor.viewer.deps import Dependencies


def test_every_table_is_the_registrys():
    tables = [k.table for k in KINDS.values()]
    assert {"materials", "compositors", "programs", "shared_params", "samplers",
            "chains"} <= set(tables)
    assert list(Library().tables) == tables
    assert list(Definitions().tables) == tables
    assert list(Catalog(Library()).tables) == tables
    assert list(dump_libraries([])) == tables + ["unknown", "diagnostics"]


@dataclass
class ProbeDef:
    """A toy kind: ``light_probe NAME { radius R }``."""

    name: str
    radius: float = 1.0
    group: str = "General"
    loc: SourceLoc = SourceLoc("<none>")


def translate_probe(obj, ctx) -> ProbeDef:
    probe = ProbeDef(obj.name, group=ctx.group, loc=obj.loc(obj.name_tok))
    for c in obj.children:
        if isinstance(c, Prop) and c.name == "radius":
            probe.radius = float(c.values[0].value)
        else:
            ctx.error(c, f"unexpected '{c.name}' in light_probe")
    return probe


@pytest.fixture
def probe_kind():
    kind = register(Kind("probe", "probes", ("light_probe",), translate_probe,
                         lambda d, group: {"name": d.name, "radius": d.radius, "group": group}))
    try:
        yield kind
    finally:
        unregister("probe")
    assert "probe" not in KINDS


def test_a_registered_kind_is_compiled_dumped_and_looked_up(probe_kind):
    lib = compile_text("light_probe Sky { radius 2.5 }\nmaterial M { }\n", "p.material")
    assert lib.diagnostics == []
    assert lib.probes["Sky"].radius == 2.5 and lib.get("probe", "Sky") is lib.probes["Sky"]
    assert dump_libraries([lib])["probes"] == [{"name": "Sky", "radius": 2.5,
                                                "group": "General"}]
    catalog = Catalog(lib)
    assert catalog.get("probe", "Sky") is lib.probes["Sky"]
    assert catalog.probes["Sky"] is lib.probes["Sky"]
    assert catalog.group_of("probe", "Sky") == "General"
    # the viewer's dependencies compare definitions of any kind
    deps = Dependencies()
    deps.add_definition("probe", "Sky", ProbeDef("Sky", 1.0, loc=lib.probes["Sky"].loc))
    assert deps.changed_definitions(catalog) == ["probe Sky"]


def test_a_registered_kind_is_checked_for_duplicates(probe_kind):
    lib = compile_text("light_probe Sky { radius 1 }\nlight_probe Sky { radius 2 }\n", "p.x")
    assert [e.message for e in lib.errors] == ["probe 'Sky' already defined at p.x:1:13"]
    assert lib.probes["Sky"].radius == 1.0


def test_without_the_kind_the_class_is_unknown():
    lib = compile_text("light_probe Sky { radius 2.5 }\n")
    assert [u.cls for u in lib.unknown] == ["light_probe"]
    assert "unknown object class 'light_probe'" in lib.warnings[0].message
    with pytest.raises(AttributeError):
        lib.probes


def test_the_cache_does_not_serve_a_script_compiled_under_another_registry(make_group):
    group = make_group({"p.material": "light_probe Sky { radius 2.5 }\n"})
    assert [u.cls for u in load_group(group).unknown] == ["light_probe"]     # cached
    register(Kind("probe", "probes", ("light_probe",), translate_probe, lambda d, g: {}))
    try:
        group.rescan()
        lib = load_group(group)
        assert lib.unknown == [] and lib.probes["Sky"].radius == 2.5
    finally:
        unregister("probe")
    group.rescan()
    assert [u.cls for u in load_group(group).unknown] == ["light_probe"]


def test_a_kind_cannot_take_another_kinds_class_or_table():
    with pytest.raises(ValueError, match="already belongs to kind 'material'"):
        register(Kind("probe", "probes", ("material",), translate_probe, lambda d, g: {}))
    with pytest.raises(ValueError, match="already belongs to kind 'program'"):
        register(Kind("probe", "programs", ("light_probe",), translate_probe, lambda d, g: {}))
    assert "probe" not in KINDS


def test_library_takes_only_the_kinds_tables():
    with pytest.raises(TypeError, match="unexpected table 'probes'"):
        Library("General", probes={})


# -- the one merge -------------------------------------------------------------
# There were two: Library.merge kept the first definition of a name silently,
# the group's link reported the second as an error. OGRE's ResourceManager
# refuses a second resource of a name (ERR_DUPLICATE_ITEM, "Resource with the
# name X already exists") and keeps the first: one merge now does that.

def test_merging_libraries_keeps_the_first_and_reports_the_second():
    a = compile_text("material M { }\n", "a.material")
    b = compile_text("material M { }\nmaterial N { }\n", "b.material")
    first = a.materials["M"]
    duplicates = a.merge(b)
    assert [e.message for e in duplicates] == ["material 'M' already defined at a.material:1:10"]
    assert duplicates[0].loc.file == "b.material"
    assert a.materials["M"] is first and "N" in a.materials
    assert a.files == ["a.material", "b.material"]


def test_a_group_reports_duplicates_through_the_same_merge(make_group):
    group = make_group({"a.material": "material M { }\n", "b.material": "material M { }\n"})
    lib = load_group(group, cache=False)
    assert [e.message.split(" at ")[0] for e in lib.errors] == ["material 'M' already defined"]
    assert lib.materials["M"].loc.file.endswith("a.material")
    assert lib.errors[0].notes == ("the first definition is kept, as OGRE keeps it",)
