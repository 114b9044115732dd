"""A user's own chain, written outside the repository, in the browser: its
sliders (declared and guessed ranges), a slider moving the picture, hot
reload of the user's script; headless and through ``compositor view`` under
Xvfb."""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from compositor.api import Resources
from compositor.gl.context import shared_context
from compositor.scene.presets import load_sample
from compositor.viewer.chains import browsable_chains
from compositor.viewer.deps import graph_dependencies
from compositor.viewer.params import graph_params
from compositor.viewer.reload import HotReload

ROOT = Path(__file__).resolve().parents[2]

SHADER = """\
#version 330
uniform float cGain;
uniform vec3 cTint;
uniform float cOffset;
out vec4 fragColor;
void main() { fragColor = vec4(cTint * cGain + vec3(cOffset), 1.0); }
"""

MATERIAL = """\
fragment_program Mine/Tint_fp glsl
{
    source mine_tint_fp.glsl
    default_params
    {
        param_named cOffset float 0.1
    }
}

material Mine/Tint
{
    technique
    {
        pass
        {
            depth_check off
            vertex_program_ref Ogre/Compositor/StdQuad_vp {}
            fragment_program_ref Mine/Tint_fp
            {
                param_named cGain float 0.5  //! range 0 2 label "gain"
                param_named cTint float3 1 0.5 0.25
            }
        }
    }
}
"""

COMPOSITOR = """\
compositor Mine/Tinted
{
    technique
    {
        target_output
        {
            input none
            pass render_quad { material Mine/Tint }
        }
    }
}
"""


@pytest.fixture
def user_scripts(tmp_path) -> Path:
    """A user's folder of scripts: a compositor, its material and shader."""
    d = tmp_path / "my_scripts"
    d.mkdir()
    (d / "mine_tint_fp.glsl").write_text(SHADER)
    (d / "mine.material").write_text(MATERIAL)
    (d / "mine.compositor").write_text(COMPOSITOR)
    assert ROOT not in d.parents
    return d


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    st = path.stat()
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))


def test_a_users_chain_headless_sliders_render_and_hot_reload(user_scripts):
    res = Resources.from_cfg(context=shared_context())
    try:
        res.add_location(user_scripts)
        assert "Mine/Tinted" in browsable_chains(res.catalog)
        scene = load_sample("cornell")
        with res.compile("Mine/Tinted", (16, 12)) as graph:
            rows = {r.uniform: r for r in graph_params(graph.plan, res.catalog, graph.params)}
            assert set(rows) == {"cGain", "cTint", "cOffset"}
            gain, tint, offset = rows["cGain"], rows["cTint"], rows["cOffset"]
            # Declared in the script: its range and label; the default is the value.
            assert (gain.spec.declared, gain.spec.lo, gain.spec.hi, gain.spec.label) == \
                (True, 0.0, 2.0, "gain")
            assert gain.default == 0.5
            # Undeclared: guessed from the value (4x, at least 1), named by the uniform.
            assert not offset.spec.declared and (offset.spec.lo, offset.spec.hi) == (0.0, 1.0)
            assert offset.spec.label == "cOffset" and tint.components == 3
            assert tint.spec.hi == 4.0
            assert gain.group == "Mine/Tinted: Mine/Tint"
            before = graph.render(scene).image.copy()
            assert before[0, 0, :3] == pytest.approx([0.6, 0.35, 0.225], abs=1 / 255)
            graph.set_param("cGain", gain.spec.to_uniform(1.5))       # the slider moved
            after = graph.render(scene).image                 # float: not clamped
            assert after[0, 0, :3] == pytest.approx([1.6, 0.85, 0.475], abs=1 / 255)

            # Hot reload: the user edits the declaration and the value.
            reload = HotReload(res, interval=0.0)
            reload.deps = graph_dependencies(graph.plan, res.catalog, scene)
            _edit(user_scripts / "mine.material", 'float 0.5  //! range 0 2 label "gain"',
                  'float 0.25  //! range 0 8 label "strength"')
            reload.poll()
            d = reload.decide(reload.poll())
            assert d.scripts_reloaded and d.rebuild and not d.blocking, d.reasons
            graph.rebuild("Mine/Tinted", (16, 12))
            rows = {r.uniform: r for r in graph_params(graph.plan, res.catalog, graph.params)}
            assert (rows["cGain"].spec.hi, rows["cGain"].spec.label) == (8.0, "strength")
            assert rows["cGain"].default == 0.25
            graph.set_param("cGain", rows["cGain"].default)
            assert graph.render(scene).image[0, 0, 0] == pytest.approx(0.35, abs=1 / 255)
    finally:
        res.release()


