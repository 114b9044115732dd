"""Parameter overrides: ``param_named`` values rewritten after a graph is ready.

:meth:`ParamOverrides.set` rewrites a uniform's bytes in every prepared pass
that sets it, by uniform name (every material of the graph) or as
``material:name``; the value is remembered, so passes prepared later (a new
scene's draws) get it too.
"""
from __future__ import annotations

from typing import Callable, Iterable

from compositor.errors import GraphError
from compositor.gl.prepare import PreparedPass


class ParamOverrides:
    def __init__(self, prepared: Callable[[], Iterable[PreparedPass]]) -> None:
        #: Every pass prepared so far (quads, scene draws, compute dispatches).
        self._prepared = prepared
        self._values: dict[tuple[str, str], object] = {}

    def names(self) -> list[str]:
        names = set()
        for pp in self._prepared():
            for n in pp.params:
                names.add(n)
                names.add(f"{pp.material}:{n}")
        return sorted(names)

    def set(self, name: str, value) -> None:
        material, _, uniform = name.rpartition(":")
        hits = [pp for pp in self._prepared() if uniform in pp.params
                and (not material or pp.material == material)]
        if not hits:
            from compositor.graph.lookup import suggest
            known = self.names()
            raise GraphError(f"unknown parameter '{name}'{suggest(name, known)}; the graph's "
                             f"materials set: {', '.join(known) or 'no parameters'}")
        for pp in hits:
            pp.set_param(uniform, value)
        self._values[(material, uniform)] = value

    def apply(self, pp: PreparedPass) -> None:
        """Give a newly prepared pass the values set so far."""
        for (material, uniform), value in self._values.items():
            if uniform in pp.params and (not material or material == pp.material):
                pp.set_param(uniform, value)
