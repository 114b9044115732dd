"""Scene sets (evaluate --scenes): TOML, JSON and samples.cfg, and located mistakes."""
from __future__ import annotations

import json

import pytest

from compositor.cli import main
from compositor.errors import ScriptError
from compositor.eval.radius import RadiusSpec
from compositor.eval.scene_set import load_scene_set
from compositor.resource_groups import default_samples_cfg

DEFAULT = RadiusSpec.world(2.0)


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


@pytest.fixture
def room_glb(tmp_path):
    """A room with a block as a GLB file, in a folder beside the scene set."""
    import trimesh

    from compositor.eval.shapes import box

    parts = [box("room", (-5, 0, -5), (5, 10, 5), inward=True),
             box("block", (-1, 0, -3), (1, 2, -1))]
    scene = trimesh.Scene()
    for m in parts:
        scene.add_geometry(trimesh.Trimesh(m.vertices, m.faces, vertex_normals=m.normals,
                                           process=False), node_name=m.name)
    (tmp_path / "meshes").mkdir()
    path = tmp_path / "meshes" / "room.glb"
    scene.export(path)
    return path


def test_toml_cases_radii_cameras_and_names(tmp_path, room_glb):
    mesh = "meshes/room.glb"                  # relative to the scene set's folder
    path = _write(tmp_path, "s.toml", f"""
[[scene]]
sample = "cornell"
radii = [1, 2.5]

[[scene]]
name = "room-near"
mesh = "{mesh}"
camera = [0, 1, 3, 0, 1, 0, 50, 0.05, 50]
screen_radius = 0.05

[[scene]]
sample = "nave"
""")
    cases = load_scene_set(path, DEFAULT)
    assert [(c.name, c.radius) for c in cases] == [
        ("cornell", RadiusSpec.world(1.0)), ("cornell", RadiusSpec.world(2.5)),
        ("room-near", RadiusSpec.screen(0.05)), ("nave", DEFAULT)]
    assert cases[0].scene is cases[1].scene            # one scene, two radii
    assert cases[2].scene.name == "room-near"
    assert cases[2].scene.camera.position == (0.0, 1.0, 3.0)
    assert cases[2].scene.camera.fovy == 50.0
    assert cases[2].loc.line == 6                  # its [[scene]] line


def test_json_list_or_object_and_samples_cfg(tmp_path):
    a = _write(tmp_path, "a.json", json.dumps([{"sample": "cornell", "radius": 1.5}]))
    b = _write(tmp_path, "b.json", json.dumps({"scenes": [{"sample": "nave"},
                                                          {"sample": "cornell"}]}))
    assert [(c.name, c.radius.value) for c in load_scene_set(a, DEFAULT)] == [("cornell", 1.5)]
    assert [c.name for c in load_scene_set(b, DEFAULT)] == ["nave", "cornell"]
    every = load_scene_set(default_samples_cfg(), RadiusSpec.screen(0.06))
    from compositor.scene.presets import sample_names

    # every scene samples.cfg lists, in its order (the cathedral since issue 14)
    assert [c.name for c in every] == sample_names() == ["cornell", "nave", "cathedral"]
    assert all(c.radius == RadiusSpec.screen(0.06) for c in every)


@pytest.mark.parametrize("name,text,where,message", [
    ("a.toml", '[[scene]]\nsample = "cornell"\nradus = 2\n', (3, 1), "did you mean 'radius'"),
    ("b.toml", '[[scene]]\nsample = "cornell"\n\n[[scene]]\nsample = "nave"\n'
               'mesh = "x.glb"\n', (6, 1), "exactly one of 'sample' and 'mesh'"),
    ("c.toml", '[[scene]]\nsample = "cornell"\n  radii = [1, -2]\n', (3, 3),
     "finite numbers > 0"),
    ("d.toml", '[[scene]]\nsample = "cornell"\nradius = 1\nscreen_radius = 0.1\n', (4, 1),
     "one of radius"),
    ("e.toml", '[[scene]]\nsample = "cornell"\nradius = \n', (3, 10), "not TOML"),
    ("f.toml", '[[scene]]\nsample = "cornell"\n[[scene]]\nsample = "cornell"\n', (3, 1),
     "already in the set (line 1)"),
    ("g.toml", '[[scene]]\nmesh = "missing.glb"\n', (2, 1), "missing.glb"),
    ("h.toml", '[[scene]]\nsample = "atrium"\n', (2, 1), "atrium"),
    ("i.toml", '[[scene]]\nsample = "cornell"\ncamera = "0,1"\n', (3, 1), "camera"),
    ("j.json", '[{"sample": "cornell"},\n {"sample": "nave", "radii": 3}]', (2, 21),
     "non-empty list"),
    ("k.json", '[{"sample": "cornell",}]', (1, 23), "not JSON"),
    ("l.toml", 'title = "x"\n', (1, 1), "unknown top-level key"),
    ("m.json", '{"title": 1, "scenes": [{"sample": "cornell"}]}', (1, 1), "unknown top-level"),
])
def test_mistakes_are_located(tmp_path, name, text, where, message):
    path = _write(tmp_path, name, text)
    with pytest.raises(ScriptError) as info:
        load_scene_set(path, DEFAULT)
    err = info.value
    assert (err.loc.file, err.loc.line, err.loc.column) == (str(path), *where), str(err)
    assert message in str(err)
    assert str(err).startswith(f"{path}:{where[0]}:{where[1]}: error: ")


