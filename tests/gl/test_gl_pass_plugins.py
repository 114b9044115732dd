"""Pass types as plug-ins: a pass kind the executor has never heard of runs
once a recorder is registered for it, with no executor edit."""
from __future__ import annotations

import numpy as np
import pytest
from graph_defs import clear, compositor, output

from compositor.errors import GraphError
from compositor.gl import passes
from compositor.gl.executor import Executor
from compositor.gl.passes.registry import Record, pass_kind


def _toy_graph(res, kind: str):
    g = res.plan(["A"], (6, 4))
    (node,) = [p for p in g.live_passes if p.compositor == "A"]
    node.kind = kind
    return g, node


@pytest.fixture
def toy_kind():
    """A pass type that fills what it writes with a colour a frame-number
    counter makes (so the test sees the closure run every frame)."""
    kind = "toy_fill"
    runs = []

    def record(p, pc):
        f, colour, _ = pc.framebuffers.for_pass(p)

        def run() -> None:
            runs.append(pc.frame.frame_number)
            f.set_masks(((True,) * 4, False))
            f.fbo.clear(0.25, 0.5, 0.125 * (1 + pc.frame.frame_number), 1.0)
        return Record(p, run)

    passes.register(kind, record)
    yield kind, runs
    passes.unregister(kind)


def test_a_registered_pass_kind_runs_without_an_executor_edit(make_resources, toy_kind):
    kind, runs = toy_kind
    res = make_resources(compositor("A", output(clear((1.0, 0.0, 0.0, 1.0)))))
    graph, node = _toy_graph(res, kind)
    assert pass_kind(node) == kind and node.payload is not None    # a clear's payload
    ex = Executor(res.context, graph, res.catalog, res.caches)
    try:
        first = ex.render().image
        second = ex.render().image
        stats = ex.render().stats
    finally:
        ex.release()
    assert runs == [0, 1, 2]
    np.testing.assert_allclose(first, np.broadcast_to([0.25, 0.5, 0.125, 1.0], first.shape))
    np.testing.assert_allclose(second[..., 2], 0.25)
    assert stats["passes"][node.name]["cpu_ms"] >= 0.0


def test_an_unknown_pass_kind_is_an_error_naming_the_pass(make_resources):
    res = make_resources(compositor("A", output(clear((1.0, 0.0, 0.0, 1.0)))))
    graph, node = _toy_graph(res, "no_such_kind")
    with pytest.raises(GraphError, match=r"pass 'A:output#0:clear': no recorder for pass type "
                                         r"'no_such_kind' \(this executor runs .*render_quad"):
        Executor(res.context, graph, res.catalog, res.caches)


def test_a_kind_cannot_be_claimed_twice(toy_kind):
    kind, _ = toy_kind
    with pytest.raises(ValueError, match="already has a recorder"):
        passes.register(kind, lambda p, pc: Record(p, lambda: None))
    assert kind in passes.kinds() and {"clear", "render_scene", "render_quad"} <= set(
        passes.kinds())
