"""The browser in a real window (Xvfb): frames equal headless renders, keys
and sliders drive it, hot reload, resize, screenshots, clean shutdown.

Each scenario runs in a child process (``scenarios.py``, see conftest.py);
the headless references are rendered here, in this process, through the
same API ``compositor render`` uses.

Tolerance of the window-vs-headless comparisons: exact. The window's
framebuffer is 8-bit, so the reference is rendered with an 8-bit output
(``PF_BYTE_RGBA``): the same shaders on the same driver quantise the same
way, and every pixel must match bit for bit (RGB; the window has no alpha).
Against the float32 output the window may differ by the quantisation only,
half a step (0.5/255).
"""
from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from compositor.api import Resources
from compositor.gl.context import is_software_renderer
from compositor.scene.camera import Camera
from compositor.scene.presets import load_sample
from compositor.viewer.screenshot import read_metadata

pytestmark = pytest.mark.window
ROOT = Path(__file__).resolve().parents[2]


def _value(v):
    return tuple(v) if isinstance(v, list) else v


def headless(view: dict, cfg: Path | None = None, output_format: str = "PF_BYTE_RGBA"
             ) -> np.ndarray:
    """The view rendered without a window: same chain, parameters, camera, scene."""
    scene = load_sample(view["scene"])
    camera = Camera.parse(view["camera"])
    with Resources.from_cfg(cfg) as res:
        with res.compile(view["compositors"], tuple(view["size"]),
                         output_format=output_format) as g:
            for name, value in view["parameters"].items():
                g.set_param(name, _value(value))
            return g.render(scene, camera).image


def assert_same(window: np.ndarray, reference: np.ndarray, what: str) -> None:
    assert window.shape[:2] == reference.shape[:2], what
    diff = np.abs(window[..., :3] - reference[..., :3])
    bad = int((diff > 0).any(axis=-1).sum())
    assert bad == 0, (f"{what}: {bad} of {diff.shape[0] * diff.shape[1]} pixels differ from "
                      f"the headless render (max {diff.max() * 255:.1f}/255)")


def test_window_frames_match_headless_while_driven_by_keys_and_sliders(run_scenario):
    result, out = run_scenario("drive")
    views = {v["name"]: v for v in result["views"]}
    # What the key presses did, in order.
    assert views["start"]["label"] == "SSAO/HemisphereMC/NoFilter"
    assert result["ui_shown_after_tab"] is False
    assert views["technique"]["technique"] == "Crytek"                  # T
    assert views["filter_modulate"]["filter"] == "BoxFilter"            # F
    assert views["filter_modulate"]["modulate"] is True                 # M
    assert views["filter_modulate"]["compositors"][-1] == "SSAO/Post/Modulate"
    assert views["slider"]["parameters"]["cSampleLengthWorldSpace"] == 4.0
    assert views["previous_technique"]["technique"] == "HemisphereMC"   # Shift+T
    # The slider's value is shared by the techniques that have the uniform.
    assert views["previous_technique"]["parameters"]["cSampleLengthWorldSpace"] == 4.0
    assert views["debug_view"]["compositors"] == ["SSAO/GBuffer", "SSAO/ShowDepth"]   # G
    assert views["debug_view_2"]["compositors"] == ["SSAO/GBuffer", "SSAO/ShowNormals"]
    assert views["scene"]["scene"] == "nave" and views["scene"]["debug_view"] is None  # N
    assert views["scene"]["camera"].startswith("-4.0,3.0,24.2,2.0,5.2,-30.0")
    assert result["flown"] and views["flown"]["camera"] != views["scene"]["camera"]
    assert views["home"]["camera"] == views["scene"]["camera"]           # R
    assert views["reset_params"]["parameters"]["cSampleLengthWorldSpace"] == 2.0  # Backspace
    assert result["vsync"] is False                                      # V
    assert result["timing_after"] == "off" and result["gpu_ms_untimed"] is None
    # P saved the picture, named after what it shows, with the view in its metadata.
    (shot,) = result["screenshots"]
    assert Path(shot).name.startswith("cornell_HemisphereMC_NoFilter_160x120_")
    meta = read_metadata(shot)
    assert meta["chain"] == "SSAO/HemisphereMC/NoFilter"
    assert json.loads(meta["parameters"]) == views["start"]["parameters"]
    from PIL import Image
    saved = np.asarray(Image.open(shot)).astype(np.float32) / 255.0
    assert np.array_equal(saved, np.load(out / "start.npy")[..., :3])
    # Every frame is the headless render of the same view, bit for bit.
    for name, view in views.items():
        window = np.load(out / f"{name}.npy")
        assert_same(window, headless(view), name)
    # The UI is drawn over the picture, and drawing it changes nothing below.
    start, no_ui = np.load(out / "start.npy"), np.load(out / "no_ui.npy")
    assert np.array_equal(start, no_ui)
    with_ui = np.load(out / "start-ui.npy")
    assert (np.abs(with_ui[..., :3] - start[..., :3]) > 0.05).any(axis=-1).mean() > 0.05
    # The views differ from each other (the keys changed something visible).
    assert not np.array_equal(np.load(out / "technique.npy"), start)
    assert not np.array_equal(np.load(out / "slider.npy"), np.load(out / "filter_modulate.npy"))
    assert result["shutdown"]["clean"], result["shutdown"]


