"""Name lookups with precise failures: textures of a graph, suggestions."""
from __future__ import annotations

import difflib
from typing import TYPE_CHECKING, Iterable

from compositor.errors import GraphError

if TYPE_CHECKING:
    from compositor.graph.model import LogicalTexture, RenderGraph


def suggest(name: str, candidates: Iterable[str]) -> str:
    """' (did you mean 'X'?)' or ''."""
    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def find_texture(graph: "RenderGraph", name: str) -> "LogicalTexture":
    """A texture by key (``Compositor:name``, ``<output>``) or by a local name
    that only one compositor of the chain declares."""
    by_key = {t.key: t for t in graph.textures}
    if name in by_key:
        return by_key[name]
    if name in ("output", "<output>"):
        return graph.output
    matches = [t for t in graph.textures if t.name == name and not t.is_output]
    if len(matches) == 1:
        return matches[0]
    if len(matches) > 1:
        raise GraphError(f"texture name '{name}' is ambiguous in chain "
                         f"{', '.join(graph.chain)}; qualify it as one of: "
                         + ", ".join(t.key for t in matches))
    raise GraphError(f"no texture '{name}' in chain {', '.join(graph.chain) or '(empty)'}"
                     f"{suggest(name, list(by_key) + [t.name for t in graph.textures])}; "
                     f"textures: {', '.join(sorted(by_key))}")
