"""AO arrays as pictures: 8-bit previews with the background marked.

AO values are written as grey levels ``round(255 * clip(ao, 0, 1))`` with no
transfer curve, the way the SSAO sample writes its occlusion to the screen,
so a preview of the reference and a screenshot of a technique compare
directly. Background (NaN) pixels get the scene's background colour.
"""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from compositor.errors import UsageError


def to_grey8(ao: np.ndarray) -> np.ndarray:
    """(H, W) uint8 of AO values in [0, 1] (NaN -> 0; values outside are clipped)."""
    a = np.nan_to_num(np.asarray(ao, dtype=np.float64), nan=0.0, posinf=1.0, neginf=0.0)
    return np.round(np.clip(a, 0.0, 1.0) * 255.0).astype(np.uint8)


def preview_rgb(ao: np.ndarray, background: Sequence[float] = (0.5, 0.5, 0.5)) -> np.ndarray:
    """(H, W, 3) uint8: AO as grey, non-finite pixels in the ``background`` colour."""
    a = np.asarray(ao)
    if a.ndim != 2:
        raise UsageError(f"an AO image must be 2-D (H x W), got shape {a.shape}")
    rgb = np.repeat(to_grey8(a)[..., None], 3, axis=2)
    bg = np.round(np.clip(np.asarray(background[:3], dtype=np.float64), 0.0, 1.0) * 255.0)
    rgb[~np.isfinite(a)] = bg.astype(np.uint8)
    return rgb


def save_preview(path: str | Path, ao: np.ndarray,
                 background: Sequence[float] = (0.5, 0.5, 0.5)) -> Path:
    """Write :func:`preview_rgb` as a PNG."""
    from PIL import Image

    from compositor.cachedir import atomic_write

    img = Image.fromarray(preview_rgb(ao, background), "RGB")
    return atomic_write(Path(path), lambda f: img.save(f, format="PNG"), output=True)
