"""From rendered AO images to evaluation records: ``compositor evaluate`` without the renderer.

The evaluate command renders each technique x filter chain, reads back its
occlusion, times it, and hands the results here::

    ref = bake_reference(scene, size, radius, rays)            # cached
    records = evaluate_images(ref.ao, [Rendered("HemisphereMC", "CrossBilateral",
                                                image, gpu_ms, timing="wall-clock")],
                              scene=scene.name, radius=radius, rays=rays)
    write_report(records, out_dir, reference=ref.ao,
                 results=[(r.label, img) for r, img in zip(records, images)])

Images are H x W with row 0 at the top, as the reference (and
:meth:`Camera.world_rays`) has it: a GL read-back has row 0 at the bottom and
must be flipped (``image[::-1]``) first. ``--tune`` minimises
:func:`tune_objective`, the masked MSE in linear space (XeGTAO's auto-tune
criterion).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from compositor.eval.metrics import compare, prepare, rmse
from compositor.eval.records import EvalRecord


@dataclass
class Rendered:
    """One technique x filter's output and its time."""

    technique: str
    filter: str
    image: np.ndarray      # (H, W) AO, row 0 = top
    gpu_ms: float          # median milliseconds per frame
    timing: str = ""       # how gpu_ms was measured ("gl-timer", "wall-clock")
    params: dict[str, Any] = field(default_factory=dict)
    chain: str = ""


def evaluate_images(reference: np.ndarray, rendered: Sequence[Rendered], *, scene: str,
                    radius: float, rays: int, space: str = "linear",
                    mask: np.ndarray | None = None) -> list[EvalRecord]:
    """One :class:`EvalRecord` per rendered image, every metric on the reference's mask."""
    ref = np.asarray(reference)
    size = (int(ref.shape[1]), int(ref.shape[0]))
    records = []
    for r in rendered:
        m = compare(r.image, ref, mask, space=space)
        records.append(EvalRecord.from_metrics(
            r.technique, r.filter, r.gpu_ms, m, scene=scene, size=size, radius=radius,
            rays=rays, timing=r.timing, params=dict(r.params), chain=r.chain))
    return records


def tune_objective(result: np.ndarray, reference: np.ndarray,
                   mask: np.ndarray | None = None) -> float:
    """Masked mean squared error in linear space (NaN/Inf results scored as worst)."""
    e = rmse(prepare(result, reference, mask, "linear"))
    return e * e
