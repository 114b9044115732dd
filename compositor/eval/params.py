"""The ``param_named`` values a compiled chain's materials start with.

The executor can set a parameter (:meth:`compositor.api.Graph.set_param`) but
does not say what it was; evaluation needs the script's values to report the
settings a result was rendered with, to start a tuning search from the
defaults and to tell whether a chain has a parameter at all (a case that sets
``cSampleCount`` does not apply to a technique without one). They are read
here from the render graph's resolved materials: a program's
``default_params`` followed by the material's program-ref params, later ones
winning, as the executor applies them.
"""
from __future__ import annotations

from typing import Any

from compositor.graph.model import RenderGraph


def _value(values: tuple[float, ...]) -> Any:
    if len(values) == 1:
        return values[0]
    return tuple(values)


def chain_params(plan: RenderGraph) -> dict[str, Any]:
    """``{uniform: value}`` of every non-sampler ``param_named`` of the live
    ``render_quad`` passes: the settings a frame of the chain is rendered with.

    A uniform that two materials set to different values (the cross
    bilateral's ``cDirection``, (1, 0) in its X pass and (0, 1) in its Y
    pass) is a per-pass constant rather than a setting and is left out, as
    is every sampler: ``param_named NAME int UNIT`` lines whose uniform is a
    sampler (the graph does not know GLSL types, so int parameters named like
    the OGRE samplers, ``s`` + capital, are taken for samplers).
    """
    out: dict[str, Any] = {}
    clashes: set[str] = set()
    for values in material_params(plan).values():
        for k, v in values.items():
            if k in out and out[k] != v:
                clashes.add(k)
            out.setdefault(k, v)
    return {k: v for k, v in out.items() if k not in clashes}


def material_params(plan: RenderGraph) -> dict[str, dict[str, Any]]:
    """``{material: {uniform: value}}``: :func:`chain_params` per material."""
    out: dict[str, dict[str, Any]] = {}
    for p in plan.live_passes:
        if p.kind != "render_quad":
            continue
        for rp in p.payload.passes:
            d = out.setdefault(rp.material.name, {})
            for prog in rp.programs.values():
                for q in prog.params:
                    if q.kind == "named" and q.name and not (
                            q.type == "int" and _looks_like_sampler(q.name)):
                        d[q.name] = _value(q.values)
    return out


def _looks_like_sampler(name: str) -> bool:
    return len(name) > 1 and name[0] == "s" and name[1].isupper()
