"""Declaring what a pass reads and writes: the versions of surfaces.

A front end calls :func:`start_versions` once every surface exists, then,
for each pass in order, :func:`read` and :func:`write`, in the order the
pass touches them: a read of a surface the same pass then writes reads the
version before the write, which is how a pass that samples its own target
is told apart from a feedback loop.
"""
from __future__ import annotations

from compositor.graph.model import PassNode, RenderGraph, Surface, Version


def start_versions(graph: RenderGraph) -> None:
    """Every surface at frame start: version 0 only."""
    for s in graph.surfaces:
        s.versions = [Version(s, 0)]


def read(p: PassNode, s: Surface) -> Version:
    """``p`` reads the current version of ``s``."""
    v = s.current()
    if p not in v.readers:
        v.readers.append(p)
    if v not in p.reads:
        p.reads.append(v)
    return v


def write(p: PassNode, s: Surface, partial: bool) -> Version:
    """``p`` writes a new version of ``s``; ``partial``: drawn on top of the
    current one (which it then depends on) rather than replacing every texel."""
    prev = s.current()
    v = Version(s, len(s.versions), writer=p, base=prev if partial else None)
    s.versions.append(v)
    p.writes.append(v)
    return v
