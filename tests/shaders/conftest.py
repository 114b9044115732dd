"""Fixtures of the SSAO shader tests: one GL context (EGL, llvmpipe) per session."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

# the helpers (ssao_harness, ssao_scenes, ssao_techniques) sit beside the tests
sys.path.insert(0, str(Path(__file__).resolve().parent))

from ssao_harness import ShaderRunner  # noqa: E402


@pytest.fixture(scope="session")
def gl_ctx():
    """The process's one standalone EGL context (compositor.gl.context), which
    the executor's tests use too: two contexts in one process would each
    find the other's current after a switch."""
    from compositor.gl.context import shared_context

    return shared_context().ctx


@pytest.fixture(scope="session")
def runner(gl_ctx) -> ShaderRunner:
    return ShaderRunner(gl_ctx)


@pytest.fixture(autouse=True)
def _no_gl_error_leak(gl_ctx):
    """Every test starts and ends without a pending GL error (as moderngl's own tests do)."""
    assert gl_ctx.error == "GL_NO_ERROR"
    yield
    assert gl_ctx.error == "GL_NO_ERROR"
