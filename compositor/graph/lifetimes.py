"""Lifetimes: segments, first and last use, and sharing of physical textures.

After culling, the needed versions of each surface are grouped into
segments (a full write starts a new one; a partial write continues the
segment of the version it draws on). Each segment gets the index of the
first and last live pass that touches it. Segments of transient surfaces
with the same :class:`TextureDesc` and disjoint lifetimes share a slot (one
physical texture): greedy first-fit over segments sorted by first use,
which uses the fewest textures for interval lifetimes. A segment that is
read by the pass that writes the next one overlaps it at that pass, so the
two get different slots: a ping-pong pair, never a feedback loop.

Persistent surfaces (global scope, kept for readback, read before written,
written only initially) keep one slot for all their versions, shared with
nothing. The output is not given a slot: the executor owns it.
"""
from __future__ import annotations

from compositor.graph.model import RenderGraph, Segment, Surface, TextureDesc


def assign_lifetimes(graph: RenderGraph) -> None:
    transient: list[Segment] = []
    slots: list[TextureDesc] = []
    persistent_slots: set[int] = set()
    for s in graph.surfaces:
        s.segments = _segments(s)
        for seg in s.segments:
            for v in seg.versions:
                v.segment = seg
        if not s.segments or s.texture.is_output:
            continue
        if s.persistent:
            slot = len(slots)
            slots.append(s.desc)
            persistent_slots.add(slot)
            for seg in s.segments:
                seg.slot = slot
                seg.intact_at_end = True
        else:
            transient.extend(s.segments)

    # Greedy first-fit by first use: slot -> last pass index using it.
    busy_until: dict[int, int] = {}
    last_in_slot: dict[int, Segment] = {}
    for seg in sorted(transient, key=lambda g: (g.first, g.surface.id)):
        slot = next((i for i, d in enumerate(slots)
                     if i not in persistent_slots and d == seg.desc
                     and busy_until[i] < seg.first), None)
        if slot is None:
            slot = len(slots)
            slots.append(seg.desc)
        seg.slot = slot
        busy_until[slot] = seg.last
        last_in_slot[slot] = seg
    for seg in last_in_slot.values():
        seg.intact_at_end = True
    graph.slots = slots
    graph.persistent_slots = persistent_slots


def _segments(s: Surface) -> list[Segment]:
    if not s.needed:
        return []
    needed = [v for v in s.versions if v.needed]
    if s.persistent or s.texture.is_output:
        segs = [Segment(s, needed)] if needed else []
    else:
        segs: list[Segment] = []
        by_version: dict[int, Segment] = {}
        for v in needed:
            if v.base is not None and v.base.number in by_version:
                seg = by_version[v.base.number]
                seg.versions.append(v)
            else:
                seg = Segment(s, [v])
                segs.append(seg)
            by_version[v.number] = seg
    for seg in segs:
        uses = []
        for v in seg.versions:
            if v.writer is not None and not v.writer.culled:
                uses.append(v.writer.index)
            uses.extend(r.index for r in v.readers if not r.culled)
        if uses:
            seg.first, seg.last = min(uses), max(uses)
        else:
            seg.first = seg.last = 0
    return segs
