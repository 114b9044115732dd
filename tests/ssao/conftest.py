"""Fixtures of the SSAO sample's tests through the real executor: the
project's resources on the process's one EGL context, the built-in scenes,
and GL error checks around every test."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

# the helpers (ssao_run) sit beside the tests
sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture(scope="session")
def glctx():
    from compositor.gl.context import shared_context

    return shared_context()


@pytest.fixture(scope="session")
def res(glctx):
    """The project's own resources.cfg, compiled once for the session."""
    from compositor.api import Resources

    r = Resources.from_cfg(context=glctx)
    yield r
    r.release()


@pytest.fixture(scope="session")
def cornell():
    from compositor.scene.presets import load_sample

    return load_sample("cornell")


@pytest.fixture(scope="session")
def nave():
    from compositor.scene.presets import load_sample

    return load_sample("nave")


@pytest.fixture(autouse=True)
def gl_clean(glctx):
    """Every test starts and ends with no GL error."""
    assert glctx.ctx.error == "GL_NO_ERROR"
    yield
    assert glctx.ctx.error == "GL_NO_ERROR"
