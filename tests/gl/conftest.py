"""Fixtures of the executor tests: one shared EGL context, GL error checks
around every test, and resources made from Python definitions."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

# The definition builders live beside the graph tests.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "graph"))

from graph_defs import LOCATIONS, library  # noqa: E402

from compositor.api import Resources  # noqa: E402
from compositor.gl.context import shared_context  # noqa: E402


@pytest.fixture(scope="session")
def glctx():
    return shared_context()


@pytest.fixture(autouse=True)
def gl_clean(glctx):
    """Every test starts and ends with no GL error (moderngl's own tests do this)."""
    assert glctx.ctx.error == "GL_NO_ERROR"
    yield
    assert glctx.ctx.error == "GL_NO_ERROR"


@pytest.fixture
def make_resources(glctx):
    made = []

    def make(*defs, locations=(), **kw):
        res = Resources.from_library(library(*defs), list(LOCATIONS) + list(locations),
                                     context=glctx, **kw)
        made.append(res)
        return res
    yield make
    for res in made:
        res.release()
