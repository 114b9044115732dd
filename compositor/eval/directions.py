"""Hemisphere directions for the reference AO: cosine-weighted and low-discrepancy.

The estimator (see :mod:`compositor.eval.reference`) needs, at every surface
point, ``N`` directions distributed with density ``cos(theta) / pi`` about the
shading normal, so that the AO integral becomes the plain mean of the
visibility of those directions.

* **Sequence.** The 2-D R2 sequence (Roberts 2018), the Kronecker sequence
  ``u_i = frac(1/2 + i * (1/g, 1/g^2))`` with ``g`` the plastic number: low
  discrepancy for every ``N`` and from every starting index (no power-of-two
  restriction, unlike a Sobol' net), so any ``N`` consecutive points are as
  good a point set as the first ``N``.
* **Mapping.** Malley's method: the polar map ``r = sqrt(u1), phi = 2 pi u2``
  gives a uniform point on the unit disk; lifting it to the hemisphere,
  ``z = sqrt(1 - r^2)``, gives density ``cos(theta) / pi``.
* **Randomisation** (a Cranley-Patterson rotation per point, made cheap).
  Point ``p`` uses the ``N`` consecutive sequence points starting at a random
  index ``j_p`` in ``[0, 2^16)``, with ``u1`` shifted by one continuous shift
  ``delta`` per bake (from the seed), and its tangent frame turned about the
  normal by a random angle ``2 pi a_p``. So point ``p``'s rotation is
  ``(frac(delta + j_p/g), frac(a_p + j_p/g^2))``: the ``u2`` part is uniform
  because ``a_p`` is, the ``u1`` part is uniform because ``delta`` is. Every
  direction is therefore exactly cosine-distributed (the estimator is
  unbiased), and neighbouring pixels get unrelated rotations (noise, not a
  fixed pattern). The ``u1`` rotations of different points are not fully
  independent: they share ``delta`` and differ by multiples of ``1/g``, a set
  whose star discrepancy is 6e-5 at 2^16 starts, far below the noise.

Why this shape: with a continuous ``u1`` shift per point, every ray would
need an add, a wrap and two square roots (about half of the baker's cost
beside Embree's). Here the local directions of all ``2^16 + N`` sequence
points are tabulated once, a point's ``N`` directions are one contiguous
slice of the table, and the only per-ray work left is the 3x3 frame
transform (one batched matmul).

Everything is deterministic for a given ``seed``: point ``i``'s randomisation
depends only on ``(seed, i)``, not on threads or batch sizes.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.lib.stride_tricks import as_strided

#: Part of the reference cache key: bump it whenever the directions change.
SAMPLER_VERSION = "r2-start-cranley-patterson-polar/2"

#: The plastic number, the real root of x^3 = x + 1 (the 2-D golden ratio).
PLASTIC = 1.32471795724474602596

#: Number of distinct starting indices (the u1 rotations' granularity).
START_RANGE = 1 << 16

#: Mixed into the seed so that AO randomisation differs from any other use of ``seed``.
_STREAM = 0x414F_5245  # "AORE"


def r2_sequence(count: int, first: int = 0) -> np.ndarray:
    """Points ``first .. first+count-1`` of the R2 sequence, (count, 2) float64 in [0, 1)."""
    if count < 0:
        raise ValueError(f"count must be >= 0, got {count}")
    k = np.arange(first, first + count, dtype=np.float64)[:, None]
    alpha = np.array([1.0 / PLASTIC, 1.0 / PLASTIC ** 2])
    return np.mod(0.5 + k * alpha, 1.0)


def _rng(seed: int, stream: int, skip: int = 0) -> np.random.Generator:
    bits = np.random.PCG64(np.random.SeedSequence([int(seed) & 0xFFFF_FFFF, _STREAM, stream]))
    if skip:
        # One double per 64-bit draw: skipping ``skip`` draws starts the stream
        # at element ``skip``, so a tile computes only its own slice.
        bits.advance(int(skip))
    return np.random.Generator(bits)


def bake_shift(seed: int) -> float:
    """The continuous ``u1`` shift ``delta`` shared by every point of a bake."""
    return float(_rng(seed, 0).random())


def point_randomisation(count: int, seed: int = 0, first: int = 0
                        ) -> tuple[np.ndarray, np.ndarray]:
    """(start indices (count,) int64 in [0, START_RANGE), turns (count,) float64 in [0, 1))
    of points ``first .. first+count-1``."""
    if first < 0:
        raise ValueError(f"first must be >= 0, got {first}")
    # Two streams of doubles, so that point i's values do not depend on count
    # or on where a slice starts (a bake, a tile of it and a slice agree).
    starts = (_rng(seed, 1, first).random(count) * START_RANGE).astype(np.int64)
    turns = _rng(seed, 2, first).random(count)
    return starts, turns


def indexed_randomisation(indices: np.ndarray, seed: int = 0
                          ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`point_randomisation` of the points with these (global) indices."""
    idx = np.asarray(indices, dtype=np.int64).reshape(-1)
    if len(idx) == 0:
        return np.empty(0, np.int64), np.empty(0, np.float64)
    lo, hi = int(idx.min()), int(idx.max()) + 1
    starts, turns = point_randomisation(hi - lo, seed, first=lo)
    return starts[idx - lo], turns[idx - lo]


