"""The parameters a graph's materials set, as the panel lists them.

For every ``param_named`` uniform the graph accepts in
:meth:`~compositor.api.Graph.set_param` (its materials' constants, samplers
left out), :func:`graph_params` finds the script's value (the program's
``default_params``, then the material's program reference: the later one
wins, as OGRE applies them), its type, the materials that set it, and the
slider to show: the range, units and label the scripts declare in a ``//!``
comment (:mod:`compositor.defs.slider`; within a pass the latest declaration
wins, so a material that only changes the value keeps its program's slider;
across passes the first in the chain's order), a range
guessed from the value for a parameter nobody declared. Nothing here knows
the SSAO sample. Rows come in the order the chain runs its passes.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Iterable

from compositor.errors import CompositorError
from compositor.frontend.catalog import Catalog
from compositor.frontend.payloads import ResolvedPass
from compositor.graph.model import RenderGraph
from compositor.viewer.deps import scene_materials
from compositor.defs.slider import ParamSpec, SliderDef, spec_for

if TYPE_CHECKING:
    from compositor.scene.model import Scene


@dataclass
class ParamInfo:
    uniform: str
    type: str                           # "float", "float3", "int", ...
    default: Any                        # the scripts' value: float, int or tuple
    spec: ParamSpec
    materials: list[str] = field(default_factory=list)
    #: The compositors whose passes use those materials (the panel's headings).
    compositors: list[str] = field(default_factory=list)

    @property
    def group(self) -> str:
        """The panel's heading: compositor and material of the passes using it."""
        where = ", ".join(self.compositors) if self.compositors else ""
        what = ", ".join(self.materials)
        return f"{where}: {what}" if where and what and where != what else (where or what)

    @property
    def components(self) -> int:
        return len(self.default) if isinstance(self.default, tuple) else 1

    @property
    def is_int(self) -> bool:
        return self.type.startswith("int") or self.type.startswith("uint")


def _value(values: tuple) -> Any:
    if len(values) == 1:
        return values[0]
    return tuple(values)


def _passes(plan: RenderGraph, catalog: Catalog, scene: "Scene | None"
            ) -> Iterable[tuple[str, ResolvedPass]]:
    for p in plan.live_passes:
        if p.kind == "render_quad":
            for rp in p.payload.passes:
                yield p.compositor, rp
        if p.kind == "render_scene" and scene is not None:
            for material in sorted(scene_materials(catalog, scene, p)):
                try:
                    for rp in p.payload.materials.passes(material):
                        yield p.compositor, rp
                except CompositorError:
                    continue


def graph_params(plan: RenderGraph, catalog: Catalog, accepted: Iterable[str],
                 scene: "Scene | None" = None) -> list[ParamInfo]:
    """The panel's rows for a graph; ``accepted``: the graph's ``params``.

    A uniform that every material setting it gives the same value gets one
    row (its plain name: one slider for all, as the OGRE sample shares a
    slider between techniques); one that materials set to different values
    (the X and Y passes of a separable filter: ``cDirection``) gets a row per
    material, named ``material:uniform``, so no slider flattens them.
    """
    accepted = {n for n in accepted if ":" not in n}
    seen: dict[str, list[tuple[str, str, Any, str]]] = {}
    sliders: dict[str, SliderDef] = {}
    for compositor, rp in _passes(plan, catalog, scene):
        for prog in rp.programs.values():
            last: dict[str, Any] = {}
            declared: dict[str, SliderDef] = {}
            for p in prog.params:
                if p.kind == "named" and p.name in accepted:
                    last[p.name] = p
                    if p.slider is not None:
                        declared[p.name] = p.slider
            for name, d in declared.items():
                # Across passes the first that declares one decides (the chain's order).
                sliders.setdefault(name, d)
            for name, p in last.items():
                entry = (rp.material.name, compositor, _value(tuple(p.values)), p.type or "float")
                if entry not in seen.setdefault(name, []):
                    seen[name].append(entry)
    rows = []
    for name, entries in seen.items():
        values = {repr(e[2]) for e in entries}
        slider = sliders.get(name)
        if len(values) == 1:
            material, compositor, value, type_ = entries[0]
            info = ParamInfo(name, type_, value, spec_for(name, value, slider))
            for m, c, _, _ in entries:
                if m not in info.materials:
                    info.materials.append(m)
                if c not in info.compositors:
                    info.compositors.append(c)
            rows.append(info)
        else:
            for material, compositor, value, type_ in entries:
                rows.append(ParamInfo(f"{material}:{name}", type_, value,
                                      spec_for(name, value, slider), [material], [compositor]))
    return rows


def defaults(rows: Iterable[ParamInfo]) -> dict[str, Any]:
    """uniform -> the scripts' value, for "reset parameters"."""
    return {r.uniform: r.default for r in rows}
