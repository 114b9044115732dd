"""Culling: keep exactly what the output needs, from the output backwards.

The sinks are the final versions of the output's surfaces, of kept textures
(readback) and of global_scope textures (other chains may read them). A
needed version makes its writer pass needed, a needed pass makes every
version it reads needed, and a needed partial write makes the version it was
drawn on needed. A version 0 that is needed is last frame's content, so the
surface's final version becomes a sink too and the surface must persist from
frame to frame; this is iterated to a fixed point.

Everything left is culled with a reason: passes are not run and surfaces
never allocated. A pass may be needed for one surface it writes and not for
another (a G-buffer whose normals nobody samples): then only the needed
surfaces are allocated, and the pass's ``mrt_mask`` says which.
"""
from __future__ import annotations

from compositor.graph.model import Persistence, PassNode, RenderGraph, Surface, Version


def cull(graph: RenderGraph) -> None:
    live: set[int] = set()
    stack: list[Version] = []

    def need(v: Version) -> None:
        if not v.needed:
            v.needed = True
            stack.append(v)

    for s in graph.output.surfaces:
        need(s.current())
    for s in graph.surfaces:
        if s.persistence is not None and s.persistence.is_sink:
            need(s.current())

    while True:
        while stack:
            v = stack.pop()
            v.surface.needed = True
            if v.base is not None:
                need(v.base)
            p = v.writer
            if p is not None and p.index not in live:
                live.add(p.index)
                for r in p.reads:
                    need(r)
        # Needed content from before the frame: last frame's final version.
        changed = False
        for s in graph.surfaces:
            v0 = s.versions[0]
            if v0.needed and len(s.versions) > 1 and not s.current().needed:
                need(s.current())
                changed = True
            if v0.needed and not s.texture.is_output:
                s.persist(Persistence.READ_BEFORE_WRITE)
        if not changed:
            break

    for p in graph.passes:
        p.culled = p.index not in live
    for p in graph.passes:
        if p.culled:
            p.reason = _pass_reason(p)
        elif p.only_initial:
            for v in p.writes:
                if v.needed:
                    v.surface.persist(Persistence.ONLY_INITIAL)

    for s in graph.surfaces:
        if not s.needed:
            s.reason = _surface_reason(s)


def _pass_reason(p: PassNode) -> str:
    readers = [r for v in p.writes for r in v.readers]
    targets = sorted({v.surface.texture.key for v in p.writes}) or [p.target]
    if not p.writes and p.kind == "compute":
        return "stores into no image (no texture_unit with unordered_access_mip and an input)"
    if not p.writes:
        return f"writes nothing that exists ({', '.join(targets)} has no such buffers)"
    if not readers:
        return f"nothing reads what it writes to {', '.join(targets)}"
    if all(r.culled for r in readers):
        names = ", ".join(sorted({r.name for r in readers}))
        return f"only culled passes read its result ({names})"
    return "its result is overwritten before anything needed reads it"


def _surface_reason(s: Surface) -> str:
    written = len(s.versions) > 1
    read_by = [r for v in s.versions for r in v.readers]
    if s.texture.is_output:
        return "output"
    if not written and not read_by:
        return "never used by any pass of the frame"
    if s.index >= 0 and len(s.texture.surfaces) > 1 and not any(
            not r.culled for r in read_by):
        if read_by:
            return f"MRT surface {s.index}: only culled passes sample it"
        return f"MRT surface {s.index}: no pass samples it"
    if s.is_depth:
        return "depth buffer of a target whose passes are all culled"
    if not read_by:
        return "written but never read"
    return "only culled passes use it"
