"""The registry of object kinds: the one table of what a script can define.

A kind is a top-level object of a script (``material``, ``compositor``, a
GPU program, ...) with its name, the table that holds its definitions by name
(``Library.materials``, ``Definitions.materials``, ``Catalog.materials``), the
script classes that make it, its translator and its dump. Everything that
lists kinds (the translator's dispatch, the libraries, the merge of a group,
the catalog, the dump, the viewer's dependencies) reads :data:`KINDS`, so a new
kind is one :func:`register` call.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Callable

from compositor.defs.chain import translate_chain
from compositor.defs.compositor import translate_compositor
from compositor.defs.material import translate_material
from compositor.defs.program import PROGRAM_CLASSES, translate_program, translate_shared_params
from compositor.defs.sampler import translate_sampler
from compositor.library import dump

if TYPE_CHECKING:
    from compositor.defs.keywords import Ctx
    from compositor.script.nodes import Obj


@dataclass(frozen=True)
class Kind:
    """One kind of definition."""

    #: What messages and dependency keys call it ("material").
    name: str
    #: The attribute holding its definitions ("materials").
    table: str
    #: The script classes translated into it (the program kind has several).
    classes: tuple[str, ...]
    #: Script object -> definition, or a list of them (a chain template
    #: makes several); None when the object was too broken.
    translate: Callable[["Obj", "Ctx"], Any]
    #: (definition, group name) -> plain data for ``compositor dump --json``.
    dump: Callable[[Any, str], dict]


#: Kind name -> kind, in the order ``compositor dump`` lists them.
KINDS: dict[str, Kind] = {}


def register(kind: Kind) -> Kind:
    """Add ``kind``; its name, table and classes must be new."""
    for other in KINDS.values():
        taken = ({other.name, other.table} & {kind.name, kind.table}) or \
            (set(other.classes) & set(kind.classes))
        if taken:
            raise ValueError(f"kind '{kind.name}': {', '.join(sorted(taken))} already "
                             f"belongs to kind '{other.name}'")
    KINDS[kind.name] = kind
    return kind


def unregister(name: str) -> None:
    """Remove a kind (tests that register a toy one)."""
    KINDS.pop(name, None)


def kind_of_class(cls: str) -> Kind | None:
    """The kind a script object class makes, or None."""
    for kind in KINDS.values():
        if cls in kind.classes:
            return kind
    return None


def top_level_classes() -> tuple[str, ...]:
    """Every script class that may stand at the top level of a script."""
    return tuple(c for kind in KINDS.values() for c in kind.classes)


def fingerprint() -> str:
    """The registry as text: compiled scripts cached under another registry
    (a kind added or removed) must not be read back."""
    return ";".join(f"{k.name}={','.join(k.classes)}" for k in KINDS.values())


register(Kind("compositor", "compositors", ("compositor",), translate_compositor,
              lambda d, group: dump.compositor(d)))
register(Kind("material", "materials", ("material",), translate_material,
              lambda d, group: dump.material(d)))
register(Kind("program", "programs", tuple(PROGRAM_CLASSES), translate_program, dump.program))
register(Kind("shared_params", "shared_params", ("shared_params",), translate_shared_params,
              dump.shared_params))
register(Kind("sampler", "samplers", ("sampler",), translate_sampler, dump.sampler))
register(Kind("chain", "chains", ("chain",), translate_chain, lambda d, group: dump.chain(d)))
