"""resources.cfg groups, flat lookup, duplicates, load order, samples.cfg."""
from __future__ import annotations

import zipfile

import pytest

from compositor.errors import ResourceNotFound, ScriptError, UsageError
from compositor.resource_groups import (ResourceConfig, data_root, default_resources_cfg,
                                        default_samples_cfg, parse_samples_cfg)


@pytest.fixture
def tree(tmp_path):
    (tmp_path / "scripts" / "sub").mkdir(parents=True)
    (tmp_path / "shaders").mkdir()
    (tmp_path / "scripts" / "a.material").write_text("material A {}\n")
    (tmp_path / "scripts" / "sub" / "b.program").write_text("")
    (tmp_path / "scripts" / "c.compositor").write_text("")
    (tmp_path / "shaders" / "q.glsl").write_text("void main() {}\n")
    with zipfile.ZipFile(tmp_path / "pack.zip", "w") as z:
        z.writestr("inside/z.chain", "chain Z { }\n")
        z.writestr("q.glsl", "duplicate\n")
    cfg = tmp_path / "resources.cfg"
    cfg.write_text("# comment\nFileSystem=shaders\n[Scripts]\nFileSystem=scripts/**\n"
                   "Zip=pack.zip\n; another comment\n[Flat]\nFileSystem=scripts\n")
    return tmp_path


def test_groups_locations_and_flat_names(tree):
    cfg = ResourceConfig.parse(tree / "resources.cfg")
    assert list(cfg.groups) == ["General", "Scripts", "Flat"]
    scripts = cfg.groups["Scripts"]
    assert [loc.kind for loc in scripts.locations] == ["FileSystem", "Zip"]
    assert scripts.locations[0].recursive and scripts.locations[0].loc.line == 4
    assert scripts.find("b.program").member == "sub/b.program"        # recursive
    assert scripts.find("some/dir/b.program").name == "b.program"     # path part ignored
    assert scripts.find("z.chain").read_text() == "chain Z { }\n"     # zip member
    assert scripts.find("z.chain").display.endswith("pack.zip!inside/z.chain")
    flat = cfg.groups["Flat"]
    assert not flat.exists("b.program")                               # not recursive
    assert cfg.groups["General"].find("q.glsl").path == tree / "shaders" / "q.glsl"


def test_load_order_by_extension(tree):
    scripts = ResourceConfig.parse(tree / "resources.cfg").groups["Scripts"]
    assert [f.name for f in scripts.script_files()] == ["b.program", "a.material",
                                                        "c.compositor", "z.chain"]


def test_missing_resource_lists_where_it_looked(tree):
    g = ResourceConfig.parse(tree / "resources.cfg").groups["Scripts"]
    with pytest.raises(ResourceNotFound) as exc:
        g.find("nope.png")
    msg = str(exc.value)
    assert "resource 'nope.png' not found in resource group 'Scripts'; searched: " in msg
    assert str(tree / "scripts") in msg and str(tree / "pack.zip") in msg


def test_duplicates_in_a_group_are_warned_and_the_first_kept(tree):
    cfg = ResourceConfig.from_paths([tree / "shaders", tree / "pack.zip"])
    g = cfg.groups["General"]
    assert g.find("q.glsl").read_text() == "void main() {}\n"
    (w,) = g.diagnostics
    assert w.severity == "warning" and "duplicate resource 'q.glsl'" in w.message


def test_documentation_and_hidden_files_are_not_resources(tmp_path):
    for sub in ("textures", "meshes"):
        (tmp_path / sub).mkdir()
        (tmp_path / sub / "README.md").write_text("# docs\n")
        (tmp_path / sub / ".swp").write_text("")
    (tmp_path / "textures" / "noise.png").write_bytes(b"png")
    g = ResourceConfig.from_paths([tmp_path / "textures", tmp_path / "meshes"]).groups["General"]
    assert [f.name for f in g.files()] == ["noise.png"]
    assert g.diagnostics == []        # two README.md files are no duplicate


def test_config_errors(tmp_path):
    bad = tmp_path / "bad.cfg"
    bad.write_text("[General]\nFolder=x\n")
    with pytest.raises(ScriptError) as exc:
        ResourceConfig.parse(bad)
    assert exc.value.line == 2 and "unknown location type 'Folder'" in exc.value.message
    with pytest.raises(UsageError):
        ResourceConfig.parse(tmp_path / "missing.cfg")


def test_samples_cfg(tmp_path):
    p = tmp_path / "samples.cfg"
    p.write_text("# samples\nSampleFolder=.\nSamplePlugin=Sample_SSAO\n")
    entries = parse_samples_cfg(p)
    assert [(e.key, e.value, e.loc.line) for e in entries] == [
        ("SampleFolder", ".", 2), ("SamplePlugin", "Sample_SSAO", 3)]


def test_the_project_s_default_configuration():
    assert default_resources_cfg() == data_root() / "resources.cfg"
    assert default_resources_cfg().is_file() and default_samples_cfg().is_file()
    cfg = ResourceConfig.parse(default_resources_cfg())
    assert "General" in cfg.groups