def _cli(args: list[str], env: dict) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "compositor", *args], env=env, cwd=str(ROOT),
                          capture_output=True, text=True, timeout=120)


def test_view_a_users_chain_in_a_window(display_env, user_scripts, tmp_path):
    """``compositor view --location DIR --chain NAME`` under Xvfb: the user's
    sliders reported, and a slider value (--set) changing the picture."""
    from PIL import Image

    base = ["view", "--location", str(user_scripts), "--chain", "Mine/Tinted",
            "--size", "32x24", "--frames", "2", "--json"]
    shots = []
    reports = []
    for i, sets in enumerate(([], ["--set", "cGain=1.5"])):
        shot = tmp_path / f"shot{i}.png"
        done = _cli([*base, *sets, "--screenshot", str(shot)], display_env)
        assert done.returncode == 0, done.stderr
        reports.append(json.loads(done.stdout))
        shots.append(np.asarray(Image.open(shot)).astype(np.float32) / 255.0)
    report = reports[0]
    assert report["chain"] == "Mine/Tinted" and "Mine/Tinted" in report["chains"]
    assert "SSAO/GBuffer" in report["chains"]          # the project's scripts are there too
    params = {p["uniform"]: p for p in report["params"]}
    assert (params["cGain"]["declared"], params["cGain"]["hi"], params["cGain"]["label"]) == \
        (True, 2.0, "gain")
    assert not params["cOffset"]["declared"] and params["cOffset"]["hi"] == 1.0
    assert report["shutdown"]["clean"], report["shutdown"]
    assert shots[0][0, 0, :3] == pytest.approx([0.6, 0.35, 0.225], abs=1.5 / 255)
    # 8-bit window: 1.6 saturates
    assert shots[1][0, 0, :3] == pytest.approx([1.0, 0.85, 0.475], abs=1.5 / 255)


def test_without_the_sample_the_browser_starts_on_a_chain(display_env, tmp_path, user_scripts):
    """A resources.cfg of only the user's scripts (and the quad program they use)."""
    cfg = tmp_path / "resources.cfg"
    cfg.write_text(f"[General]\nFileSystem={user_scripts}\nFileSystem={ROOT / 'materials'}\n"
                   f"FileSystem={ROOT / 'shaders' / 'Common'}\n")
    done = _cli(["view", "--resources", str(cfg), "--size", "16x12", "--frames", "1", "--json",
                 "--no-ui"], display_env)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert "SSAO/GBuffer" not in report["chains"] and "Mine/Tinted" in report["chains"]
    assert report["chain"] == report["chains"][0]


def test_pick_a_users_chain_move_its_slider_and_edit_its_script_in_a_window(run_scenario,
                                                                           user_scripts):
    result, out = run_scenario("user_chain", folder=str(user_scripts), timeout=180)
    assert result["start"] == "SSAO/HemisphereMC/NoFilter"      # the preset first
    assert "Mine/Tinted" in result["chains"]
    rows = result["rows"]
    assert rows["cGain"] == {"label": "gain", "lo": 0.0, "hi": 2.0, "default": 0.5,
                             "declared": True, "group": "Mine/Tinted: Mine/Tint"}
    assert not rows["cOffset"]["declared"] and rows["cOffset"]["hi"] == 1.0
    img = {v["name"]: np.load(out / f"{v['name']}.npy") for v in result["views"]}
    assert img["picked"][0, 0, :3] == pytest.approx([0.6, 0.35, 0.225], abs=1.5 / 255)
    assert img["slider"][0, 0, :3] == pytest.approx([1.0, 0.85, 0.475], abs=1.5 / 255)
    # Hot reload of the user's script: rebuilt, the new declaration and value shown.
    assert math.isfinite(result["reload_seconds"]) and result["reload"]["rebuilt"], result["reload"]
    after = result["rows_after"]["cGain"]
    assert (after["label"], after["hi"], after["default"]) == ("strength", 8.0, 0.25)
    assert np.array_equal(img["kept"], img["slider"])
    assert img["reset"][0, 0, :3] == pytest.approx([0.35, 0.225, 0.1625], abs=1.5 / 255)
    assert result["shutdown"]["clean"], result["shutdown"]