def test_evaluate_scenes_is_exclusive_with_sample_and_reports_one_line(tmp_path, capsys):
    path = _write(tmp_path, "s.toml", '[[scene]]\nsample = "cornell"\n')
    assert main(["evaluate", "--scenes", str(path), "--sample", "nave",
                 "-o", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err.strip()
    assert "leave out --sample" in err and "\n" not in err
    bad = _write(tmp_path, "bad.toml", '[[scene]]\nsampel = "cornell"\n')
    assert main(["evaluate", "--scenes", str(bad), "-o", str(tmp_path / "r")]) != 0
    err = capsys.readouterr().err
    assert f"{bad}:2:1: error: unknown key 'sampel'" in err and "Traceback" not in err


def test_set_report_per_scene_and_aggregate(tmp_path, capsys):
    path = _write(tmp_path, "s.toml", '[[scene]]\nsample = "cornell"\nradii = [1, 2]\n')
    out = tmp_path / "r"
    assert main(["evaluate", "--scenes", str(path), "--techniques", "Crytek,HemisphereMC",
                 "--filters", "NoFilter", "--size", "40x30", "--rays", "8", "--frames", "1",
                 "--no-progress", "-o", str(out)]) == 0
    capsys.readouterr()
    data = json.loads((out / "report.json").read_text())
    recs, aggs = data["records"], data["aggregate"]
    assert len(recs) == 4 and len(aggs) == 2
    for a in aggs:
        mine = [r for r in recs if r["technique"] == a["technique"]]
        assert a["cases"] == 2
        assert a["psnr"] == pytest.approx(sum(r["psnr"] for r in mine) / 2)
        assert a["gpu_ms"] == pytest.approx(sum(r["gpu_ms"] for r in mine) / 2)
        worst = min(mine, key=lambda r: r["psnr"])
        assert a["worst_psnr"] == worst["psnr"]
        assert a["worst_case"] == f"cornell (r={worst['radius']:g})"
    assert [s["radius"] for s in data["settings"]["scenes"]] == [1.0, 2.0]
    assert all(s["timed_on"] == "in-process" for s in data["settings"]["scenes"])
    md = (out / "report.md").read_text()
    assert "## Aggregate over the scenes" in md and md.count("## cornell, 40x30") == 2
    assert "timed in this one process" in md
    for f in ("pareto.png", "sheet.png", "sheet-1-cornell.png", "sheet-2-cornell.png"):
        assert (out / f).stat().st_size > 1000


def test_core_install_runs_without_dask_and_says_which_extra_to_install(tmp_path):
    """Dask is an optional extra: with it unimportable, evaluate and reference run in
    this process as before, and --scheduler is one line naming the extra."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    code = ("import sys; sys.modules['distributed'] = None; sys.modules['dask'] = None\n"
            "from compositor.cli import main\n"
            "rc = main(['reference', '--size', '16x12', '--radius', '2', '--rays', '4',\n"
            "           '--no-cache', '-o', sys.argv[1] + '/a.npy'])\n"
            "assert rc == 0, rc\n"
            "rc = main(['reference', '--size', '16x12', '--radius', '2', '--rays', '4',\n"
            "           '--scheduler', 'tcp://127.0.0.1:1', '-o', sys.argv[1] + '/b.npy'])\n"
            "assert 'distributed' not in sys.modules or sys.modules['distributed'] is None\n"
            "sys.exit(rc)\n")
    env = {**__import__("os").environ, "PYTHONPATH": str(root)}
    env.pop("DASK_SCHEDULER_ADDRESS", None)
    p = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True,
                       text=True, env=env, timeout=120)
    assert p.returncode == 1, p.stderr
    assert (tmp_path / "a.npy").is_file() and not (tmp_path / "b.npy").exists()
    assert p.stderr.strip().splitlines()[-1] == (
        "compositor reference needs the 'dask' extra: pip install 'ogre-compositor[dask]'")
    assert "Traceback" not in p.stderr


def test_the_report_folder_may_not_hold_the_scene_set(tmp_path, capsys):
    out = tmp_path / "r"
    out.mkdir()
    (out / "report.json").write_text("{}", encoding="utf-8")    # an earlier report
    path = _write(out, "s.toml", '[[scene]]\nsample = "cornell"\n')
    assert main(["evaluate", "--scenes", str(path), "-o", str(out)]) == 2
    assert "one of this command's inputs" in capsys.readouterr().err
    assert path.is_file()
