"""Helpers of the generator tests (a module name unique in the whole suite)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
TEXTURES = ROOT / "media" / "textures"


def read_png(name: str) -> np.ndarray:
    """The checked-in texture as the executor loads it (Pillow, RGBA, row 0 at the top)."""
    with Image.open(TEXTURES / name) as img:
        assert img.mode == "RGBA", f"{name} is {img.mode}, not RGBA"
        return np.asarray(img).copy()


def signed(bytes_: np.ndarray) -> np.ndarray:
    """What a shader computes from a signed channel: t * 2 - 1 with t = byte / 255."""
    return np.asarray(bytes_, dtype=np.float64) / 255.0 * 2.0 - 1.0


def unsigned(bytes_: np.ndarray) -> np.ndarray:
    return np.asarray(bytes_, dtype=np.float64) / 255.0
