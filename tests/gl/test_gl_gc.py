"""Graphs nobody holds give their GL objects back (issue 9: ten rounds of
``g = res.compile(...); g.render(scene)`` grew the process by 600 MiB)."""
from __future__ import annotations

import gc

import numpy as np
import pytest

from compositor.api import Resources
from compositor.scene.presets import load_sample

CHAIN = "SSAO/HemisphereMC/CrossBilateralFilter"
SIZE = (160, 120)


@pytest.fixture
def res(glctx):
    r = Resources.from_cfg(context=glctx)
    yield r
    r.release()


@pytest.fixture(scope="module")
def scene():
    return load_sample("cornell")


def test_unreleased_graphs_do_not_grow_gl_memory(res, scene, glctx):
    tracker = glctx.tracker
    before = tracker.texture_bytes
    seen = []
    for _ in range(10):
        g = res.compile(CHAIN, SIZE)
        g.render(scene)
        gc.collect()
        seen.append((tracker.texture_bytes, sum(tracker.counts().values())))
    # After the first rounds (pool and caches filled) each round ends where the
    # one before it did: every dropped graph was released.
    assert len(set(seen[2:])) == 1, seen
    # at most the live graph and one awaiting release
    assert seen[-1][0] - before <= 2 * (seen[0][0] - before), seen


def test_a_dropped_graph_is_released_at_the_next_compile(res, scene, glctx):
    g = res.compile(CHAIN, SIZE)
    g.render(scene)
    ex = g.executor
    del g
    gc.collect()
    assert not ex._released                   # deferred: GL is not touched from gc
    res.compile("SSAO/GBuffer,SSAO/ShowDepth", SIZE).release()
    assert ex._released


def test_a_frame_keeps_its_graph(res, scene):
    frame = res.compile(CHAIN, SIZE, keep=["mrt"]).render(scene)
    gc.collect()
    res.compile("SSAO/GBuffer,SSAO/ShowDepth", SIZE).release()    # collects the orphans
    normals = frame.texture("mrt", 0)          # two halves: the encoded normal
    assert normals.shape == (SIZE[1], SIZE[0], 2) and np.isfinite(normals).all()


def test_with_releases_at_once(res, scene):
    with res.compile(CHAIN, SIZE) as g:
        g.render(scene)
    assert g.executor._released


def test_resources_release_collects_dropped_graphs(glctx, scene):
    r = Resources.from_cfg(context=glctx)
    g = r.compile(CHAIN, SIZE)
    ex = g.executor
    del g
    gc.collect()
    r.release()
    assert ex._released
