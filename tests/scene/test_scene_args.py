"""The --sample/--mesh/--camera options and the scenes command."""
from __future__ import annotations

import argparse
import json

import pytest
import trimesh

from compositor.commands import scenes as scenes_cmd
from compositor.errors import UsageError
from compositor.scene.args import add_scene_arguments, scene_from_args
from compositor.scene.load import MeshError


def parser(default="cornell"):
    p = argparse.ArgumentParser(prog="t")
    add_scene_arguments(p, default_sample=default)
    return p


def test_default_sample_and_override_camera():
    s = scene_from_args(parser().parse_args([]))
    assert s.name == "cornell" and s.camera.position == (0, 5, 20)
    s = scene_from_args(parser().parse_args(["--sample", "nave", "--camera", "0,5,20,0,5,0,60"]))
    assert s.name == "nave" and s.camera.fovy == 60


def test_mesh_with_and_without_camera(tmp_path):
    trimesh.creation.box().export(tmp_path / "b.obj")
    s = scene_from_args(parser().parse_args(["--mesh", str(tmp_path / "b.obj")]))
    assert s.name == "b" and s.camera.fovy == 45
    s = scene_from_args(parser().parse_args(["--mesh", str(tmp_path / "b.obj"),
                                             "--camera", "0,0,9,0,0,0,30,1,20"]))
    assert (s.camera.position, s.camera.near, s.camera.far) == ((0, 0, 9), 1, 20)


def test_bad_options_are_usage_errors(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        parser().parse_args(["--camera", "1,2"])
    assert e.value.code == 2 and "6, 7 or 9 numbers" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        parser().parse_args(["--sample", "cornell", "--mesh", "x.obj"])
    with pytest.raises(UsageError, match="unknown sample"):
        scene_from_args(parser().parse_args(["--sample", "nope"]))
    with pytest.raises(MeshError, match="no such file"):
        scene_from_args(parser().parse_args(["--mesh", str(tmp_path / "x.obj")]))
    with pytest.raises(UsageError, match="give a scene"):
        scene_from_args(parser(default=None).parse_args([]))


def run_scenes(argv):
    p = argparse.ArgumentParser(prog="compositor")
    scenes_cmd.register(p.add_subparsers())
    args = p.parse_args(["scenes", *argv])
    return args.func(args)


def test_scenes_lists_the_samples(capsys):
    assert run_scenes([]) == 0
    out = capsys.readouterr().out
    assert "cornell" in out and "nave" in out and "0,5,20 -> 0,5,0" in out
    assert run_scenes(["--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [d["name"] for d in data][:2] == ["cornell", "nave"]
    assert data[0]["triangles"] == sum(m["triangles"] for m in data[0]["meshes"])
    assert data[0]["camera"]["far"] == 400 and data[0]["description"]


def test_scenes_inspects_a_mesh(tmp_path, capsys):
    trimesh.creation.icosphere(2).export(tmp_path / "ball.glb")
    assert run_scenes(["--mesh", str(tmp_path / "ball.glb"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["name"] == "ball" and d["triangles"] == 320
    assert run_scenes(["--sample", "cornell"]) == 0
    out = capsys.readouterr().out
    assert "tall_block" in out and "5142 triangles" in out
