"""Scripts reach only their own group: links that leave a location are not
followed (and what they point to is never printed), files named by a
definition are found in that definition's group only (OGRE 1.12's strict
ResourceGroupManager), and a file is not a location."""
from __future__ import annotations

from pathlib import Path

import pytest

from compositor.errors import ResourceNotFound
from compositor.frontend.catalog import Catalog
from compositor.resource_groups import ResourceConfig
from compositor.library.load import load_config

GOOD = "material Good { technique { pass { ambient 1 0 0 } } }\n"


@pytest.fixture
def secret(tmp_path) -> Path:
    """A file outside every location, with content that must never be echoed."""
    f = tmp_path / "outside" / "passwd"
    f.parent.mkdir()
    f.write_text("root:x:0:0:root:/root:/bin/bash\n")
    return f


def _loc(tmp_path: Path) -> Path:
    d = tmp_path / "loc"
    d.mkdir()
    (d / "good.material").write_text(GOOD)
    return d


def test_a_file_link_leaving_the_location_is_not_followed(hostile, tmp_path, secret):
    d = _loc(tmp_path)
    (d / "p.material").symlink_to(secret)
    for target in (d, d / "p.material"):
        out = hostile("check", target)
        out.assert_clean_error("p.material: error: 'p.material' is left out of group "
                               "'General': a symbolic link to a path outside the location is "
                               "not followed")
        assert "root:" not in out.output


def test_a_folder_link_leaving_the_location_is_not_followed(hostile, tmp_path, secret):
    d = _loc(tmp_path)
    (secret.parent / "s.material").write_text("material Leaked { technique { pass { x } } }\n")
    (d / "sub").symlink_to(secret.parent)
    out = hostile("check", d)
    out.assert_clean_error("'sub' is left out of group 'General': a symbolic link to a path "
                           "outside the location is not followed")
    assert "Leaked" not in out.output and "1 materials" in out.stdout


def test_links_inside_the_location_are_followed_alike(hostile, tmp_path):
    d = _loc(tmp_path)
    (d / "real").mkdir()
    (d / "real" / "inner.material").write_text(GOOD.replace("Good", "Inner"))
    (d / "alias").symlink_to(d / "real")                   # a folder link, inside
    (d / "real" / "inner.glsl").write_text("void main() {}\n")
    (d / "other.glsl").symlink_to(d / "real" / "inner.glsl")  # a file link, inside
    (d / "real" / "loop").symlink_to(d)                    # a link back up: listed once
    cfg = ResourceConfig.from_paths([d])
    names = sorted(f.member for f in cfg.groups["General"].files())
    # the folder is listed once, under the first name the walk meets
    assert names == ["alias/inner.glsl", "alias/inner.material", "good.material", "other.glsl"]
    assert cfg.groups["General"].find("other.glsl").read_bytes() == b"void main() {}\n"
    out = hostile("check", d, seconds=30)
    out.assert_ok()


def _two_groups(tmp_path: Path) -> ResourceConfig:
    (tmp_path / "gen").mkdir()
    (tmp_path / "sec").mkdir()
    (tmp_path / "gen" / "p.program").write_text(
        "fragment_program FP glsl { source secret.glsl }\n")
    (tmp_path / "sec" / "secret.glsl").write_text("void main() {}\n")
    cfg = tmp_path / "resources.cfg"
    cfg.write_text("[General]\nFileSystem=gen\n[Secret]\nFileSystem=sec\n"
                   "[Autodetect]\nFileSystem=gen\n")
    return ResourceConfig.parse(cfg)


def test_a_program_source_is_found_in_its_own_group_only(tmp_path):
    cfg = _two_groups(tmp_path)
    cat = Catalog(load_config(cfg), cfg.groups)
    with pytest.raises(ResourceNotFound, match="'secret.glsl' not found in resource group "
                                               "'General'; searched: .*gen$"):
        cat.find_file("secret.glsl", cat.group_of_program("FP"), what="program source")
    assert not cat.has_file("secret.glsl", "General")
    assert cat.find_file("secret.glsl", "Secret").path == tmp_path / "sec" / "secret.glsl"
    # OGRE's Autodetect group is the one that searches every group
    assert cat.find_file("secret.glsl", "Autodetect").path == tmp_path / "sec" / "secret.glsl"