def test_window_frame_within_half_a_step_of_the_float_render(run_scenario):
    result, out = run_scenario("resize")
    view = result["views"][0]
    window = np.load(out / "before.npy")
    ref = np.clip(headless(view, output_format="PF_FLOAT32_RGBA"), 0.0, 1.0)
    assert np.abs(window[..., :3] - ref[..., :3]).max() <= 0.5 / 255 + 1e-6


def test_resize_rebuilds_the_graph_at_the_new_size(run_scenario):
    result, out = run_scenario("resize")
    before, after = result["views"]
    assert before["size"] == [160, 120]
    assert after["size"] == [200, 150] == result["framebuffer"] == result["state_size"]
    img = np.load(out / "after.npy")
    assert img.shape[:2] == (150, 200)
    assert_same(img, headless(after), "after resize")
    assert result["shutdown"]["clean"]


def test_a_click_on_a_slider_sets_the_parameter_and_a_drag_on_the_view_looks(run_scenario):
    result, _ = run_scenario("slider_drag")
    assert result["wants_mouse_over_slider"] is True
    assert result["before"] is None                     # untouched: the script's value
    # Clicked at 3/4 of the world-space length slider (0..10).
    assert result["after"] == pytest.approx(7.5, abs=0.6)
    assert result["looked_over_ui"] is False            # the click did not turn the camera
    # Ctrl+click, type a value, Enter: the field had the keyboard meanwhile.
    assert result["typing"] is True and result["typed"] == pytest.approx(3.25)
    assert result["view"]["parameters"]["cSampleLengthWorldSpace"] == result["typed"]
    assert result["technique_while_typing"] == result["technique"] == "Crytek"
    assert result["keys_back"] is True
    assert result["looked_over_view"] is True and result["yaw"] != 0.0
    assert result["shutdown"]["clean"]


def test_headless_and_a_window_in_one_process(run_scenario):
    """The window's EGL context lives beside a headless one, and hands the
    thread back to it when it closes."""
    result, out = run_scenario("mixed")
    before, window, after = (np.load(out / f"{n}.npy") for n in ("before", "window", "after"))
    assert_same(window, before, "the window beside a headless context")
    assert np.array_equal(before, after) and result["gl_error_after"] == "GL_NO_ERROR"
    assert result["shutdown"]["clean"]


def _copy_resources(tmp_path: Path) -> Path:
    root = tmp_path / "res"
    for sub in ("materials", "shaders", "media/textures"):
        shutil.copytree(ROOT / sub, root / sub)
    shutil.copy(ROOT / "resources.cfg", root / "resources.cfg")
    # The meshes stay where samples.cfg finds them.
    (root / "media" / "meshes").mkdir(parents=True)
    return root