def tangent_frames(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit tangents (T, B) with (T, B, N) right-handed and orthonormal, float64.

    Duff et al. 2017, "Building an orthonormal basis, revisited": branch-free
    and exact for unit normals (no cross product with a helper axis, which
    loses precision when the helper is nearly parallel to N).
    """
    n = np.asarray(normals, dtype=np.float64)
    sign = np.where(n[:, 2] >= 0.0, 1.0, -1.0)
    a = -1.0 / (sign + n[:, 2])
    b = n[:, 0] * n[:, 1] * a
    t = np.stack([1.0 + sign * n[:, 0] ** 2 * a, sign * b, -sign * n[:, 0]], axis=1)
    bt = np.stack([b, sign + n[:, 1] ** 2 * a, -n[:, 1]], axis=1)
    return t, bt


def rotated_frames(normals: np.ndarray, turn: np.ndarray) -> np.ndarray:
    """Per-point frames, (P, 3, 3) float32, rows (T', B', N).

    ``turn`` (P,) in [0, 1) rotates the tangents about N by ``2 pi turn``
    (the ``u2`` rotation). A direction with local coordinates ``l`` is
    ``l @ frame``.
    """
    n = np.asarray(normals, dtype=np.float64)
    t, b = tangent_frames(n)
    ang = 2.0 * np.pi * np.asarray(turn, dtype=np.float64)[:, None]
    c, s = np.cos(ang), np.sin(ang)
    frames = np.empty((len(n), 3, 3), dtype=np.float32)
    frames[:, 0] = c * t + s * b
    frames[:, 1] = c * b - s * t
    frames[:, 2] = n
    return frames


class DirectionTable:
    """Local cosine-distributed directions of sequence points 0 .. START_RANGE + N - 2.

    ``windows[j]`` is the (N, 3) block of the ``N`` consecutive directions
    starting at index ``j``: a view (overlapping windows share memory), so
    ``windows[starts]`` gathers the blocks of many points in one copy.
    Read-only and shared by every thread of a bake.
    """

    def __init__(self, rays: int, seed: int = 0) -> None:
        if rays < 1:
            raise ValueError(f"rays must be >= 1, got {rays}")
        self.rays = rays
        self.delta = bake_shift(seed)
        seq = r2_sequence(START_RANGE + rays - 1)
        u1 = np.mod(seq[:, 0] + self.delta, 1.0)
        phi = 2.0 * np.pi * seq[:, 1]
        r = np.sqrt(u1)
        table = np.empty((len(seq), 3), dtype=np.float32)
        table[:, 0] = r * np.cos(phi)
        table[:, 1] = r * np.sin(phi)
        # 1 - u1 > 0 (u1 < 1), so no direction lies in the tangent plane.
        table[:, 2] = np.sqrt(1.0 - u1)
        self.table = table
        step = table.strides[0]
        self.windows = as_strided(table, shape=(START_RANGE, rays, 3),
                                  strides=(step, step, table.strides[1]), writeable=False)

    def local(self, starts: np.ndarray) -> np.ndarray:
        """(P, N, 3) float32 local directions of points with these start indices (a copy)."""
        return self.windows[starts]


@lru_cache(maxsize=8)
def direction_table(rays: int, seed: int = 0) -> DirectionTable:
    """A shared :class:`DirectionTable` (built once per (rays, seed) in a process)."""
    return DirectionTable(rays, seed)


def cosine_directions(normals: np.ndarray, rays: int, seed: int = 0,
                      first_index: int = 0) -> np.ndarray:
    """World directions (P, rays, 3) float32 for P unit normals: what the baker casts.

    A convenience for tests and tools (the baker streams the same directions
    in batches). ``first_index`` is the global index of the first point, so a
    slice of a bake reproduces the bake's directions.
    """
    n = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    starts, turns = point_randomisation(first_index + len(n), seed)
    frames = rotated_frames(n, turns[first_index:])
    local = direction_table(rays, seed).local(starts[first_index:])
    return np.matmul(local, frames)
