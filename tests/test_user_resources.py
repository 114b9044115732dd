"""A user's own resources.cfg and folders next to the package's scripts (issue 9):
``$COMPOSITOR_DATA`` in location paths, ``--location`` on check and dump."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from compositor.cli import main
from compositor.resource_groups import ResourceConfig, data_root, expand_location

CHAIN = """chain My/Depth
{
    compositor SSAO/GBuffer
    compositor SSAO/ShowDepth
}
"""


def test_expand_location(monkeypatch):
    root = str(data_root())
    assert expand_location("$COMPOSITOR_DATA/materials") == f"{root}/materials"
    assert expand_location("${COMPOSITOR_DATA}/shaders/**") == f"{root}/shaders/**"
    monkeypatch.setenv("MY_MEDIA", "/srv/media")
    assert expand_location("$MY_MEDIA/textures") == "/srv/media/textures"
    assert expand_location("plain/relative") == "plain/relative"


def _chains(out: str) -> int:
    return int(re.search(r"(\d+) chains", out).group(1))


def _project_chains(capsys) -> int:
    assert main(["check", "--no-excerpt"]) == 0
    return _chains(capsys.readouterr().out)


def _user_cfg(tmp_path: Path) -> Path:
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "my.chain").write_text(CHAIN, encoding="utf-8")
    cfg = tmp_path / "elsewhere" / "resources.cfg"
    cfg.parent.mkdir()
    cfg.write_text("[General]\n"
                   "FileSystem=$COMPOSITOR_DATA/materials/**\n"
                   "FileSystem=${COMPOSITOR_DATA}/shaders/**\n"
                   "FileSystem=$COMPOSITOR_DATA/media/textures\n"
                   f"FileSystem={mine}\n", encoding="utf-8")
    return cfg


def test_a_user_cfg_includes_the_package_scripts(tmp_path, capsys):
    cfg = _user_cfg(tmp_path)
    project = _project_chains(capsys)
    group = ResourceConfig.parse(cfg).groups["General"]
    assert group.locations[0].path == (data_root() / "materials").resolve()
    assert main(["check", "--resources", str(cfg), "--no-excerpt"]) == 0
    out = capsys.readouterr().out
    assert "0 errors" in out and _chains(out) == project + 1
    # the user's chain through the user's cfg renders what the project's own does
    mine, ours = tmp_path / "mine.npy", tmp_path / "ours.npy"
    assert main(["render", "--resources", str(cfg), "--chain", "My/Depth", "--sample",
                 "cornell", "--size", "32x24", "-o", str(mine)]) == 0
    assert main(["render", "--chain", "SSAO/GBuffer,SSAO/ShowDepth", "--sample", "cornell",
                 "--size", "32x24", "-o", str(ours)]) == 0
    img = np.load(mine)
    assert img[..., 0].max() > 0
    np.testing.assert_array_equal(img, np.load(ours))


def test_check_and_dump_take_location(tmp_path, capsys):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "my.chain").write_text(CHAIN, encoding="utf-8")
    project = _project_chains(capsys)
    assert main(["check", "--location", str(mine), "--no-excerpt"]) == 0
    assert _chains(capsys.readouterr().out) == project + 1
    (mine / "broken.compositor").write_text("compositor Bad\n{\n    techniqe\n}\n",
                                            encoding="utf-8")
    assert main(["check", "--location", str(mine), "--no-excerpt"]) == 1
    err = [line for line in capsys.readouterr().out.splitlines() if ": error:" in line]
    assert err and err[0].startswith(f"{mine / 'broken.compositor'}:3:")
    assert main(["dump", "--location", str(mine), "--json"]) == 0
    assert '"My/Depth"' in capsys.readouterr().out


def test_location_that_does_not_exist(tmp_path, capsys):
    assert main(["check", "--location", str(tmp_path / "nope")]) == 2
    assert "--location" in capsys.readouterr().err
