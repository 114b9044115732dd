"""From compiled script objects to definitions: one translator per class.

The compiler hands over the top-level objects of a script (imports,
inheritance and variables resolved, abstract objects left out); this module
sends each to the translator of its class and collects what they make.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from compositor.defs.chain import translate_chain
from compositor.defs.compositor import translate_compositor
from compositor.defs.keywords import Ctx
from compositor.defs.material import translate_material
from compositor.defs.model import (ChainDef, CompositorDef, GpuProgramDef, MaterialDef,
                                   SamplerDef, SharedParamsDef, UnknownObjectDef)
from compositor.defs.program import PROGRAM_CLASSES, translate_program, translate_shared_params
from compositor.defs.sampler import translate_sampler
from compositor.script.nodes import Node, Obj, Prop
from compositor.script.report import did_you_mean, show


@dataclass
class Definitions:
    """Everything one script defines, in script order (duplicates included:
    the loader reports them once it sees the whole group)."""

    materials: list[MaterialDef] = field(default_factory=list)
    compositors: list[CompositorDef] = field(default_factory=list)
    programs: list[GpuProgramDef] = field(default_factory=list)
    shared_params: list[SharedParamsDef] = field(default_factory=list)
    samplers: list[SamplerDef] = field(default_factory=list)
    chains: list[ChainDef] = field(default_factory=list)
    unknown: list[UnknownObjectDef] = field(default_factory=list)


_TOP: dict[str, tuple[str, Callable[[Obj, Ctx], object]]] = {
    "material": ("materials", translate_material),
    "compositor": ("compositors", translate_compositor),
    "chain": ("chains", translate_chain),
    "shared_params": ("shared_params", translate_shared_params),
    "sampler": ("samplers", translate_sampler),
    **{cls: ("programs", translate_program) for cls in PROGRAM_CLASSES},
}

#: Classes that exist, but only inside another object.
_NESTED = {"technique": "a material or compositor", "pass": "a technique or target",
           "texture_unit": "a pass", "target": "a compositor technique",
           "target_output": "a compositor technique", "default_params": "a program",
           "vertex_program_ref": "a pass", "fragment_program_ref": "a pass"}

TOP_LEVEL_CLASSES = tuple(_TOP)


def translate(nodes: list[Node], ctx: Ctx) -> Definitions:
    out = Definitions()
    ctx.out = out
    for node in nodes:
        if isinstance(node, Prop):
            key = node.key.value
            if key in _TOP or key in _NESTED:
                words = show(" ".join([key] + [v.value for v in node.values]), 60)
                ctx.error(node, f"expected '{{' after object header '{words}'")
            else:
                ctx.error(node, f"unexpected property '{show(key)}' at the top level of a "
                                f"script; expected an object (material, compositor, chain, "
                                f"vertex_program, ...)"
                          + did_you_mean(key, list(_TOP) + ["import", "set"]))
            continue
        entry = _TOP.get(node.cls)
        if entry is None:
            if node.cls in _NESTED:
                ctx.error(node, f"'{node.cls}' belongs inside {_NESTED[node.cls]}, not at the "
                                f"top level of a script")
            else:
                ctx.unknown_object(node, "a script", _TOP)
            continue
        attr, fn = entry
        made = fn(node, ctx)
        if made is not None:
            getattr(out, attr).append(made)
    return out