def test_hot_reload(run_scenario, tmp_path):
    root = _copy_resources(tmp_path)
    result, out = run_scenario("reload", root=str(root), timeout=180)
    cfg = root / "resources.cfg"
    steps = {s["name"]: s for s in result["steps"]}
    views = {v["name"]: v for v in result["views"]}
    img = {name: np.load(out / f"{name}.npy") for name in views}

    # A good edit is picked up by the watcher (within the scenario's wait: how fast is
    # a benchmark's question on a shared machine, not a test's), rebuilds, compiles no
    # program (a parameter's value is a uniform), and shows the new value.
    good = steps["good"]
    assert math.isfinite(good["seconds"]) and good["record"]["rebuilt"], good
    assert good["record"]["programs_compiled"] == 0
    assert views["good"]["parameters"]["cSampleLengthWorldSpace"] == 5.0
    assert not np.array_equal(img["good"], img["base"])
    # (The copied resources have had later edits since: the project's own,
    # with the view's parameters, are what the window ran at that point.)
    assert_same(img["good"], headless(views["good"]), "after the good edit")

    # An edit of a script the graph does not use rebuilds nothing.
    unrelated = steps["unrelated"]
    assert unrelated["record"]["rebuilt"] is False
    assert "nothing the graph uses changed" in unrelated["record"]["decision"]
    assert np.array_equal(img["unrelated"], img["good"])

    # A broken edit: the error names file:line:col, in the window and on the
    # console; the last good graph keeps running.
    broken = steps["broken"]
    assert broken["record"]["blocked"] and not broken["record"]["rebuilt"]
    material = str(root / "materials" / "SSAO" / "Crytek.material")
    lines = (root / "materials" / "SSAO" / "Crytek.material").read_text().splitlines()
    line = next(i for i, t in enumerate(lines, 1) if "param_named cEdgeHighlight float" in t)
    located = [e for e in broken["errors"] if e.startswith(f"{material}:{line}:")]
    assert located, broken["errors"]
    assert located[0].split("\n")[0] in result["console"]
    assert np.array_equal(img["broken"], img["good"])
    ui = np.load(out / "broken-ui.npy")
    red = (ui[..., 0] > 0.85) & (ui[..., 1] < 0.6) & (ui[..., 2] < 0.6)
    assert red.sum() > 20, "the error is not drawn in the window"
    # The fix recovers: no error, rebuilt, the same picture as before the break.
    fixed = steps["fixed"]
    assert fixed["record"]["rebuilt"] and fixed["errors"] == []
    assert np.array_equal(img["fixed"], img["good"])
    ui = np.load(out / "fixed-ui.npy")
    assert ((ui[..., 0] > 0.85) & (ui[..., 1] < 0.6) & (ui[..., 2] < 0.6)).sum() <= 20

    # A broken shader: the compile error names the GLSL file and line; the old graph runs.
    bad = steps["broken_glsl"]
    assert bad["record"]["rebuilt"] is False
    glsl = str(root / "shaders" / "SSAO" / "CrytekFP.glsl")
    assert any(f"{glsl}:" in e and "SSAO/Crytek" in e for e in bad["errors"]), bad["errors"]
    assert np.array_equal(img["broken_glsl"], img["good"])
    # A good shader edit compiles that one program, and clears the error.
    comment = steps["glsl_comment"]
    assert comment["record"]["rebuilt"] and comment["errors"] == []
    assert comment["record"]["programs_compiled"] == 1
    assert math.isfinite(comment["seconds"])
    assert np.array_equal(img["glsl_comment"], img["good"])
    # An image the material samples: rebuilt with the new texture.
    tex = steps["texture"]
    assert tex["record"]["rebuilt"] and tex["record"]["programs_compiled"] == 0
    assert not np.array_equal(img["texture"], img["good"])
    assert_same(img["texture"], headless(views["texture"], cfg), "after the image edit")
    f5 = steps["f5"]
    assert f5["record"]["rebuilt"] and f5["record"]["programs_compiled"] == 0
    # Every GL object released; the one program name the driver keeps is
    # moderngl's, from the failed compile (test_viewer_params.py shows it).
    shutdown = result["shutdown"]
    assert shutdown["clean"], shutdown
    assert shutdown["failed_compiles"] == 1 and shutdown["driver"]["program"] == 1
    assert not any(v for k, v in shutdown["tracker"].items())


