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

MODES = ("auto", "query", "fenced", "off")


def choose_mode(requested: str, is_software: bool) -> str:
    if requested not in MODES:
        from compositor.errors import UsageError
        raise UsageError(f"timing mode must be one of {', '.join(MODES)}, got '{requested}'")
    if requested == "auto":
        return "fenced" if is_software else "query"
    return requested
