"""Interleaved runs, medians and ratios.

A shared machine's load comes and goes: timing one subject after another
would give one a quiet minute and the next a busy one. :func:`interleave`
runs every subject once per round, so that each median is taken over the
same stretch of time, and by default runs odd rounds backwards, so that no
subject always follows the same one (a cache or a clock boost left by its
predecessor). Report the ratios of the medians: they hold on a busy
machine where the absolute figures do not.
"""
from __future__ import annotations

import math
import statistics
from typing import Callable, Hashable, Iterable, Mapping, Sequence, TypeVar

from compositor.errors import UsageError

K = TypeVar("K", bound=Hashable)


def median(values: Iterable[float]) -> float:
    """The median, NaN for no values (a subject that never ran has no figure)."""
    v = list(values)
    return float(statistics.median(v)) if v else float("nan")


def ratio(value: float, base: float) -> float | None:
    """``value / base``, None where there is nothing to divide by (a zero,
    negative or non-finite base: a missing figure, not an infinite ratio)."""
    if not (math.isfinite(base) and base > 0.0) or not math.isfinite(value):
        return None
    return value / base


def medians(times: Mapping[K, Sequence[float]]) -> dict[K, float]:
    """Each subject's median, in the subjects' order."""
    return {k: median(v) for k, v in times.items()}


def ratios(values: Mapping[K, float], base: float) -> dict[K, float | None]:
    """Each value over ``base`` (:func:`ratio`)."""
    return {k: ratio(v, base) for k, v in values.items()}


def round_order(keys: Sequence[K], round_index: int, alternate: bool = True) -> list[K]:
    """The order of round ``round_index``: forward, or backward on odd rounds
    when ``alternate``."""
    return list(keys) if not alternate or round_index % 2 == 0 else list(keys)[::-1]


def interleave(subjects: Mapping[K, Callable[[], float]], rounds: int, *, warmup: int = 0,
               alternate: bool = True) -> dict[K, list[float]]:
    """Every subject's times (what its callable returns: milliseconds in
    the project's benchmarks) over ``rounds`` rounds, each subject once per
    round.

    ``warmup`` rounds go first and are dropped (first draws compile shader
    variants, first touches allocate); warm-up rounds run forward.
    """
    if rounds < 1:
        raise UsageError(f"a benchmark needs at least one round, got {rounds}")
    keys = list(subjects)
    for _ in range(warmup):
        for k in keys:
            subjects[k]()
    times: dict[K, list[float]] = {k: [] for k in keys}
    for r in range(rounds):
        for k in round_order(keys, r, alternate):
            times[k].append(subjects[k]())
    return times
