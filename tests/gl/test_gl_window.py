"""The same graph rendering into a glfw window's framebuffer (under Xvfb)
gives what headless rendering gives."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from graph_defs import compositor, output, quad, simple_scene

pytestmark = pytest.mark.window
HERE = Path(__file__).resolve().parent


def _display_command() -> list[str] | None:
    if os.environ.get("DISPLAY"):
        return []
    if shutil.which("xvfb-run"):
        return ["xvfb-run", "-a", "-s", "-screen 0 1024x768x24"]
    return None


def test_window_framebuffer_matches_headless(make_resources, tmp_path):
    prefix = _display_command()
    if prefix is None:
        pytest.skip("no display and no xvfb-run: install xvfb (.ci/run does) to run this test")
    done = subprocess.run([*prefix, sys.executable, str(HERE / "window_render.py"),
                           str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    res = make_resources(compositor("A", output(quad("T/Gradient"))))
    for name, chain, scene, size in (("quad", ["A"], None, (64, 48)),
                                     ("scene", [], simple_scene(), (64, 48)),
                                     ("resized", [], simple_scene(), (40, 30))):
        window = np.load(tmp_path / f"{name}.npy")
        # The window is 8-bit: compare with an 8-bit headless output.
        with res.compile(chain, size, output_format="PF_BYTE_RGBA") as g:
            headless = g.render(scene).image
        assert window.shape == headless.shape
        np.testing.assert_allclose(window, headless, atol=1.0 / 255 + 1e-6)
