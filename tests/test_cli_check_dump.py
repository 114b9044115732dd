"""``compositor check`` and ``compositor dump``, and a non-editable install."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from compositor.cli import COMMANDS, main

ROOT = Path(__file__).resolve().parents[1]
from shared_paths import SHARED  # noqa: E402  (../shared beside the checkout)

CORPUS = SHARED / "ogre-scripts"


@pytest.fixture
def scripts(tmp_path):
    d = tmp_path / "scripts"
    d.mkdir()
    (d / "good.material").write_text("material Good { technique { pass { } } }\n")
    (d / "bad.material").write_text("material Bad\n{\n    technique { pass { depth_chek off } }\n}\n")
    return d


def test_every_command_module_is_registered_and_has_help(capsys):
    modules = sorted(p.stem for p in (ROOT / "compositor" / "commands").glob("*.py")
                     if not p.stem.startswith("_"))
    assert sorted(COMMANDS) == modules
    for name in COMMANDS:
        with pytest.raises(SystemExit) as exc:
            main([name, "--help"])
        assert exc.value.code == 0
        assert f"usage: compositor {name}" in capsys.readouterr().out


def test_check_reports_errors_with_locations_and_fails(scripts, capsys):
    assert main(["check", str(scripts)]) == 1
    out = capsys.readouterr().out.splitlines()
    assert out[0] == (f"{scripts / 'bad.material'}:3:24: error: unknown keyword 'depth_chek' in "
                      f"pass; did you mean 'depth_check'?")
    assert out[1].strip() == "technique { pass { depth_chek off } }"
    assert out[2].strip() == "^"
    assert out[-1] == ("checked 2 scripts in 1 resource group: 2 materials, 0 compositors, "
                       "0 programs, 0 chains; 1 error, 0 warnings")


def test_check_named_files_reports_only_those(scripts, capsys):
    assert main(["check", str(scripts / "good.material"), "--no-excerpt"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == ["checked 1 script in 1 resource group: 2 materials, 0 compositors, "
                   "0 programs, 0 chains; 0 errors, 0 warnings"]


def test_check_without_paths_uses_the_default_resources_cfg(tmp_path, monkeypatch, capsys):
    """An empty scripts folder is fine: 0 scripts, exit status 0."""
    import argparse

    from compositor.commands import _scripts
    from compositor.resource_groups import default_resources_cfg
    args = argparse.Namespace(paths=[], resources=None, no_cache=False)
    assert _scripts.resource_config(args).path == default_resources_cfg()
    (tmp_path / "materials").mkdir()
    cfg = tmp_path / "resources.cfg"
    cfg.write_text("[General]\nFileSystem=materials/**\n")
    monkeypatch.setattr(_scripts, "default_resources_cfg", lambda: cfg)
    assert main(["check"]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "checked 0 scripts in 1 resource group: 0 materials, 0 compositors, 0 programs, "
        "0 chains; 0 errors, 0 warnings"]


def test_check_usage_errors(scripts, capsys):
    assert main(["check", str(scripts / "nope")]) == 2
    assert "no such file or folder" in capsys.readouterr().err
    assert main(["check", str(scripts), "--resources", "x.cfg"]) == 2


@pytest.mark.skipif(not CORPUS.is_dir(), reason="../shared/ogre-scripts is absent")
def test_check_corpus(capsys):
    # the corpus has OGRE's scripts without their shaders and images
    assert main(["check", str(CORPUS), "-q", "--no-excerpt", "--no-file-check"]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert len([ln for ln in lines if ": error: " in ln]) == 7
    assert lines[-1].startswith("checked 76 scripts in 1 resource group: 246 materials, "
                                "35 compositors")
    assert main(["check", str(CORPUS), "-q", "--no-excerpt", "--max-per-file", "0",
                 "--max-total", "0"]) == 1
    lines = capsys.readouterr().out.splitlines()
    missing = [ln for ln in lines if "program source '" in ln or ": error: texture '" in ln
               or ": error: cube map face '" in ln]
    assert len([ln for ln in lines if ": error: " in ln]) == 7 + len(missing) > 7


def test_dump_json(scripts, capsys):
    assert main(["dump", str(scripts), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert sorted(m["name"] for m in data["materials"]) == ["Bad", "Good"]
    assert data["materials"][0]["techniques"][0]["passes"][0]["depth_check"] is True
    assert data["diagnostics"][0]["line"] == 3 and data["diagnostics"][0]["severity"] == "error"


def test_dump_outline_and_output_file(scripts, tmp_path, capsys):
    out = tmp_path / "dump.json"
    assert main(["dump", str(scripts), "--json", "-o", str(out)]) == 0
    assert json.loads(out.read_text())["materials"]
    assert main(["dump", str(scripts)]) == 0
    assert "material Good: 1 technique(s), 1 pass(es)" in capsys.readouterr().out


@pytest.mark.slow
def test_non_editable_install_finds_its_packaged_resources(tmp_path):
    """A wheel carries resources.cfg and the media inside the package; a
    ``compositor check`` run from elsewhere uses the packaged configuration."""
    target = tmp_path / "site"
    pip = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                          "--no-build-isolation", "--no-index", "--target", str(target),
                          str(ROOT)], capture_output=True, text=True, timeout=300)
    assert pip.returncode == 0, pip.stderr[-2000:]
    data = target / "compositor" / "_data"
    assert (data / "resources.cfg").is_file() and (data / "materials").is_dir()
    assert (target / "compositor" / "py.typed").is_file()       # type checkers read hints
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(target)
    env["COMPOSITOR_CACHE_DIR"] = str(tmp_path / "cache")
    probe = ("import compositor.resource_groups as r, sys; print(r.default_resources_cfg()); "
             "from compositor.cli import main; sys.exit(main(['check']))")
    run = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=120)
    first, *rest = run.stdout.splitlines()
    assert Path(first) == data / "resources.cfg", run.stdout + run.stderr
    assert run.returncode == 0, run.stdout + run.stderr
    assert rest[-1].startswith("checked ") and "0 errors" in rest[-1]
    # A user's resources.cfg elsewhere reaches the installed scripts through
    # $COMPOSITOR_DATA, wherever pip put them.
    cfg = tmp_path / "mine" / "resources.cfg"
    cfg.parent.mkdir()
    cfg.write_text("[General]\nFileSystem=$COMPOSITOR_DATA/materials/**\n"
                   "FileSystem=$COMPOSITOR_DATA/shaders/**\n"
                   "FileSystem=$COMPOSITOR_DATA/media/textures\n", encoding="utf-8")
    probe = ("import sys; from compositor.cli import main; "
             f"sys.exit(main(['check', '--resources', {str(cfg)!r}]))")
    run = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    assert run.stdout.splitlines()[-1] == rest[-1]     # the same scripts, the same counts
