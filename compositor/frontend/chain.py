"""Chains: ordered compositors applied to a viewport.

A chain comes from a script (``chain NAME { compositor A  compositor B off }``,
a :class:`~compositor.defs.model.ChainDef`), from Python (a list of names) or
from the command line (``--chain A,B,C``, where a part may also name a script
chain, which is expanded in place). OGRE's semantics apply once built: only
enabled entries take part; ``input previous`` of the first one is the plain
scene; only the last one's ``target_output`` reaches the viewport.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Sequence, Union

from compositor.defs.model import ChainDef, ChainEntryDef
from compositor.errors import GraphError, SourceLoc
from compositor.frontend.catalog import Catalog
from compositor.graph.lookup import suggest


@dataclass
class ChainSpec:
    name: str
    entries: list[ChainEntryDef] = field(default_factory=list)
    loc: SourceLoc | None = None

    @property
    def enabled(self) -> list[str]:
        return [e.compositor for e in self.entries if e.enabled]

    def with_enabled(self, compositor: str, enabled: bool) -> "ChainSpec":
        """A copy with every entry of ``compositor`` switched on or off."""
        if not any(e.compositor == compositor for e in self.entries):
            raise GraphError(f"compositor '{compositor}' is not in chain '{self.name}'"
                             f"{suggest(compositor, [e.compositor for e in self.entries])}")
        entries = [replace(e, enabled=enabled) if e.compositor == compositor else e
                   for e in self.entries]
        return ChainSpec(self.name, entries, self.loc)


ChainLike = Union[ChainSpec, ChainDef, str, Sequence[str]]


def chain_spec(spec: ChainLike, catalog: Catalog) -> ChainSpec:
    """Normalise any chain description and check that its compositors exist."""
    if isinstance(spec, ChainSpec):
        out = spec
    elif isinstance(spec, ChainDef):
        out = ChainSpec(spec.name, list(spec.entries), spec.loc)
    elif isinstance(spec, str):
        out = _from_parts(_split(spec), catalog, spec)
    else:
        parts = [str(p) for p in spec]
        out = _from_parts(parts, catalog, ",".join(parts))
    for e in out.entries:
        if e.compositor not in catalog.compositors:
            where = f" in chain '{out.name}'" if out.name else ""
            loc = e.loc if e.loc.line else out.loc
            # A part of a command-line chain may name a script chain too, and a
            # misspelt chain is closer to another chain than to any compositor.
            typed = not e.loc.line
            names = list(catalog.compositors) + (list(catalog.chains) if typed else [])
            raise GraphError(f"unknown compositor '{e.compositor}'{where}"
                             f"{suggest(e.compositor, names)}", loc)
    return out


def _split(text: str) -> list[str]:
    parts = [p.strip() for p in text.split(",")]
    if any(not p for p in parts) and text.strip():
        raise GraphError(f"empty compositor name in chain '{text}'")
    return [p for p in parts if p]


def _from_parts(parts: list[str], catalog: Catalog, name: str) -> ChainSpec:
    # One name of a script chain: that chain, with its own name and location.
    if len(parts) == 1 and parts[0] in catalog.chains and parts[0] not in catalog.compositors:
        d = catalog.chains[parts[0]]
        return ChainSpec(d.name, list(d.entries), d.loc)
    entries: list[ChainEntryDef] = []
    for p in parts:
        if p in catalog.compositors:
            entries.append(ChainEntryDef(p))
        elif p in catalog.chains:
            entries.extend(catalog.chains[p].entries)
        else:
            entries.append(ChainEntryDef(p))        # reported by chain_spec
    return ChainSpec(name, entries)
