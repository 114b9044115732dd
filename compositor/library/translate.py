"""From compiled script objects to definitions: one translator per kind.

The compiler hands over the top-level objects of a script (imports,
inheritance and variables resolved, abstract objects left out); this module
sends each to the translator of its kind in the registry
(:mod:`compositor.library.kinds`) and collects what they make.
"""
from __future__ import annotations

from typing import Any

from compositor.defs.keywords import Ctx
from compositor.library.kinds import KINDS, kind_of_class, top_level_classes
from compositor.script.nodes import Node, Prop
from compositor.script.report import did_you_mean, show


class Definitions:
    """Everything one script defines, in script order (duplicates included:
    the loader reports them once it sees the whole group): one list per kind
    of :data:`~compositor.library.kinds.KINDS` (``defs.materials``, ...)."""

    def __init__(self) -> None:
        self.tables: dict[str, list[Any]] = {k.table: [] for k in KINDS.values()}
        self.unknown: list = []

    def __getattr__(self, name: str) -> list[Any]:
        tables = self.__dict__.get("tables")
        if tables is not None and name in tables:
            return tables[name]
        raise AttributeError(f"'Definitions' object has no attribute '{name}'")

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, Definitions) and self.tables == other.tables
                and self.unknown == other.unknown)


#: Classes that exist, but only inside another object.
_NESTED = {"technique": "a material or compositor", "pass": "a technique or target",
           "texture_unit": "a pass", "target": "a compositor technique",
           "target_output": "a compositor technique", "default_params": "a program",
           "vertex_program_ref": "a pass", "fragment_program_ref": "a pass"}


def translate(nodes: list[Node], ctx: Ctx) -> Definitions:
    """The definitions the top-level ``nodes`` of one compiled script make."""
    out = Definitions()
    ctx.out = out
    for node in nodes:
        if isinstance(node, Prop):
            key = node.key.value
            if kind_of_class(key) is not None or key in _NESTED:
                words = show(" ".join([key] + [v.value for v in node.values]), 60)
                ctx.error(node, f"expected '{{' after object header '{words}'")
            else:
                ctx.error(node, f"unexpected property '{show(key)}' at the top level of a "
                                f"script; expected an object (material, compositor, chain, "
                                f"vertex_program, ...)"
                          + did_you_mean(key, list(top_level_classes()) + ["import", "set"]))
            continue
        kind = kind_of_class(node.cls)
        if kind is None:
            if node.cls in _NESTED:
                ctx.error(node, f"'{node.cls}' belongs inside {_NESTED[node.cls]}, not at the "
                                f"top level of a script")
            else:
                ctx.unknown_object(node, "a script", top_level_classes())
            continue
        made = kind.translate(node, ctx)
        if isinstance(made, list):      # one object, several definitions (a chain template)
            out.tables[kind.table].extend(made)
        elif made is not None:
            out.tables[kind.table].append(made)
    return out
