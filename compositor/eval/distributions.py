"""Where each technique's sample directions come from, as the report states it.

Each technique draws its own by default (its paper's); GTAO and the bitmask
can instead draw from the shared low-discrepancy sequence
(shaders/SSAO/SSAOSequence.glsl) with ``cSequence = 1``, so that techniques
compare at equal sample budgets on equal points. A record's
``distribution`` (report.json, and the sweep's table in report.md) is
:func:`distribution_of` its technique and the parameters it ran with.
"""
from __future__ import annotations

from typing import Any, Mapping

#: Each technique's own (its paper's) directions.
DISTRIBUTIONS = {
    "HemisphereMC": "cosine-weighted hemisphere kernel, 16 rotations over the 4x4 tile",
    "Crytek": "sphere kernel reflected per pixel of the 4x4 tile",
    "Volumetric": "k-means disk samples, 16 rotations over the 4x4 tile",
    "HorizonBased": "4x4 rotation and jitter texture",
    "GTAO": "slice rotation and step jitter: a 4x4 Hammersley set",
    "VisibilityBitmask": "slice rotation and step jitter: a 4x4 Hammersley set",
    "VisibilityBitmaskBackFaces": "slice rotation and step jitter: a 4x4 Hammersley set",
    "CreaseShading": "regular stippled diamond (no random directions)",
    "UnsharpMask": "separable Gaussian (no random directions)",
    "Screen-space limit": "R2 sequence, per-pixel hashed offset",
}

#: The shared sequence, for the techniques that run with ``cSequence = 1``.
SHARED_DISTRIBUTION = "shared: R2 sequence, per-pixel IGN / R2-dither offset"

#: The uniform that switches a technique to the shared sequence.
SEQUENCE_PARAM = "cSequence"


def technique_base(technique: str) -> str:
    """``GTAO`` of ``GTAO 4x16``, ``HalfRes/GTAO`` or a chain
    ``SSAO/GBuffer,SSAO/HalfResFiltered/GTAO,SSAO/Post/NoFilter``; else the name."""
    for part in reversed(technique.replace(",", "/").split("/")):
        head = part.split(" ")[0]
        if part in DISTRIBUTIONS:
            return part
        if head in DISTRIBUTIONS:
            return head
    return technique


def distribution_of(technique: str, params: Mapping[str, Any] | None = None) -> str:
    """What ``technique`` drew its directions from, run with ``params``."""
    try:
        shared = float((params or {}).get(SEQUENCE_PARAM, 0.0)) >= 0.5
    except (TypeError, ValueError):
        shared = False
    if shared:
        return SHARED_DISTRIBUTION
    return DISTRIBUTIONS.get(technique_base(technique), "its own")
