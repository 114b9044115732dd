"""The Pareto front of (time, error): the techniques nothing beats on both at once.

A point is dominated when another is no worse on both axes and strictly
better on one; the front is every point that is not dominated. Both axes are
minimised (pass ``-psnr`` or ``1 - ssim`` for the higher-is-better metrics);
points with a non-finite coordinate are never on the front.
"""
from __future__ import annotations

import math
from typing import Sequence

from compositor.eval.metrics import HIGHER_IS_BETTER
from compositor.eval.records import EvalRecord


def pareto_front(points: Sequence[tuple[float, float]]) -> list[int]:
    """Indices of the non-dominated points, sorted by the first coordinate (then the second).

    O(n log n): sweep in order of x (ties by y) keeping the best y so far;
    equal points are all kept.
    """
    order = sorted((i for i, (x, y) in enumerate(points)
                    if math.isfinite(x) and math.isfinite(y)),
                   key=lambda i: (points[i][0], points[i][1]))
    front: list[int] = []
    best_y = math.inf
    last: tuple[float, float] | None = None
    for i in order:
        p = (float(points[i][0]), float(points[i][1]))
        if p[1] < best_y or p == last:
            front.append(i)
            best_y = min(best_y, p[1])
            last = p
    return front


def error_axis(record: EvalRecord, metric: str) -> float:
    """The record's error as a quantity to minimise."""
    v = record.metric(metric)
    if metric == "ssim":
        return 1.0 - v
    if metric in HIGHER_IS_BETTER:
        return -v
    return v


def record_front(records: Sequence[EvalRecord], metric: str = "rmse") -> list[int]:
    """Indices of the records on the (gpu_ms, error) front."""
    return pareto_front([(r.gpu_ms, error_axis(r, metric)) for r in records])
