"""``compositor reference`` end to end, through the real CLI entry point."""
from __future__ import annotations


import numpy as np
import pytest
import trimesh
from PIL import Image

from compositor.cli import main
from compositor.eval.reference import bake_reference
from compositor.eval.shapes import box

CAMERA = "0,5,4,0,4,-5,60"


@pytest.fixture
def room_obj(tmp_path):
    """A closed room with a block on the floor, as an OBJ file (with normals)."""
    parts = [box("room", (-5, 0, -5), (5, 10, 5), inward=True),
             box("block", (-1, 0, -3), (1, 2, -1))]
    meshes = [trimesh.Trimesh(m.vertices, m.faces, vertex_normals=m.normals, process=False)
              for m in parts]
    path = tmp_path / "room.obj"
    trimesh.util.concatenate(meshes).export(path)
    return path


def test_mesh_to_npy(room_obj, tmp_path, capsys):
    out = tmp_path / "ref.npy"
    rc = main(["reference", "--mesh", str(room_obj), "--camera", CAMERA, "--size", "32x24",
               "--radius", "2", "--rays", "16", "-o", str(out)])
    assert rc == 0
    ao = np.load(out)
    assert ao.dtype == np.float32 and ao.shape == (24, 32)
    assert np.isfinite(ao).all()                  # inside a closed room: geometry everywhere
    assert ((ao >= 0) & (ao <= 1)).all() and ao.min() < 0.9 < ao.max()
    text = capsys.readouterr().out
    assert "32x24, 16 rays/px, radius 2" in text and f"wrote {out}" in text
    rc = main(["reference", "--mesh", str(room_obj), "--camera", CAMERA, "--size", "32x24",
               "--radius", "2", "--rays", "16", "-o", str(out)])
    assert rc == 0 and "from the cache" in capsys.readouterr().out
    np.testing.assert_array_equal(np.load(out), ao)


def test_png_output_writes_the_preview_and_the_data(room_obj, tmp_path, capsys):
    out = tmp_path / "ref.png"
    rc = main(["reference", "--mesh", str(room_obj), "--camera", CAMERA, "--size", "20x10",
               "--radius", "1.5", "--rays", "8", "--no-cache", "-o", str(out)])
    assert rc == 0
    with Image.open(out) as im:
        rgb = np.asarray(im.convert("RGB"))
    ao = np.load(tmp_path / "ref.npy")
    assert rgb.shape == (10, 20, 3)
    np.testing.assert_array_equal(rgb[..., 0], np.round(ao * 255).astype(np.uint8))
    assert "from the cache" not in capsys.readouterr().out


def test_the_command_agrees_with_the_library(tmp_path):
    """The CLI on a built-in sample writes what bake_reference computes."""
    from compositor.scene.presets import load_sample

    out = tmp_path / "c.npy"
    assert main(["reference", "--sample", "cornell", "--size", "24x18", "--radius", "2",
                 "--rays", "8", "--falloff", "linear", "--seed", "3", "-o", str(out)]) == 0
    want = bake_reference(load_sample("cornell"), (24, 18), 2.0, 8, falloff="linear", seed=3,
                          cache=False).ao
    np.testing.assert_array_equal(np.load(out), want)


@pytest.mark.parametrize("argv,message", [
    (["-o", "x.txt"], "must end in .npy or .png"),
    (["-o", "{tmp}/a-file/ref.npy"], "cannot make folder"),
    (["--radius", "0", "-o", "{tmp}/r.npy"], "radius must be a positive number"),
    (["--radius", "nan", "-o", "{tmp}/r.npy"], "radius must be a positive number"),
    (["--rays", "0", "-o", "{tmp}/r.npy"], "rays per pixel"),
    (["--sample", "nosuch", "-o", "{tmp}/r.npy"], "unknown sample"),
])
def test_user_errors_are_messages_not_tracebacks(argv, message, tmp_path, capsys):
    (tmp_path / "a-file").write_text("not a folder")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    if "--radius" not in argv:
        argv = ["--radius", "1"] + argv
    rc = main(["reference", "--size", "8x6", "--rays", "4"] + argv)
    err = capsys.readouterr().err
    assert rc == 2 and message in err and "Traceback" not in err


def test_a_missing_output_folder_is_made(tmp_path):
    out = tmp_path / "new" / "folder" / "r.npy"
    assert main(["reference", "--size", "8x6", "--rays", "4", "--radius", "1",
                 "-o", str(out)]) == 0
    assert np.load(out).shape == (6, 8)


def test_a_missing_mesh_is_an_error(tmp_path, capsys):
    rc = main(["reference", "--mesh", str(tmp_path / "none.obj"), "--radius", "1",
               "-o", str(tmp_path / "r.npy")])
    assert rc != 0 and "none.obj" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [["--size", "8by6"], ["--size", "0x5"], ["--camera", "1,2"],
                                  ["--falloff", "cubic"]])
def test_bad_options_are_argparse_errors(argv, tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["reference", "--radius", "1", "-o", str(tmp_path / "r.npy")] + argv)
    assert exc.value.code == 2
    assert "error" in capsys.readouterr().err


def test_radius_defaults_as_evaluate(room_obj, tmp_path):
    # evaluate's default radius is the sample's cSampleLengthWorldSpace (2); a
    # reference baked without --radius must be the one evaluate compares against.
    common = ["reference", "--mesh", str(room_obj), "--camera", CAMERA, "--size", "8x6",
              "--rays", "8", "--no-cache"]
    assert main(common + ["-o", str(tmp_path / "default.npy")]) == 0
    assert main(common + ["--radius", "2", "-o", str(tmp_path / "two.npy")]) == 0
    assert main(common + ["--radius", "0.5", "-o", str(tmp_path / "half.npy")]) == 0
    default = np.load(tmp_path / "default.npy")
    assert np.array_equal(default, np.load(tmp_path / "two.npy"), equal_nan=True)
    assert not np.array_equal(default, np.load(tmp_path / "half.npy"), equal_nan=True)


def test_infinite_radius_from_the_command_line(room_obj, tmp_path):
    out = tmp_path / "inf.npy"
    assert main(["reference", "--mesh", str(room_obj), "--camera", CAMERA, "--size", "8x6",
                 "--radius", "inf", "--rays", "8", "-o", str(out)]) == 0
    assert np.all(np.load(out) == 0.0)   # every ray meets a wall of the closed room
