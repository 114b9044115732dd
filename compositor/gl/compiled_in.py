"""Which uniforms a graph's passes compile in, and at which values, without GL.

:mod:`compositor.gl.prepare` compiles a pass's program with
``COMPOSITOR_SPEC_<NAME>`` defines for each uniform its sources name in
``#pragma compositor specialize`` and the pass gives a value
(:mod:`compositor.gl.specialize`). ``compositor graph`` reports the same
thing from the plan: it reads the sources and the pass's parameters as the
preparer does, so what it prints is what the executor compiles at the
scripts' values (a later ``set_param`` compiles another variant).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from compositor.defs.model import ParamDef
from compositor.errors import CompositorError
from compositor.frontend.catalog import Catalog
from compositor.frontend.payloads import ResolvedPass
from compositor.gl.programs import load_source
from compositor.gl.specialize import PREFIX, check, defines_for
from compositor.graph.model import RenderGraph

#: The stages in the order the preparer collects their parameters (the last wins).
_STAGES = ("vertex", "geometry", "tessellation_hull", "tessellation_domain", "fragment",
           "compute")


@dataclass(frozen=True)
class CompiledIn:
    """One uniform a material pass's pragma names: compiled in (``defines``)
    or left on the uniform path (``defines`` empty, ``why`` says why)."""

    uniform: str
    gltype: str
    program: str                 # the program whose stage's pragma names it
    stages: tuple[str, ...]
    values: tuple[Any, ...] | None  # what the pass gives (None: nothing)
    defines: dict[str, str]
    why: str = ""

    @property
    def literal(self) -> str | None:
        """The value as compiled in (``COMPOSITOR_SPEC_<NAME>``'s text)."""
        return self.defines.get(PREFIX + self.uniform)

    def to_json(self) -> dict[str, Any]:
        return {"uniform": self.uniform, "type": self.gltype, "program": self.program,
                "stages": list(self.stages), "compiled_in": bool(self.defines),
                "value": self.literal,
                "values": list(self.values) if self.values is not None else None,
                "defines": dict(self.defines), "why": self.why or None}

    def describe(self) -> str:
        if self.defines:
            return f"{self.uniform} = {self.literal}"
        return f"{self.uniform}: uniform ({self.why})"


def _params(catalog: Catalog, rp: ResolvedPass) -> dict[str, ParamDef]:
    """The pass's named parameters by uniform, shared ones expanded, the last stage's winning."""
    out: dict[str, ParamDef] = {}
    for stage in _STAGES:
        prog = rp.programs.get(stage)
        if prog is None:
            continue
        for p in prog.params:
            if p.kind == "shared_ref":
                shared = catalog.shared_params.get(p.name)
                for q in (shared.params if shared is not None else []):
                    if q.kind == "named":
                        out[q.name] = q
            elif p.kind == "named":
                out[p.name] = p
    return out


def compiled_in(catalog: Catalog, rp: ResolvedPass) -> list[CompiledIn]:
    """The specialised uniforms of one material pass, in pragma order."""
    types: dict[str, str] = {}
    stages_of: dict[str, list[str]] = {}
    program_of: dict[str, str] = {}
    for stage in _STAGES:
        prog = rp.programs.get(stage)
        if prog is None:
            continue
        src = load_source(catalog, prog)
        if not src.pragmas:
            continue
        for name, t in check(src.pragmas, src.uniform_types, src.program,
                             rp.material.name).items():
            types.setdefault(name, t)
            program_of.setdefault(name, src.program)
            stages_of.setdefault(name, []).append(stage)
    params = _params(catalog, rp)
    out = []
    for name, t in types.items():
        p = params.get(name)
        values = tuple(p.values) if p is not None else None
        defines = defines_for(name, t, p.values) if p is not None else {}
        why = "" if defines else ("the pass gives it no value" if p is None
                                  else "no literal holds its value")
        out.append(CompiledIn(name, t, program_of[name], tuple(stages_of[name]), values,
                              defines, why))
    return out


def graph_compiled_in(plan: RenderGraph, catalog: Catalog
                      ) -> tuple[dict[str, list[dict[str, Any]]], list[str]]:
    """pass name -> [{"pass": material pass label, **CompiledIn.to_json()}] for
    the material passes of ``plan`` whose sources specialise a uniform, and
    the problems met reading them (a source that cannot be read is the
    executor's error to raise; here it is said and the pass left out)."""
    out: dict[str, list[dict[str, Any]]] = {}
    problems: list[str] = []
    for node in plan.passes:
        for rp in getattr(node.payload, "passes", None) or []:
            if not isinstance(rp, ResolvedPass):
                continue
            try:
                found = compiled_in(catalog, rp)
            except CompositorError as exc:
                problems.append(f"pass '{node.name}' ({rp.label}): specialisation not read: "
                                f"{exc}")
                continue
            if found:
                out.setdefault(node.name, []).extend(
                    {"pass": rp.label, **c.to_json()} for c in found)
    return out, problems
