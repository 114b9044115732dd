"""What a first-time user hit on the command line (issue 9), one test each.

Each test runs the real CLI (in process through ``compositor.cli.main``, or
in a child process where the behaviour is about the process: a closed pipe,
a missing extra) and asserts on what the user sees.
"""
from __future__ import annotations

import json
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest

from compositor.cli import COMMANDS, build_parser, join_number_lists, main

ROOT = Path(__file__).resolve().parents[1]


def _run(argv: list[str], capsys) -> tuple[int, str, str]:
    rc = main(argv)
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def _child(code: str, *argv: str) -> subprocess.CompletedProcess:
    env_path = str(ROOT)
    return subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True,
                          cwd=ROOT, timeout=120,
                          env={**__import__("os").environ, "PYTHONPATH": env_path})


def test_version(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"compositor {metadata.version('ogre-compositor')}"


def test_every_command_takes_quiet():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name in COMMANDS:
        assert "-q, --quiet" in sub.choices[name].format_help(), name


def test_render_quiet_prints_nothing(tmp_path, capsys):
    out = tmp_path / "q.png"
    rc, stdout, stderr = _run(["render", "--technique", "Crytek", "--filter", "NoFilter",
                               "--size", "32x24", "-o", str(out), "-q"], capsys)
    assert rc == 0 and out.is_file()
    assert stdout == "" and stderr == ""


def test_reference_quiet_and_radius_default(tmp_path, capsys):
    # Without --radius the bake uses evaluate's default (the sample's world length, 2).
    npy = tmp_path / "ref.npy"
    rc, stdout, stderr = _run(["reference", "--size", "16x12", "--rays", "4", "-o", str(npy)],
                              capsys)
    assert rc == 0, stderr
    assert "radius 2," in stdout and npy.is_file()
    rc, stdout, stderr = _run(["reference", "--size", "16x12", "--rays", "4", "-o", str(npy),
                               "--quiet"], capsys)
    assert rc == 0 and stdout == "" and stderr == ""


@pytest.mark.parametrize("argv, joined", [
    (["--camera", "-3,7,0.5,1,0,0,50,0.1,100"], ["--camera=-3,7,0.5,1,0,0,50,0.1,100"]),
    (["--camera", "-.5,1e-3,-2E+2,0,0,0"], ["--camera=-.5,1e-3,-2E+2,0,0,0"]),
    # a lone negative number argparse already takes as a value; names stay options
    (["--radius", "-1"], ["--radius", "-1"]),
    (["--frames", "3", "-q"], ["--frames", "3", "-q"]),
    (["-o", "-x,y"], ["-o", "-x,y"]),
])
def test_join_number_lists(argv, joined):
    assert join_number_lists(argv) == joined


def test_camera_with_a_negative_coordinate(tmp_path, capsys):
    out = tmp_path / "neg.npy"
    rc, _, stderr = _run(["render", "--chain", "SSAO/GBuffer,SSAO/ShowDepth", "--size",
                          "32x24", "--camera", "-3,7,0.5,0,1,0,50,0.1,100", "-o", str(out)],
                         capsys)
    assert rc == 0, stderr
    assert np.load(out).shape == (24, 32, 4)


def test_closed_pipe_is_quiet():
    # The reader is gone before the first write (``| head`` that has read enough).
    proc = subprocess.Popen([sys.executable, "-m", "compositor", "dump", "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT,
                            env={**__import__("os").environ, "PYTHONPATH": str(ROOT)})
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 141
    assert err == ""


def test_sheet_progress_only_on_a_terminal(tmp_path, capsys):
    argv = ["sheet", "--techniques", "Crytek", "--filters", "NoFilter", "--size", "32x24",
            "-o", str(tmp_path / "s.png")]
    rc, stdout, stderr = _run(argv, capsys)          # capsys: stderr is not a terminal
    assert rc == 0 and stderr == "" and "wrote" in stdout
    rc, _, stderr = _run(argv + ["--progress"], capsys)
    assert rc == 0 and "Crytek" in stderr


def test_evaluate_tunes_with_the_filter_asked_for(tmp_path, capsys):
    rc, _, stderr = _run(["evaluate", "--techniques", "Crytek", "--filters", "NoFilter",
                          "--tune", "HorizonBased", "--tune-renders", "2", "--size", "24x18",
                          "--rays", "4", "--frames", "1", "-o", str(tmp_path / "r")], capsys)
    assert rc == 0, stderr
    data = json.loads((tmp_path / "r" / "report.json").read_text())
    tuned = [r for r in data["records"] if r["technique"] == "HorizonBased (tuned)"]
    assert [r["filter"] for r in tuned] == ["NoFilter"]


def test_scenes_takes_a_mesh_file(capsys):
    rc, stdout, stderr = _run(["scenes", str(ROOT / "media" / "meshes" / "cornell.glb")],
                              capsys)
    assert rc == 0, stderr
    assert "triangles" in stdout and "cornell.glb" in stdout


def test_misspelt_chain_suggests_the_chain(capsys):
    rc, _, stderr = _run(["graph", "SSAO/HemisphereMC/CrossBilatralFilter"], capsys)
    assert rc == 1
    assert "did you mean 'SSAO/HemisphereMC/CrossBilateralFilter'?" in stderr


# A child process in which the optional extras' modules cannot be imported, as
# in a core-only install (``pip install ogre-compositor``).
_WITHOUT = """
import sys
blocked = set(sys.argv[1].split(","))
class Blocker:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in blocked:
            raise ModuleNotFoundError(f"No module named '{name}'", name=name)
        return None
sys.meta_path.insert(0, Blocker())
from compositor.cli import main
sys.exit(main(sys.argv[2:]))
"""

EVAL = "embreex,skimage,flip_evaluator,matplotlib"
VIEWER = "glfw,imgui_bundle"


def test_help_and_core_commands_without_the_extras(tmp_path):
    blocked = f"{EVAL},{VIEWER}"
    r = _child(_WITHOUT, blocked, "--help")
    assert r.returncode == 0 and "evaluate" in r.stdout, r.stderr
    r = _child(_WITHOUT, blocked, "check", "--no-excerpt")
    assert r.returncode == 0 and "0 errors" in r.stdout, r.stderr
    out = tmp_path / "core.png"
    r = _child(_WITHOUT, blocked, "render", "--technique", "HemisphereMC", "--filter",
               "CrossBilateralFilter", "--size", "32x24", "-o", str(out))
    assert r.returncode == 0 and out.is_file(), r.stderr


@pytest.mark.parametrize("argv, line", [
    (["evaluate", "-o", "r"],
     "compositor evaluate needs the 'eval' extra: pip install 'ogre-compositor[eval]'"),
    (["reference", "-o", "r.npy"],
     "compositor reference needs the 'eval' extra: pip install 'ogre-compositor[eval]'"),
    (["stability", "--quick"],
     "compositor stability needs the 'eval' extra: pip install 'ogre-compositor[eval]'"),
    (["sheet", "--reference", "-o", "s.png"],
     "compositor sheet --reference needs the 'eval' extra: pip install 'ogre-compositor[eval]'"),
    (["view", "--frames", "1"],
     "compositor view needs the 'viewer' extra: pip install 'ogre-compositor[viewer]'"),
])
def test_a_missing_extra_is_one_line(argv, line, tmp_path):
    r = _child(_WITHOUT, f"{EVAL},{VIEWER}", *argv)
    assert r.returncode == 1
    assert r.stderr == line + "\n"


def test_a_module_missing_deeper_down_names_its_extra(monkeypatch, capsys):
    # A module of an extra imported only on some path of a command, where the
    # command's up-front check did not look.
    import compositor.commands.graph as graph_cmd

    def needs_skimage(args):
        raise ModuleNotFoundError("No module named 'skimage'", name="skimage.metrics")

    def needs_nothing_we_know(args):
        raise ModuleNotFoundError("No module named 'nosuch'", name="nosuch")

    real_register = graph_cmd.register

    def register(sub, func):
        real_register(sub)
        sub.choices["graph"].set_defaults(func=func)

    monkeypatch.setattr(graph_cmd, "register", lambda sub: register(sub, needs_skimage))
    rc, _, stderr = _run(["graph", "SSAO/GBuffer"], capsys)
    assert rc == 1
    assert stderr == ("compositor graph needs the 'eval' extra: "
                      "pip install 'ogre-compositor[eval]'\n")
    # A module no extra provides is a bug or a broken install: the traceback stays.
    monkeypatch.setattr(graph_cmd, "register", lambda sub: register(sub, needs_nothing_we_know))
    with pytest.raises(ModuleNotFoundError):
        main(["graph", "SSAO/GBuffer"])
