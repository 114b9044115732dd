"""Fixtures of the browser's tests: a virtual X server, and the children
that open windows.

Tests that need a display start their own Xvfb (session-scoped, on a free
display number) and run every window in a child process (``scenarios.py``):
a process that has made an EGL context current (the other GL tests of the
session share one) must not also drive a window's context, and a crash in a
window must fail one test, not the session.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SCENARIOS = HERE / "scenarios.py"


def _free_display() -> int:
    for n in range(90, 400):
        if not Path(f"/tmp/.X{n}-lock").exists() and not Path(f"/tmp/.X11-unix/X{n}").exists():
            return n
    raise RuntimeError("no free X display number in 90..399")


@pytest.fixture(scope="session")
def xvfb_display() -> str:
    """A private Xvfb (1280x1024x24) for this session; its DISPLAY string."""
    binary = shutil.which("Xvfb")
    if binary is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb; the CI script installs it)")
    proc = None
    display = ""
    for _attempt in range(5):
        n = _free_display()
        display = f":{n}"
        proc = subprocess.Popen([binary, display, "-screen", "0", "1280x1024x24", "-nolisten",
                                 "tcp", "-noreset"], stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE)
        socket = Path(f"/tmp/.X11-unix/X{n}")
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and proc.poll() is None and not socket.exists():
            time.sleep(0.05)
        if proc.poll() is None and socket.exists():
            break
        proc.kill()
        proc.wait()
        proc = None
    if proc is None:
        raise RuntimeError("Xvfb did not start")
    try:
        yield display
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@pytest.fixture
def display_env(xvfb_display) -> dict[str, str]:
    """The environment of a child that opens windows (the test's cache folder kept)."""
    env = dict(os.environ)
    env["DISPLAY"] = xvfb_display
    env.pop("WAYLAND_DISPLAY", None)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


@pytest.fixture
def run_scenario(display_env, tmp_path):
    """``run_scenario(name, **args)``: run ``scenarios.py NAME`` in a child with
    the display; returns its result (JSON) and the folder of its files."""
    def run(name: str, timeout: float = 120, **args) -> tuple[dict, Path]:
        out = tmp_path / f"out-{name}"
        out.mkdir(exist_ok=True)
        done = subprocess.run([sys.executable, str(SCENARIOS), name, str(out), json.dumps(args)],
                              env=display_env, capture_output=True, text=True, timeout=timeout,
                              cwd=str(ROOT))
        assert done.returncode == 0, (f"scenario {name} failed ({done.returncode}):\n"
                                      f"{done.stdout[-4000:]}\n{done.stderr[-8000:]}")
        result = json.loads((out / "result.json").read_text())
        result["_stderr"] = done.stderr
        return result, out
    return run
