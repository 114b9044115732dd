"""The front-end-independent steps after a front end has emitted and wired
its passes: surfaces kept for readback, cull, copy elision, lifetimes and slots."""
from __future__ import annotations

from typing import Sequence

from compositor.graph.cull import cull
from compositor.graph.elide import elide_copies
from compositor.graph.lifetimes import assign_lifetimes
from compositor.graph.model import Persistence, RenderGraph


def finish(graph: RenderGraph, keep: Sequence[str] = (), elide: bool = True) -> RenderGraph:
    """Keep ``keep`` (texture names, see :meth:`RenderGraph.texture`) for
    readback, cull from the output backwards, turn copies into histories
    into swaps (``elide``: :mod:`compositor.graph.elide`), and assign
    lifetimes and physical slots."""
    for name in keep:
        tex = graph.texture(name)
        graph.kept.add(tex.key)
        for s in tex.surfaces:
            # Overrides global_scope: a kept texture is this graph's own copy.
            s.persistence = Persistence.KEPT_FOR_READBACK
    cull(graph)
    if elide:
        elide_copies(graph)
    assign_lifetimes(graph)
    return graph
