"""Taking a time: wall clock around finished GL work, or a frame's own figure."""
from __future__ import annotations

import time
from typing import Any, Callable, Mapping, Protocol

#: Seconds from an arbitrary origin; ``time.perf_counter`` unless a test fakes it.
Clock = Callable[[], float]


class Finishable(Protocol):
    """What :func:`finished_ms` needs of a GL context (a ``moderngl.Context``)."""

    def finish(self) -> None: ...


class TimedFrame(Protocol):
    """What :func:`frame_time` needs of a rendered frame (``compositor.api`` frames)."""

    @property
    def frame_ms(self) -> float: ...

    @property
    def stats(self) -> Mapping[str, Any]: ...


def elapsed_ms(fn: Callable[[], object], clock: Clock = time.perf_counter) -> float:
    """Milliseconds of the clock around ``fn()``, nothing waited for (CPU work,
    or GL work whose caller finishes it itself)."""
    t0 = clock()
    fn()
    return (clock() - t0) * 1e3


def finished_ms(ctx: Finishable, fn: Callable[[], object],
                clock: Clock = time.perf_counter) -> float:
    """Milliseconds from a finished GL to ``fn()``'s work finished.

    The first ``finish`` keeps earlier work out of the figure, the second
    waits for this work: on llvmpipe the commands return long before its
    threads have rasterised, and its timer queries do not see that work.
    """
    ctx.finish()
    t0 = clock()
    fn()
    ctx.finish()
    return (clock() - t0) * 1e3


def frame_time(frame: TimedFrame) -> tuple[float, str]:
    """(ms of one frame, how it was timed): the graph's per-pass sum in its
    timing mode (``gl-timer`` queries on real GPUs, ``fenced`` wall clock on
    llvmpipe), or the frame's wall clock when its timing is off."""
    stats = frame.stats
    if stats.get("gpu_ms") is not None:
        return float(stats["gpu_ms"]), str(stats.get("timing", ""))
    return float(stats.get("frame_ms", frame.frame_ms)), "frame wall clock"
