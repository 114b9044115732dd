"""The frame-graph core on its own: passes of any kind with a payload of
the caller's, reads and writes declared through graph.access, then keep,
cull and lifetimes (graph.compile), and describe. No front end, no
definitions: what a second front end would have to work with."""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import pytest

from compositor.graph import (OUTPUT, LogicalTexture, PassNode, Persistence, PixelFormat,
                              RenderGraph, describe, finish, to_dot)
from compositor.graph.access import read, start_versions, write
from compositor.graph.textures import SurfaceFactory

RGBA8 = PixelFormat("rgba8", 4, "rgba8", 4, "f1", 4)


@dataclass
class Toy:
    """A payload the graph knows nothing about."""

    what: str

    def describe(self, node: PassNode) -> dict:
        return {"toy": self.what, "mrt": node.mrt_mask}


class Builder:
    """A minimal front end: textures and passes made by hand."""

    def __init__(self) -> None:
        self.factory = SurfaceFactory()
        self.textures: list[LogicalTexture] = []
        self.passes: list[PassNode] = []
        self.output = self.texture(OUTPUT, scope="output")

    def texture(self, key: str, scope: str = "local", surfaces: int = 1) -> LogicalTexture:
        tex = LogicalTexture(key, key, "toy", scope, 8, 8)
        for i in range(surfaces):
            tex.surfaces.append(self.factory.make(tex, i, RGBA8))
        self.textures.append(tex)
        return tex

    def pass_(self, kind: str, into: LogicalTexture, what: str = "") -> PassNode:
        p = PassNode(len(self.passes), f"{kind}#{len(self.passes)}", kind, "toy", into.key,
                     into, Toy(what), label=what)
        self.passes.append(p)
        return p

    def graph(self) -> RenderGraph:
        g = RenderGraph(["toy"], "toy", (8, 8), [], self.textures, self.factory.surfaces,
                        self.passes, self.output)
        start_versions(g)
        return g


def test_a_graph_of_any_kinds_is_culled_and_shares_textures():
    b = Builder()
    a, c, unused = b.texture("a"), b.texture("c"), b.texture("unused")
    fill_a = b.pass_("compute", a, "noise")
    fill_c = b.pass_("compute", c, "blur")
    waste = b.pass_("stencil", unused)
    final = b.pass_("blit", b.output, "present")
    g = b.graph()
    write(fill_a, a.surfaces[0], partial=False)
    read(fill_c, a.surfaces[0])
    write(fill_c, c.surfaces[0], partial=False)
    write(waste, unused.surfaces[0], partial=False)
    read(final, c.surfaces[0])
    write(final, b.output.surfaces[0], partial=False)
    finish(g)
    assert [p.culled for p in g.passes] == [False, False, True, False]
    assert waste.reason == "nothing reads what it writes to unused"
    assert not unused.surfaces[0].needed
    # a and c overlap at fill_c (read a, write c): two textures; nothing persists.
    assert a.surfaces[0].segments[0].slot != c.surfaces[0].segments[0].slot
    assert len(g.slots) == 2 and not any(s.persistent for s in g.surfaces)
    d = describe(g)
    assert d["passes"][0]["type"] == "compute" and d["passes"][0]["toy"] == "noise"
    assert d["passes"][2]["culled"] and d["passes"][2]["reason"] == waste.reason
    assert "present" in to_dot(g)


def test_persistence_is_decided_on_the_enum():
    b = Builder()
    history = b.texture("history")
    shared = b.texture("shared", scope="global")
    kept = b.texture("kept")
    first = b.pass_("accumulate", history)
    fill_shared = b.pass_("fill", shared)
    fill_kept = b.pass_("fill", kept)
    out = b.pass_("blit", b.output)
    g = b.graph()
    for s in shared.surfaces:
        s.persist(Persistence.GLOBAL_SCOPE)
    read(first, history.surfaces[0])                  # last frame's content
    write(first, history.surfaces[0], partial=True)
    write(fill_shared, shared.surfaces[0], partial=False)
    write(fill_kept, kept.surfaces[0], partial=False)
    read(out, history.surfaces[0])
    write(out, b.output.surfaces[0], partial=False)
    finish(g, keep=["kept"])
    assert history.surfaces[0].persistence is Persistence.READ_BEFORE_WRITE
    assert "previous frame" in history.surfaces[0].persistent_reason
    # Sinks: nothing in the frame reads them, someone outside the graph does.
    assert not fill_shared.culled and not fill_kept.culled
    assert shared.surfaces[0].persistence is Persistence.GLOBAL_SCOPE
    assert kept.surfaces[0].persistence is Persistence.KEPT_FOR_READBACK
    assert {s.segments[0].slot for s in g.surfaces if s.persistent} <= g.persistent_slots
    rows = {t["name"]: t for t in describe(g)["textures"]}
    assert rows["kept"]["persistent_reason"] == "kept for readback"
    assert rows["shared"]["persistent_reason"] == Persistence.GLOBAL_SCOPE.message
    assert rows["history"]["persistence"] == "READ_BEFORE_WRITE"


def test_the_first_reason_to_persist_is_kept():
    b = Builder()
    t = b.texture("t")
    b.graph()
    t.surfaces[0].persist(Persistence.GLOBAL_SCOPE)
    t.surfaces[0].persist(Persistence.ONLY_INITIAL)
    assert t.surfaces[0].persistence is Persistence.GLOBAL_SCOPE
    assert [p for p in Persistence if p.is_sink] == [Persistence.KEPT_FOR_READBACK,
                                                     Persistence.GLOBAL_SCOPE]


def test_mrt_mask_says_which_written_surfaces_are_needed():
    b = Builder()
    gbuf = b.texture("gbuf", surfaces=3)
    fill = b.pass_("draw", gbuf)
    out = b.pass_("blit", b.output)
    g = b.graph()
    for s in gbuf.surfaces:
        write(fill, s, partial=True)
    read(out, gbuf.surfaces[2])
    write(out, b.output.surfaces[0], partial=False)
    finish(g)
    assert fill.mrt_mask == 0b100
    assert [s.needed for s in gbuf.surfaces] == [False, False, True]
    assert describe(g)["passes"][0]["mrt"] == 0b100


def test_moved_names_are_deprecated_aliases_of_the_front_end():
    import compositor.frontend as frontend
    import compositor.graph as graph
    with pytest.warns(DeprecationWarning, match="compositor.frontend.Catalog"):
        assert graph.Catalog is frontend.Catalog
    with pytest.warns(DeprecationWarning):
        assert graph.build_graph is frontend.build_graph
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(AttributeError):
            graph.NoSuchThing
