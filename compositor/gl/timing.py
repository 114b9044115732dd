"""Per-pass timing: GL timer queries, or fences and a wall clock.

GL timer queries measure the GPU's work on real GPUs but not on Mesa's
llvmpipe, which rasterises on CPU threads after the query has ended: there a
32-fetch full-screen pass of 32 ms wall clock reports 0.2 ms, and a first
query can read garbage. So there are modes:

- ``"query"``: a ``GL_TIME_ELAPSED`` query around each pass, read once the
  frame is done; ``gpu_ms`` is the query's, ``cpu_ms`` the time to issue.
- ``"fenced"``: ``ctx.finish()`` after each pass; ``gpu_ms`` is the wall
  clock from the start of the pass to its end (the previous pass having been
  finished), ``cpu_ms`` the part spent issuing commands.
- ``"off"``: no queries, no fences (fastest; for CPU-overhead benchmarks and
  interactive use); only ``cpu_ms``.

``"auto"`` picks ``fenced`` on software rasterisers and ``query`` elsewhere;
the frame stats say which mode produced them.
"""
from __future__ import annotations

import time

MODES = ("auto", "query", "fenced", "off")


def choose_mode(requested: str, is_software: bool) -> str:
    if requested not in MODES:
        from compositor.errors import UsageError
        raise UsageError(f"timing mode must be one of {', '.join(MODES)}, got '{requested}'")
    if requested == "auto":
        return "fenced" if is_software else "query"
    return requested


class PassTimer:
    """Runs a frame's records in one of the modes and keeps each pass's last
    times (seconds), by the record's index in the executor's full list.

    ``records`` is every record of the graph; a frame may run a subset (the
    passes after the first frame, without ``only_initial`` ones). In
    ``query`` mode each record holds a timer query from ``take_query`` for
    its lifetime, handed back to ``give_query`` by :meth:`release`.
    """

    def __init__(self, mode: str, ctx, records: list, take_query=None) -> None:
        self.mode = mode
        self._ctx = ctx
        self._records = records
        self._queries = [take_query() for _ in records] if mode == "query" else []
        self._position = {id(r): i for i, r in enumerate(records)}
        self.cpu = [0.0] * len(records)
        self.gpu = [0.0] * len(records)

    def run(self, records: list) -> None:
        perf = time.perf_counter
        cpu, gpu = self.cpu, self.gpu
        index = ([self._position[id(r)] for r in records]
                 if len(records) != len(self._records) else range(len(records)))
        mode = self.mode
        finish = self._ctx.finish
        if mode == "query":
            queries = self._queries
            for i, r in zip(index, records):
                q = queries[i]
                t0 = perf()
                with q:         # Query's own begin/end, no private mglo call
                    r.run()
                cpu[i] = perf() - t0
            for i in index:
                gpu[i] = queries[i].elapsed / 1e9
        elif mode == "fenced":
            finish()
            for i, r in zip(index, records):
                t0 = perf()
                r.run()
                t1 = perf()
                finish()
                cpu[i] = t1 - t0
                gpu[i] = perf() - t0
        else:
            for i, r in zip(index, records):
                t0 = perf()
                r.run()
                cpu[i] = perf() - t0

    def times(self, records: list) -> list[tuple[object, float, float]]:
        """(pass node, cpu seconds, gpu seconds) of each record, as last run."""
        out = []
        for r in records:
            i = self._position[id(r)]
            out.append((r.node, self.cpu[i], self.gpu[i]))
        return out

    def release(self, give_query) -> None:
        for q in self._queries:
            give_query(q)
        self._queries = []