def _cli(args: list[str], env: dict, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "compositor", *args], env=env, cwd=str(cwd),
                          capture_output=True, text=True, timeout=120)


def test_cli_frames_screenshot(display_env, tmp_path):
    shot = tmp_path / "shot.png"
    ref = tmp_path / "ref.npy"
    common = ["--technique", "Crytek", "--filter", "BoxFilter", "--sample", "cornell",
              "--size", "160x120", "--set", "cSampleLengthWorldSpace=3"]
    done = _cli(["view", *common, "--frames", "3", "--screenshot", str(shot), "--json"],
                display_env, ROOT)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert report["frames"] == 3 and report["screenshots"] == [str(shot)]
    assert report["shutdown"]["clean"], report["shutdown"]
    # fenced on a software rasteriser (its timer queries lie), GL queries on a GPU
    renderer = report["stats"]["renderer"]
    assert report["stats"]["timing"] == ("fenced" if is_software_renderer(renderer)
                                         else "query")
    meta = read_metadata(shot)
    assert meta["chain"] == "SSAO/Crytek/BoxFilter"
    assert meta["compositors"] == "SSAO/GBuffer,SSAO/Crytek,SSAO/Post/BoxFilter"
    assert json.loads(meta["parameters"])["cSampleLengthWorldSpace"] == 3.0
    assert meta["camera"] == "0.0,5.0,20.0,0.0,5.0,0.0,45.0,0.1,400.0"
    assert meta["scene"] == "cornell" and meta["size"] == "160x120"
    done = _cli(["render", *common, "--output-format", "PF_BYTE_RGBA", "-o", str(ref)],
                display_env, ROOT)
    assert done.returncode == 0, done.stderr
    from PIL import Image
    window = np.asarray(Image.open(shot)).astype(np.float32) / 255.0
    assert_same(window, np.load(ref), "compositor view --screenshot")
    # Any chain, any mesh with a camera: the same as compositor render.
    other = ["--chain", "SSAO/GBuffer,SSAO/ShowNormals", "--mesh",
             str(ROOT / "media" / "meshes" / "cornell.glb"), "--camera", "3,6,14,0,4,0,50",
             "--size", "96x64"]
    done = _cli(["view", *other, "--screenshot", str(shot), "--no-ui"], display_env, ROOT)
    assert done.returncode == 0, done.stderr
    done = _cli(["render", *other, "--output-format", "PF_BYTE_RGBA", "-o", str(ref)],
                display_env, ROOT)
    assert done.returncode == 0, done.stderr
    assert read_metadata(shot)["chain"] == "SSAO/GBuffer,SSAO/ShowNormals"
    window = np.asarray(Image.open(shot)).astype(np.float32) / 255.0
    assert_same(window, np.load(ref), "a custom chain on a mesh")


def test_cli_errors_are_messages(display_env, tmp_path):
    done = _cli(["view", "--technique", "Nope", "--frames", "1"], display_env, ROOT)
    assert done.returncode == 2 and "unknown technique 'Nope'" in done.stderr
    assert "Traceback" not in done.stderr
    done = _cli(["view", "--set", "cNoSuchThing=1", "--frames", "1", "--size", "64x48"],
                display_env, ROOT)
    assert done.returncode == 2 and "cNoSuchThing" in done.stderr
    assert "Traceback" not in done.stderr
    env = dict(display_env)
    env.pop("DISPLAY")
    done = _cli(["view", "--frames", "1"], env, ROOT)
    assert done.returncode == 1 and "xvfb-run" in done.stderr and "Traceback" not in done.stderr


def test_cli_json_into_a_closed_pipe(display_env):
    # `compositor view --json | head`: the reader has gone when the report is
    # written; the command ends quietly with SIGPIPE's status, not "Broken pipe".
    proc = subprocess.Popen([sys.executable, "-m", "compositor", "view", "--sample", "cornell",
                             "--size", "64x48", "--frames", "1", "--hidden", "--json"],
                            env=display_env, cwd=str(ROOT), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 141, err
    assert "Broken pipe" not in err and "Traceback" not in err
