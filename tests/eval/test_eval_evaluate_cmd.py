"""``compositor evaluate`` end to end, and the renderer side of compositor.eval.evaluate.

Small sizes and few rays keep it quick; every assertion is about what the
command measured, not about fixed numbers the shaders may change.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
import trimesh
from PIL import Image

from compositor.api import Resources
from compositor.cli import main
from compositor.eval.evaluate import (Measurement, Scoring, Target, ao_channel,
                                      evaluate_targets, render_target, sample_targets)
from compositor.eval.metrics import rmse, prepare
from compositor.eval.radius import (RadiusSpec, apply_radius, bake_matching_reference,
                                    bake_screen_reference)
from compositor.eval.records import read_report_json
from compositor.eval.reference import bake_reference
from compositor.eval.shapes import box
from compositor.scene.camera import Camera
from compositor.scene.model import Scene
from compositor.scene.presets import load_sample

SIZE = "80x60"
FIELDS = ("technique", "filter", "gpu_ms", "rmse", "mae", "psnr", "ssim", "flip", "scene",
          "size", "radius", "rays")


@pytest.fixture(scope="module")
def res():
    r = Resources.from_cfg()
    yield r
    r.release()


@pytest.fixture
def room_glb(tmp_path):
    """A closed room with a block, as a GLB file (any mesh trimesh reads)."""
    parts = [box("room", (-5, 0, -5), (5, 10, 5), inward=True),
             box("block", (-1, 0, -3), (1, 2, -1))]
    scene = trimesh.Scene()
    for m in parts:
        scene.add_geometry(trimesh.Trimesh(m.vertices, m.faces, vertex_normals=m.normals,
                                           process=False), node_name=m.name)
    path = tmp_path / "room.glb"
    scene.export(path)
    return path


def _run(args, capsys):
    rc = main(args)
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def test_evaluate_writes_the_report(tmp_path, capsys):
    out = tmp_path / "report"
    rc, text, err = _run(["evaluate", "--sample", "cornell", "--techniques",
                          "HemisphereMC,UnsharpMask", "--filters", "NoFilter,BoxFilter",
                          "--size", SIZE, "--rays", "32", "--frames", "2", "--no-progress",
                          "-o", str(out)], capsys)
    assert rc == 0, err
    data = json.loads((out / "report.json").read_text())
    recs = data["records"]
    assert [(r["technique"], r["filter"]) for r in recs] == [
        ("HemisphereMC", "NoFilter"), ("HemisphereMC", "BoxFilter"),
        ("UnsharpMask", "NoFilter"), ("UnsharpMask", "BoxFilter")]
    for r in recs:
        assert set(FIELDS) <= set(r)
        assert r["scene"] == "cornell" and r["size"] == [80, 60]
        assert r["radius"] == 2.0 and r["rays"] == 32
        assert r["gpu_ms"] > 0 and 0 < r["rmse"] < 0.5 and r["mae"] <= r["rmse"]
        assert r["psnr"] == pytest.approx(-20 * math.log10(r["rmse"]))
        assert 0 < r["ssim"] <= 1 and 0 <= r["flip"] <= 1
        assert r["timing"] and r["nonfinite"] == 0
    hmc = recs[0]["params"]
    assert hmc["cSampleLengthWorldSpace"] == 2.0 and hmc["cSampleInScreenspace"] == 0.0
    assert data["settings"]["radius_mode"] == "world" and data["settings"]["falloff"] == "none"
    # the "no occlusion found" bar: an all-1 image; HemisphereMC must clear it
    bar = data["settings"]["no_occlusion"]
    assert set(bar) == {"rmse", "mae", "psnr", "ssim", "flip"} and bar["rmse"] > 0.05
    assert recs[0]["rmse"] < bar["rmse"] and recs[0]["ssim"] > bar["ssim"]
    # the records read back with the project's reader
    assert len(read_report_json(out / "report.json")) == 4
    md = (out / "report.md").read_text()
    assert "| HemisphereMC | BoxFilter |" in md and "How this was measured" in md
    assert f"No occlusion found (accessibility 1 everywhere) would score RMSE {bar['rmse']:.4f}" in md
    assert "![pareto](pareto.png)" in md and "![sheet](sheet.png)" in md
    for png in ("pareto.png", "sheet.png"):
        with Image.open(out / png) as im:
            assert im.size[0] > 300 and im.size[1] > 200
    assert "| UnsharpMask | NoFilter |" in text and f"wrote {out / 'report.json'}" in text


def test_evaluate_any_mesh_and_a_user_chain(room_glb, tmp_path, capsys):
    out = tmp_path / "r"
    rc, _, err = _run(["evaluate", "--mesh", str(room_glb), "--camera", "0,5,4,0,4,-5,60",
                       "--chain", "SSAO/Volumetric/BoxFilter",
                       "--chain", "SSAO/GBuffer,SSAO/CreaseShading,SSAO/Post/NoFilter",
                       "--size", "40x30", "--rays", "16", "--frames", "1", "--radius", "1.5",
                       "--no-progress", "-o", str(out)], capsys)
    assert rc == 0, err
    recs = json.loads((out / "report.json").read_text())["records"]
    assert [r["technique"] for r in recs] == [
        "SSAO/Volumetric/BoxFilter", "SSAO/GBuffer,SSAO/CreaseShading,SSAO/Post/NoFilter"]
    assert all(r["filter"] == "" and r["scene"] == "room" and r["radius"] == 1.5
               for r in recs)
    # the radius reached the chain that has a sample length, not the other
    assert recs[0]["params"]["cSampleLengthWorldSpace"] == 1.5
    assert "cSampleLengthWorldSpace" not in recs[1]["params"]
    assert (out / "sheet.png").is_file()


def test_evaluate_rejects_bad_input(tmp_path, capsys):
    base = ["evaluate", "--sample", "cornell", "--size", "16x12", "--rays", "4",
            "--no-progress", "-o", str(tmp_path / "x")]
    rc, _, err = _run(base + ["--techniques", "HemisphereMK"], capsys)
    assert rc == 2 and "unknown SSAO technique 'HemisphereMK'" in err and "HemisphereMC" in err
    rc, _, err = _run(base + ["--set", "cSampleLengthWorldSpace=3"], capsys)
    assert rc == 2 and "--radius" in err
    rc, _, err = _run(base + ["--techniques", "Crytek", "--filters", "NoFilter",
                              "--set", "cOfsetScale=0.1"], capsys)
    assert rc == 2 and "cOfsetScale" in err and "cOffsetScale" in err
    rc, _, err = _run(base + ["--screen-radius", "-1"], capsys)
    assert rc == 2 and "screen-space radius" in err
    rc, _, err = _run(base + ["--sample", "nope"], capsys)
    assert rc != 0 and "nope" in err
    rc, _, err = _run(base + ["--chain", "SSAO/GBuffer,SSAO/Cryteck"], capsys)
    assert rc == 1 and "unknown compositor 'SSAO/Cryteck'" in err and "SSAO/Crytek" in err
    assert "Traceback" not in err
    assert not (tmp_path / "x").exists()


def test_set_applies_where_the_parameter_exists(res, capsys, tmp_path):
    out = tmp_path / "s"
    rc, _, err = _run(["evaluate", "--sample", "cornell", "--techniques",
                       "HemisphereMC,UnsharpMask", "--filters", "NoFilter", "--size", "32x24",
                       "--rays", "8", "--frames", "1", "--set", "cSampleCount=8",
                       "--no-progress", "-o", str(out)], capsys)
    assert rc == 0, err
    recs = json.loads((out / "report.json").read_text())["records"]
    assert recs[0]["params"]["cSampleCount"] == 8.0
    assert "cSampleCount" not in recs[1]["params"]


def test_frame_image_is_top_row_first(res):
    """The reference's row 0 is the top; the rendered AO must match it as is,
    not flipped: a wall meeting a floor in the lower part of the view is dark
    along the crease at the bottom and open at the top."""
    floor = box("floor", (-10, -1, -10), (10, 0, 10))
    wall = box("wall", (-10, 0, -3), (10, 10, -2))
    cam = Camera(position=(0.0, 3.0, 6.0), target=(0.0, 2.0, -2.0), fovy=50.0, near=0.1,
                 far=100.0)
    scene = Scene("crease", [floor, wall], cam)
    size = (64, 48)
    ref = bake_reference(scene, size, 2.0, 64).ao
    assert np.nanmean(ref[-16:]) < np.nanmean(ref[:16]) - 0.05
    t = sample_targets(res.catalog, ["HorizonBased"], ["BoxFilter"])[0]
    img = render_target(res, t, scene, size, radius=RadiusSpec.world(2.0), frames=1).image
    straight = rmse(prepare(img, ref))
    flipped = rmse(prepare(img[::-1], ref))
    assert straight < 0.7 * flipped


def test_radius_reaches_the_technique(res):
    """apply_radius sets exactly the uniforms a chain has; a larger radius darkens."""
    scene = load_sample("cornell")
    t = sample_targets(res.catalog, ["HemisphereMC"], ["NoFilter"])[0]
    means = []
    for r in (0.5, 4.0):
        out = render_target(res, t, scene, (48, 36), radius=RadiusSpec.world(r), frames=1)
        assert out.params["cSampleLengthWorldSpace"] == r
        means.append(float(out.image.mean()))
    assert means[1] < means[0] - 0.02
    with res.compile("SSAO/UnsharpMask/NoFilter", (8, 8)) as graph:
        assert apply_radius(graph, RadiusSpec.world(1.0)) == {}
    with res.compile("SSAO/Crytek/NoFilter", (8, 8)) as graph:
        assert apply_radius(graph, RadiusSpec.screen(0.1)) == {
            "cSampleInScreenspace": 1.0, "cSampleLengthScreenSpace": 0.1}


def test_screen_space_reference_matches_world_at_equal_radius():
    """On a wall facing the camera (constant view depth z) the screen-space
    radius f * 2 z tan(fovy/2) is one number: the screen-space bake must equal
    the world-space bake with that radius, ray for ray."""
    from compositor.eval.primary import primary_hits
    from compositor.eval.raycast import RayScene

    wall = box("wall", (-20, -20, -1.0), (20, 20, 0.0))
    ledge = box("ledge", (-20, 0.0, 0.0), (20, 2.0, 3.0))
    cam = Camera(position=(0.0, 4.0, 10.0), target=(0.0, 4.0, 0.0), fovy=40.0, near=0.1,
                 far=100.0)
    scene = Scene("wall", [wall, ledge], cam)
    size = (40, 30)
    f = 0.1
    r = f * 2 * 10.0 * math.tan(math.radians(40.0) / 2)
    screen = bake_screen_reference(scene, size, f, 32, cache=False)
    world = bake_reference(scene, size, r, 32, cache=False).ao
    prim = primary_hits(RayScene(scene), cam, *size)
    depth = np.full(size[0] * size[1], np.nan)
    depth[prim.pixel] = prim.depth
    on_wall = np.isclose(depth, 10.0, rtol=1e-9).reshape(size[1], size[0])
    assert on_wall.sum() > 300 and (~on_wall & np.isfinite(world)).sum() > 100
    np.testing.assert_allclose(screen.ao[on_wall], world[on_wall], atol=1e-6)
    assert screen.ao[on_wall].min() < 0.9                # the ledge occludes the wall
    assert screen.info["screen_fraction"] == f
    # the ledge's top is nearer: its pixels get a smaller radius than the wall's
    assert screen.info["min_radius"] < r * (1 - 1e-6) and screen.info["max_radius"] == \
        pytest.approx(r)


def test_screen_reference_is_cached_and_grows_darker(tmp_path):
    scene = load_sample("cornell")
    small = bake_matching_reference(scene, (32, 24), RadiusSpec.screen(0.02), 16)
    again = bake_matching_reference(scene, (32, 24), RadiusSpec.screen(0.02), 16)
    large = bake_matching_reference(scene, (32, 24), RadiusSpec.screen(0.5), 16)
    assert not small.cached and again.cached
    np.testing.assert_array_equal(small.ao, again.ao)
    assert np.nanmean(large.ao) < np.nanmean(small.ao) - 0.05


def test_evaluate_targets_checks_sizes(res):
    scene = load_sample("cornell")
    from compositor.errors import UsageError

    with pytest.raises(UsageError, match="reference is 4x3"):
        evaluate_targets(res, scene, [Target("x", "", "SSAO/Crytek/NoFilter")],
                         np.ones((3, 4)), Measurement((8, 6), RadiusSpec.world(2)), Scoring(1))


def test_ao_channel():
    img = np.zeros((3, 4, 4), np.float32)
    img[..., 0] = 0.25
    img[..., 1] = 0.75
    assert np.all(ao_channel(img) == 0.25) and ao_channel(img).shape == (3, 4)
    assert ao_channel(np.ones((2, 2))).dtype == np.float32


def test_round_robin_timing_renders_what_one_at_a_time_does(res):
    """render_targets keeps every graph compiled and times them in turns; each
    chain's image must be exactly what rendering it alone gives (no texture
    of one graph shared into another), and its settings the same."""
    from compositor.eval.evaluate import render_targets

    scene = load_sample("cornell")
    targets = sample_targets(res.catalog, ["Crytek", "UnsharpMask"],
                             ["NoFilter", "CrossBilateralFilter"])
    radius = RadiusSpec.world(1.5)
    together = render_targets(res, targets, scene, (40, 30), radius=radius, frames=2)
    alone = render_targets(res, targets, scene, (40, 30), radius=radius, frames=2,
                           interleave_bytes=0)          # one after another
    assert [r.technique for r in together] == [t.technique for t in targets]
    for a, b, t in zip(together, alone, targets):
        np.testing.assert_array_equal(a.image, b.image, err_msg=t.label)
        assert a.params == b.params and a.chain == t.chain_name
        assert a.gpu_ms > 0 and a.timing == b.timing
    # different chains really differ (the comparison above is not vacuous)
    assert not np.array_equal(together[0].image, together[2].image)


def test_target_settings_apply_to_that_target_only(res):
    from compositor.errors import UsageError

    scene = load_sample("cornell")
    base = sample_targets(res.catalog, ["HemisphereMC"], ["NoFilter"])[0]
    mine = Target("HemisphereMC (mine)", "NoFilter", base.chain,
                  settings=(("cSampleLengthExponent", 2.5),))
    plain = render_target(res, base, scene, (32, 24), frames=1)
    tuned = render_target(res, mine, scene, (32, 24), frames=1)
    assert plain.params["cSampleLengthExponent"] == 1.0
    assert tuned.params["cSampleLengthExponent"] == 2.5
    assert not np.array_equal(plain.image, tuned.image)
    bad = Target("x", "NoFilter", base.chain, settings=(("cNope", 1.0),))
    with pytest.raises(UsageError, match="no parameter 'cNope'"):
        render_target(res, bad, scene, (8, 6), frames=1)
