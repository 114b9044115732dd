"""Accounting of the GL objects this package creates and releases.

moderngl keeps no global list of live objects, so every texture, buffer,
framebuffer, vertex array, program, sampler and query made by the executor
and its caches goes through :class:`ObjectTracker`. The leak test compares
its counts (and texture bytes) before and after many frames and rebuilds,
and :meth:`cross_check` asks the driver (``glIsTexture`` and friends) that
every object we think alive is, and that no name we released still is.
"""
from __future__ import annotations

from collections import Counter
from typing import Any

KINDS = ("texture", "buffer", "framebuffer", "vertex_array", "program", "sampler", "query")


class ObjectTracker:
    def __init__(self) -> None:
        self._live: dict[int, tuple[str, Any, int]] = {}   # id(obj) -> (kind, obj, bytes)
        self.created: Counter[str] = Counter()
        self.released: Counter[str] = Counter()
        self._released_glos: dict[str, set[int]] = {k: set() for k in KINDS}

    def add(self, kind: str, obj: Any, nbytes: int = 0) -> Any:
        assert kind in KINDS, kind
        self._live[id(obj)] = (kind, obj, nbytes)
        self.created[kind] += 1
        glo = getattr(obj, "glo", None)
        if isinstance(glo, int):
            self._released_glos[kind].discard(glo)
        return obj

    def release(self, obj: Any) -> None:
        entry = self._live.pop(id(obj), None)
        if entry is None:
            return
        kind = entry[0]
        glo = getattr(obj, "glo", None)
        obj.release()
        self.released[kind] += 1
        if isinstance(glo, int):
            self._released_glos[kind].add(glo)

    def counts(self) -> dict[str, int]:
        c = Counter(kind for kind, _, _ in self._live.values())
        return {k: c.get(k, 0) for k in KINDS}

    @property
    def live(self) -> int:
        return len(self._live)

    @property
    def texture_bytes(self) -> int:
        return sum(n for kind, _, n in self._live.values() if kind == "texture")

    def cross_check(self, raw) -> list[str]:
        """Disagreements between our books and the driver ([] when none).

        Queries are left out: ``glIsQuery`` is false for a query name that was
        never begun, which is not a leak. GL may hand a released name to an
        object made outside this package; run it where nothing else creates
        GL objects (the leak test) for a clean answer.
        """
        if raw is None or not raw.available:
            return []
        problems = []
        test = {"texture": raw.is_texture, "buffer": raw.is_buffer,
                "framebuffer": raw.is_framebuffer, "vertex_array": raw.is_vertex_array,
                "program": raw.is_program, "sampler": raw.is_sampler}
        live_glos: dict[str, set[int]] = {k: set() for k in KINDS}
        for kind, obj, _ in self._live.values():
            glo = getattr(obj, "glo", None)
            if isinstance(glo, int):
                live_glos[kind].add(glo)
                if kind in test and glo and not test[kind](glo):
                    problems.append(f"{kind} {glo} is alive in our books but not for GL")
        for kind, glos in self._released_glos.items():
            if kind not in test:
                continue
            for glo in glos - live_glos[kind]:
                if glo and test[kind](glo):
                    problems.append(f"{kind} {glo} was released but GL still has it")
        return problems
