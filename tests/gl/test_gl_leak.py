"""Leak test: 1,000 frames and 100 graph rebuilds leave the number of live GL
objects and the texture bytes where they started, in our books and for the
driver (glIs* over every name handed out)."""
from __future__ import annotations

import numpy as np
from graph_defs import (clear, compositor, material, output, quad, ref, scene_pass,
                        simple_scene, target, tex, unit)

KINDS = ("texture", "buffer", "framebuffer", "vertex_array", "program", "sampler")


def driver_counts(glctx) -> dict[str, int]:
    """Live names of each kind for the driver, up past every name we hold
    (GL hands out fresh, higher names rather than reusing freed ones)."""
    upto = max(getattr(o, "glo", 0) or 0 for _, o, _ in glctx.tracker._live.values()) + 500
    return {k: glctx.raw.count_names(k, upto) for k in KINDS}


def chain_defs(tmp_path):
    from PIL import Image
    Image.fromarray(np.full((4, 4, 4), 200, np.uint8)).save(tmp_path / "noise.png")
    noisy = material("T/Noisy", "T/Add_fp", unit(), unit("noise.png"))
    gbuf = compositor("G", target("mrt", clear(), scene_pass(), scheme="GBuffer"),
                      textures=[tex("mrt", "PF_FLOAT32_RGBA", "PF_FLOAT16_RGBA", scope="chain")])
    work = compositor("W", target("a", quad("T/Copy", (0, "mrt", 1))),
                      target("b", quad("T/BlurX", (0, "a"))),
                      target("b", quad("T/BlurX", (0, "b"))),          # ping-pong
                      target("half", quad("T/Noisy", (0, "b"))),
                      target("unused", quad("T/Fill")),
                      output(quad("T/Copy", (0, "half"))),
                      textures=[tex("a"), tex("b"), tex("half", scale=0.5), tex("unused")],
                      refs=[ref("mrt", "G", "mrt")])
    return noisy, gbuf, work


def test_frames_and_rebuilds_leak_nothing(make_resources, glctx, tmp_path):
    res = make_resources(*chain_defs(tmp_path), locations=[tmp_path],
                         scheme_materials={"GBuffer": "T/GBuffer"})
    scene = simple_scene()
    tracker = glctx.tracker
    graph = res.compile(["G", "W"], (32, 24), timing="off")
    first = graph.render(scene).image
    assert np.isfinite(first).all() and first.max() > 0

    start = tracker.counts()
    start_bytes = tracker.texture_bytes
    start_pool = (res.caches.pool.live, res.caches.pool.live_bytes)
    start_driver = driver_counts(glctx)
    compiled = res.caches.programs.compiled

    for _ in range(1000):
        graph.render(scene, finish=False)
    glctx.ctx.finish()
    assert tracker.counts() == start
    assert tracker.texture_bytes == start_bytes

    for i in range(100):
        if i % 2:
            graph.rebuild()
        else:
            graph.release()
            graph = res.compile(["G", "W"], (32, 24), timing="off")
        graph.render(scene)
    np.testing.assert_array_equal(graph.render(scene).image, first)

    assert tracker.counts() == start
    assert tracker.texture_bytes == start_bytes
    assert (res.caches.pool.live, res.caches.pool.live_bytes) == start_pool
    assert res.caches.programs.compiled == compiled      # rebuilds compiled nothing
    assert tracker.cross_check(glctx.raw) == []
    assert driver_counts(glctx) == start_driver
    graph.release()


def test_releasing_everything_returns_to_zero(make_resources, glctx, tmp_path):
    before = glctx.tracker.counts()
    res = make_resources(*chain_defs(tmp_path), locations=[tmp_path],
                         scheme_materials={"GBuffer": "T/GBuffer"})
    g = res.compile(["G", "W"], (16, 16), timing="query")
    g.render(simple_scene())
    g.rebuild(size=(20, 12))
    g.render(simple_scene())
    res.release()
    after = glctx.tracker.counts()
    # Query objects cannot be deleted with moderngl 5.13; they are recycled.
    assert {k: v for k, v in after.items() if k != "query"} == \
        {k: v for k, v in before.items() if k != "query"}
    assert glctx.tracker.cross_check(glctx.raw) == []


def test_failed_rebuild_keeps_the_old_graph_running(make_resources, glctx, tmp_path):
    noisy, gbuf, work = chain_defs(tmp_path)
    res = make_resources(noisy, gbuf, work, locations=[tmp_path],
                         scheme_materials={"GBuffer": "T/GBuffer"})
    scene = simple_scene()
    with res.compile(["G", "W"], (16, 16)) as g:
        good = g.render(scene).image.copy()
        # Break a material the chain uses, as a bad edit would.
        res.catalog.materials["T/Noisy"] = material("T/Noisy", "T/Missing_fp", unit(), unit())
        import pytest

        from compositor.errors import GraphError
        with pytest.raises(GraphError, match="T/Missing_fp"):
            g.rebuild()
        np.testing.assert_array_equal(g.render(scene).image, good)
        res.catalog.materials["T/Noisy"] = noisy
        g.rebuild()
        np.testing.assert_array_equal(g.render(scene).image, good)
