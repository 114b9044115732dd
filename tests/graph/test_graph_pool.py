"""The texture pool (no GL: handles are plain objects), chains and formats."""
from __future__ import annotations

import pytest

from compositor.errors import GraphError
from compositor.graph.model import TextureDesc
from compositor.frontend.pixelformat import UnknownFormat, lookup
from compositor.graph.pool import TexturePool

A = TextureDesc(64, 64, "rgba8", 4)
B = TextureDesc(32, 32, "rgba32f", 16)


class Handles:
    def __init__(self):
        self.live = set()
        self.n = 0

    def create(self, desc):
        self.n += 1
        h = (desc, self.n)
        self.live.add(h)
        return h

    def destroy(self, h):
        self.live.remove(h)


def pool(keep=2):
    h = Handles()
    return TexturePool(h.create, h.destroy, keep_generations=keep), h


def test_released_textures_are_reused_by_description():
    p, h = pool()
    first = p.acquire("g1", [A, A, B])
    p.release("g1")
    second = p.acquire("g2", [B, A, A])
    assert sorted(map(str, first)) == sorted(map(str, second))
    assert p.created == 3 and len(h.live) == 3


def test_leased_textures_are_not_shared_between_owners():
    p, _ = pool()
    a = p.acquire("g1", [A])
    b = p.acquire("g2", [A])
    assert a != b and p.live == 2
    with pytest.raises(ValueError):
        p.acquire("g1", [A])


def test_idle_textures_are_trimmed_after_some_generations():
    p, h = pool(keep=1)
    p.acquire("g1", [A])
    p.release("g1")
    p.acquire("g2", [B])          # generation 2: A idle 1 -> kept
    assert p.live == 2
    p.release("g2")
    p.acquire("g3", [B])          # generation 3: A idle 2 -> destroyed
    assert p.live == 1 and p.destroyed == 1 and len(h.live) == 1
    p.release("g3")
    assert p.trim(everything=True) == 1 and not h.live


def test_rebuild_borrows_from_the_graph_it_replaces():
    p, _ = pool()
    old = p.acquire("old", [A, B])
    new = p.acquire("new", [A, B], borrow_from="old")
    assert new == old and p.live == 2          # no new memory for a rebuild
    p.commit("new")
    p.release("old")
    assert p.leased_bytes == A.nbytes + B.nbytes
    p.release("new")
    assert p.free == 2


def test_failed_rebuild_gives_borrowed_textures_back():
    p, _ = pool()
    old = p.acquire("old", [A, B])
    p.acquire("new", [A, A, B], borrow_from="old")
    assert p.live == 3
    p.release("new")                            # the rebuild failed
    again = p.acquire("other", [A])             # the extra A is free now
    assert again[0] not in old
    assert p.leased_bytes == 2 * A.nbytes + B.nbytes


def test_pixel_formats():
    assert lookup("PF_BYTE_RGBA").storage == lookup("PF_A8R8G8B8").storage == "rgba8"
    assert lookup("pf_float32_rgba").bytes_per_texel == 16
    # three channels are stored as four
    assert lookup("PF_FLOAT16_RGB").components == 4 and lookup("PF_FLOAT16_RGB").channels == 3
    assert lookup("PF_L8").storage == "r8/RRR1"
    assert lookup("PF_DEPTH24_STENCIL8").depth
    with pytest.raises(UnknownFormat, match="cannot be a render target"):
        lookup("PF_BC7_UNORM")
    with pytest.raises(UnknownFormat, match="unknown pixel format"):
        lookup("PF_NOTHING")


def test_chain_spec_toggles():
    from graph_defs import compositor, library, output, quad

    from compositor.frontend import Catalog, chain_spec
    cat = Catalog(library(compositor("A", output(quad("T/Gradient"))),
                          compositor("B", output(quad("T/Fill")))))
    spec = chain_spec("A, B", cat)
    assert spec.enabled == ["A", "B"]
    assert spec.with_enabled("B", False).enabled == ["A"]
    with pytest.raises(GraphError, match="not in chain"):
        spec.with_enabled("C", True)
    with pytest.raises(GraphError, match="empty compositor name"):
        chain_spec("A,,B", cat)
