"""The SSAO sample's G-buffer layout on the Python side: which surface of
``SSAO/GBuffer``'s ``mrt`` holds what, and the normal's octahedral encoding
in numpy, the mirror of ``shaders/SSAO/SSAOOctahedral.glsl`` (for reading
back a kept G-buffer, ``frame.texture("SSAO/GBuffer:mrt", NORMAL_SURFACE)``,
and for tests that build a G-buffer by hand).
"""
from __future__ import annotations

import numpy as np

#: Surface 0: the view-space unit normal, octahedron-encoded (PF_FLOAT16_GR).
NORMAL_SURFACE = 0
#: Surface 1: the view-space position, for users' scripts only (the sample's
#: passes rebuild positions from the depth).
POSITION_SURFACE = 1
#: Surface 2: the view depth -z (PF_FLOAT32_R), 0 on background.
DEPTH_SURFACE = 2


def _sign_not_zero(v: np.ndarray) -> np.ndarray:
    return np.where(v >= 0.0, 1.0, -1.0)


def encode_normals(n: np.ndarray) -> np.ndarray:
    """(..., 3) unit normals -> (..., 2) points of [-1, 1]^2 (float64), as
    GBufferFP.glsl writes them; a zero vector encodes as (0, 0), NaN stays NaN."""
    n = np.asarray(n, dtype=np.float64)
    l1 = np.abs(n).sum(axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        e = np.where(l1 > 0.0, n[..., :2] / np.where(l1 > 0.0, l1, 1.0), 0.0)
    e = np.where(np.isnan(l1), np.nan, e)
    folded = (1.0 - np.abs(e[..., ::-1])) * _sign_not_zero(e)
    return np.where(n[..., 2:3] >= 0.0, e, np.where(np.isnan(n[..., 2:3]), e, folded))


def decode_normals(e: np.ndarray) -> np.ndarray:
    """(..., 2) encoded normals -> (..., 3) unit normals (float64), as
    SSAOSurface.glsl's gbufferNormal reads them: input clamped to the square,
    NaN -> the zero vector."""
    e = np.asarray(e, dtype=np.float64)[..., :2]
    broken = np.isnan(e).any(axis=-1, keepdims=True)
    e = np.clip(np.nan_to_num(e, nan=0.0), -1.0, 1.0)
    n = np.concatenate([e, 1.0 - np.abs(e).sum(axis=-1, keepdims=True)], axis=-1)
    t = np.maximum(-n[..., 2:3], 0.0)
    n[..., :2] -= t * _sign_not_zero(n[..., :2])
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return np.where(broken, 0.0, n)
