"""Copy elision: a history kept by copying becomes a pair of textures that trade places.

A temporal pass reads last frame's content of a surface H (READ_BEFORE_WRITE,
so the graph keeps it), writes this frame's into T, and a third pass copies T
into H for the next frame: OGRE's scripts have no other way (OGRE's Motion
Blur copies its sum back so). Where the copy is a plain copy, nothing needs H's
new content until the next frame, so the copy can be left out and T's texture
handed to H at frame end instead (Filament's history ping-pong): the executor
swaps the two surfaces' physical textures between frames
(:mod:`compositor.gl.executor`), which costs nothing, while the copy costs a
full-screen pass.

That a pass is a copy is a front end's fact (:attr:`PassNode.copy_of`: the
OGRE front end reads it from the fragment shader's ``#pragma compositor copy
SAMPLER``, :mod:`compositor.frontend.copies`); whether the graph may drop it is
this module's, from the versions alone. A copy of version ``src`` of T into H is
elided when

- H is READ_BEFORE_WRITE and nothing else: kept for readback or global_scope,
  someone outside the graph reads it between frames, from its own texture;
- the copy is H's only write of the frame and no live pass reads what it
  writes (the next frame's read of version 0 is what the swap serves);
- T is an ordinary transient surface (no persistence of its own: its texture
  is H's next frame, so T's own content must not be needed from frame to
  frame), of H's size and storage, and ``src`` is its last version: nothing
  overwrites T after the copy read it;
- T's content this frame does not depend on its content at frame start
  (``src``'s partial writes never reach version 0): after a swap T's texture
  holds last frame's history, which a full write must replace;
- neither the copy nor a writer of T runs only on the first frame.

What else the copy read stays needed (culled passes' inputs are not culled
again): a copy reads its source, so there is nothing else to speak of.

T then persists (:attr:`Persistence.SWAPPED`): it gets a texture of its own,
shared with nothing, since its content must survive until the frame ends.
"""
from __future__ import annotations

from compositor.graph.model import DEPTH, PassNode, Persistence, RenderGraph, Swap, Version


def elide_copies(graph: RenderGraph) -> None:
    """Turn every elidable copy into a :class:`Swap` (after cull, before
    lifetimes): the copy pass is culled with the swap as its reason."""
    taken: set[int] = set()
    for p in graph.passes:
        if p.culled or p.copy_of is None:
            continue
        dst = _elidable(p, taken)
        if dst is None:
            continue
        src = p.copy_of
        swap = Swap(src.surface, dst.surface, p)
        taken.update((src.surface.id, dst.surface.id))
        p.culled = True
        p.elided = True
        p.reason = swap.describe()
        dst.needed = False
        src.surface.persist(Persistence.SWAPPED)
        graph.swaps.append(swap)


def _elidable(p: PassNode, taken: set[int]) -> Version | None:
    src = p.copy_of
    colour = [v for v in p.writes if not v.surface.is_depth]
    if len(colour) != 1 or len(p.writes) != 1 or src not in p.reads or p.only_initial \
            or not src.needed:
        return None
    dst = colour[0]
    h, t = dst.surface, src.surface
    if h.persistence is not Persistence.READ_BEFORE_WRITE or h.texture.is_output:
        return None
    if h.current() is not dst or len(h.versions) != 2 or any(not r.culled for r in dst.readers):
        return None
    if t is h or t.persistence is not None or t.texture.is_output or t.index == DEPTH:
        return None
    if t.desc != h.desc or t.format != h.format or t.current() is not src:
        return None
    if t.id in taken or h.id in taken:
        return None
    v = src
    while v is not None:
        if v.number == 0 or v.writer is None or v.writer.only_initial:
            return None
        v = v.base
    return dst
