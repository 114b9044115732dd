"""Loading groups: OGRE's load order, duplicates, references, the cache."""
from __future__ import annotations

import os
import pickle

import pytest

from compositor.resource_groups import ResourceConfig
from compositor.library import load as loader
from compositor.library.cache import ScriptCache, cache_dir
from compositor.library.load import compile_text, load_config, load_group

PROGRAM = "vertex_program VP glsl { source vp.glsl }\nfragment_program FP glsl { source fp.glsl }\n"
MATERIAL = ("material M { technique { pass {\n"
            "  vertex_program_ref VP {}\n  fragment_program_ref FP {}\n} } }\n")


@pytest.fixture
def compiles(monkeypatch):
    """Records the display path of every script actually compiled."""
    seen: list[str] = []
    real = loader.compile_file

    def spy(rf, group, data=None, memo=None):
        seen.append(rf.name)
        return real(rf, group, data, memo)
    monkeypatch.setattr(loader, "compile_file", spy)
    return seen


def test_load_order_is_ogres(make_group, compiles):
    group = make_group({"z.program": PROGRAM, "a.material": MATERIAL,
                        "b.compositor": "compositor C { technique { target_output { } } }\n",
                        "a.chain": "chain K { compositor C }\n", "notes.txt": "not a script"})
    lib = load_group(group, cache=False)
    assert [os.path.basename(f) for f in lib.files] == ["z.program", "a.material",
                                                         "b.compositor", "a.chain"]
    assert compiles == ["z.program", "a.material", "b.compositor", "a.chain"]
    assert lib.diagnostics == []


def test_duplicates_name_the_first_definition(make_group):
    group = make_group({"a.material": "material X {}\n", "b.material": "\n\nmaterial X {}\n"})
    lib = load_group(group)
    (e,) = lib.errors
    assert e.loc.file.endswith("b.material") and (e.line, e.column) == (3, 10)
    first = lib.materials["X"].loc
    assert e.message == f"material 'X' already defined at {first}"
    assert first.file.endswith("a.material")


def test_references_are_checked_against_the_whole_group(make_group):
    group = make_group({
        "a.material": MATERIAL + "material N { technique { pass { vertex_program_ref FP {} "
                      "\n texture_unit { sampler_ref Nope }\n } } }\n",
        "z.program": PROGRAM,
        "c.chain": "chain K { compositor Missing }\n"})
    lib = load_group(group)
    msgs = [e.message for e in lib.errors]
    assert "'FP' is a fragment program, not a vertex program (defined at " in msgs[0]
    assert any(m.startswith("sampler 'Nope' (material 'N') is not defined") for m in msgs)
    assert any(m.startswith("chain 'K': compositor 'Missing' is not defined") for m in msgs)
    assert not any("program 'VP'" in m for m in msgs)


def test_load_config_groups_and_cross_group_programs(tmp_path):
    (tmp_path / "progs").mkdir()
    (tmp_path / "mats").mkdir()
    (tmp_path / "progs" / "p.program").write_text(PROGRAM)
    (tmp_path / "mats" / "m.material").write_text(MATERIAL)
    cfg = tmp_path / "resources.cfg"
    cfg.write_text("[Programs]\nFileSystem=progs\n[Materials]\nFileSystem=mats\n")
    libs = load_config(ResourceConfig.parse(cfg))
    assert list(libs) == ["Programs", "Materials"]
    assert libs["Materials"].errors == [] and "M" in libs["Materials"].materials
    alone = load_group(ResourceConfig.parse(cfg).groups["Materials"])
    assert len(alone.errors) == 2          # VP and FP are in another group


def test_unchanged_files_come_from_the_cache(make_group, compiles):
    group = make_group({"z.program": PROGRAM, "a.material": MATERIAL + "material Bad { oops }\n"})
    first = load_group(group)
    assert sorted(compiles) == ["a.material", "z.program"]
    compiles.clear()
    second = load_group(group)
    assert compiles == []                            # nothing recompiled
    assert [d.format() for d in second.diagnostics] == [d.format() for d in first.diagnostics]
    assert second.errors and second.errors[0].message.startswith("unknown keyword 'oops'")
    assert second.materials == first.materials


def test_a_changed_file_and_its_importers_are_recompiled(make_group, compiles):
    group = make_group({"base.material": "abstract material B { technique { pass { lighting off } } }\n",
                        "user.material": "import B from base.material\nmaterial U : B {}\n",
                        "other.material": "material O {}\n"})
    load_group(group)
    compiles.clear()
    path = group.locations[0].path / "base.material"
    path.write_text("abstract material B { technique { pass { lighting on } } }\n")
    group.rescan()
    lib = load_group(group)
    assert sorted(compiles) == ["base.material", "user.material"]
    assert lib.materials["U"].techniques[0].passes[0].lighting is True


def test_an_import_appearing_later_invalidates_the_entry(make_group, compiles):
    group = make_group({"user.material": "import B from base.material\nmaterial U : B {}\n"})
    assert load_group(group).errors
    (group.locations[0].path / "base.material").write_text("abstract material B {}\n")
    group.rescan()
    compiles.clear()
    lib = load_group(group)
    assert "user.material" in compiles and lib.errors == []


def test_cache_false_bypasses_the_cache(make_group, compiles, script_cache):
    group = make_group({"a.material": "material A {}\n"})
    load_group(group, cache=False)
    load_group(group, cache=False)
    assert compiles == ["a.material", "a.material"]
    assert not list((script_cache).glob("scripts-*/**/*.pickle"))


def test_cache_location_and_corrupt_entries(make_group, compiles, script_cache, monkeypatch):
    assert cache_dir() == script_cache
    group = make_group({"a.material": "material A {}\n"})
    load_group(group)
    entries = list(script_cache.glob("scripts-*/*/*.pickle"))
    assert len(entries) == 1
    entries[0].write_bytes(b"not a pickle")
    compiles.clear()
    lib = load_group(group)
    assert compiles == ["a.material"] and "A" in lib.materials
    pickle.loads(entries[0].read_bytes())              # rewritten, readable again
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", "off")
    assert cache_dir() is None and not ScriptCache().enabled


def test_xdg_cache_home(monkeypatch, tmp_path):
    monkeypatch.delenv("COMPOSITOR_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache_dir() == tmp_path / "ogre-compositor"


def test_non_utf8_script_is_read_with_a_warning(make_group):
    group = make_group({"a.material": b"// caf\xe9\nmaterial A { technique { } }\n"})
    lib = load_group(group)
    (w,) = lib.warnings
    assert (w.line, w.column) == (1, 7) and "not valid UTF-8 (byte 0xe9)" in w.message
    assert "A" in lib.materials


def test_compile_text_defaults():
    lib = compile_text("material A {}\n")
    assert lib.group == "General" and lib.files == ["<string>"]
    assert lib.materials["A"].loc.file == "<string>" and lib.materials["A"].origin == "<string>"
