"""How much memory a job may take, checked before it allocates.

A render at 16384x16384 or a bake with a billion rays per pixel would die
part way with a GL error or numpy's ArrayMemoryError; saying up front how
much the job needs and how much there is turns that into one clear line.
The figure is the smaller of the memory the system has available and what
the process's address-space limit (``ulimit -v``) still allows.
"""
from __future__ import annotations

import resource
from pathlib import Path

from compositor.errors import UsageError


def available_bytes() -> int | None:
    """Bytes this process can still allocate (None when it cannot be told)."""
    figures = []
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                figures.append(int(line.split()[1]) * 1024)
                break
    except (OSError, ValueError, IndexError):
        pass
    soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    if soft != resource.RLIM_INFINITY:
        try:
            pages = int(Path("/proc/self/statm").read_text().split()[0])
            used = pages * resource.getpagesize()
        except (OSError, ValueError, IndexError):
            used = 0
        figures.append(max(0, soft - used))
    return min(figures) if figures else None


def format_bytes(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB"):
        if abs(n) < 1024 or unit == "TiB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    return f"{n:.1f} TiB"


def check_fits(need: int, what: str) -> None:
    """A :class:`UsageError` when ``need`` bytes are more than are available;
    ``what`` says what needs them ("the reference at 800x600 with 256 rays")."""
    have = available_bytes()
    if have is not None and need > have:
        raise UsageError(f"{what} needs about {format_bytes(need)} of memory; "
                         f"{format_bytes(have)} is available")
