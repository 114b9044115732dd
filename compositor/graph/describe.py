"""The graph as data for people: a JSON-able dict and Graphviz DOT.

``compositor graph CHAIN --json`` prints :func:`describe`; ``--dot`` prints
:func:`to_dot`. Every pass and every texture surface is listed, culled ones
with the reason, and the memory figures compare what the graph allocates
(after culling and sharing) with what allocating every declared texture
would cost.
"""
from __future__ import annotations

from typing import Any

from compositor.graph.model import DEPTH, RenderGraph, Surface


def _loc(loc) -> str | None:
    return str(loc) if loc is not None and getattr(loc, "line", 0) else None


def describe(graph: RenderGraph) -> dict[str, Any]:
    passes: list[dict[str, Any]] = []
    for p in graph.passes:
        d: dict[str, Any] = {
            "name": p.name, "type": p.kind, "compositor": p.compositor, "target": p.target,
            "culled": p.culled, "reason": p.reason or None,
            "reads": [v.name for v in p.reads], "writes": [v.name for v in p.writes],
            "loc": _loc(p.loc),
        }
        if p.only_initial:
            d["only_initial"] = True
        if p.elided:
            d["elided"] = True
        if p.payload is not None:
            d.update(p.payload.describe(p))
        passes.append(d)
    for c in graph.never_emitted:
        passes.append({"name": c.name, "type": c.type, "compositor": c.compositor,
                       "target": c.target, "culled": True, "reason": c.reason,
                       "reads": [], "writes": [], "loc": _loc(c.loc)})
    textures = [_surface(s) for s in graph.surfaces]
    out = graph.output.surfaces[0]
    allocated = [s for s in graph.surfaces if s.needed and not s.texture.is_output]
    return {
        "chain": graph.chain,
        "chain_name": graph.chain_name,
        "size": list(graph.size),
        "passes": passes,
        "textures": textures,
        "memory": {
            "declared_bytes": graph.declared_bytes(),
            "allocated_bytes": graph.allocated_bytes(),
            "declared_surfaces": sum(1 for s in graph.surfaces if not s.texture.is_output),
            "allocated_surfaces": len(allocated),
            "physical_textures": len(graph.slots),
            "output_bytes": out.desc.nbytes,
        },
        "swaps": [{"source": w.source.name, "history": w.history.name, "copy": w.copy.name,
                   "slots": list(w.slots)} for w in graph.swaps],
        "culled_passes": sum(1 for p in passes if p["culled"]),
        "live_passes": sum(1 for p in passes if not p["culled"]),
        "warnings": [str(w) for w in graph.warnings],
    }


def _surface(s: Surface) -> dict[str, Any]:
    t = s.texture
    return {
        "name": s.name, "texture": t.key, "compositor": t.compositor, "scope": t.scope,
        "surface": "depth" if s.index == DEPTH else s.index,
        "size": [s.desc.width, s.desc.height], "format": s.format.name,
        "storage": s.desc.storage, "bytes": s.desc.nbytes,
        "allocated": bool(s.needed) and not t.is_output,
        "reason": s.reason or None,
        "persistent": s.persistent, "persistent_reason": s.persistent_reason or None,
        "persistence": s.persistence.name if s.persistence is not None else None,
        "segments": [{"first": g.first, "last": g.last, "slot": g.slot,
                      "versions": [v.number for v in g.versions]} for g in s.segments],
        "loc": _loc(t.loc),
    }


def _q(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_dot(graph: RenderGraph) -> str:
    """Passes as boxes, surfaces as ellipses; culled ones grey and dashed."""
    lines = ["digraph render_graph {", "  rankdir=LR;", '  node [fontname="Helvetica"];']
    for s in graph.surfaces:
        style = "" if s.needed else ', style=dashed, color=grey, fontcolor=grey'
        label = f"{s.name}\\n{s.desc}"
        if not s.needed and s.reason:
            label += f"\\n({s.reason})"
        lines.append(f"  s{s.id} [shape=ellipse, label={_q(label)}{style}];")
    for p in graph.passes:
        style = ', style=dashed, color=grey, fontcolor=grey' if p.culled else ""
        label = p.name + (f"\\n{p.label}" if p.label else "")
        if p.culled:
            label += f"\\n({p.reason})" if p.elided else f"\\n(culled: {p.reason})"
        lines.append(f"  p{p.index} [shape=box, label={_q(label)}{style}];")
        for v in p.reads:
            lines.append(f"  s{v.surface.id} -> p{p.index}"
                         f"{' [style=dashed, color=grey]' if p.culled else ''};")
        for v in p.writes:
            dash = p.culled or not v.needed
            lines.append(f"  p{p.index} -> s{v.surface.id}"
                         f"{' [style=dashed, color=grey]' if dash else ''};")
    for w in graph.swaps:
        lines.append(f"  s{w.source.id} -> s{w.history.id} "
                     f"[style=dotted, label={_q('swapped at frame end')}];")
    for i, c in enumerate(graph.never_emitted):
        lines.append(f"  n{i} [shape=box, style=dashed, color=grey, fontcolor=grey, "
                     f"label={_q(c.name + chr(92) + 'n(culled: ' + c.reason + ')')}];")
    lines.append("}")
    return "\n".join(lines) + "\n"
