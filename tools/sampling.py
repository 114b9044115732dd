"""Sampling building blocks for the kernel generators.

- a seeded random source whose stream is stable (only ``Generator.random`` of
  PCG64 is used: its doubles are fixed by the bit generator, unlike samplers
  such as ``normal`` or ``integers`` that numpy may change between releases);
- base-2 digital nets: the first two Sobol' dimensions (a (0, 2)-sequence), a
  generic generator-matrix evaluator and a t-value check, and Owen's nested
  uniform scrambling, which randomises a net while keeping every elementary
  interval it stratifies;
- the area-preserving polar map from the unit square to the disk and its
  inverse; Malley's lift of uniform disk points to cosine-distributed
  hemisphere directions;
- spherical Fibonacci points.
"""
from __future__ import annotations

import math
from math import comb
from typing import Sequence

import numpy as np


def make_rng(seed: int) -> np.random.Generator:
    """The random source of every generator: PCG64, used only through ``random()``."""
    return np.random.Generator(np.random.PCG64(seed))


def permutation(rng: np.random.Generator, n: int) -> np.ndarray:
    """A random permutation of range(n) from ``random()`` alone (stable across numpy)."""
    return np.argsort(rng.random(n), kind="stable")


def bit_reverse(values: np.ndarray | int, bits: int) -> np.ndarray:
    """Reverse the low ``bits`` bits of each value."""
    v = np.asarray(values, dtype=np.int64)
    out = np.zeros_like(v)
    for b in range(bits):
        out |= ((v >> b) & 1) << (bits - 1 - b)
    return out


# --------------------------------------------------------------------------
# Digital nets in base 2
#
# A generator matrix is a list of row bit masks: output digit r (weight
# 2^-(r+1)) is the parity of (row[r] & n) for the point index n.
# --------------------------------------------------------------------------

def sobol_matrix(dim: int, bits: int) -> list[int]:
    """Generator matrix of Sobol' dimension 0 (van der Corput) or 1 (Pascal mod 2)."""
    if dim == 0:
        return [1 << r for r in range(bits)]
    if dim == 1:
        return [sum(1 << c for c in range(bits) if comb(c, r) % 2) for r in range(bits)]
    raise ValueError("only the first two Sobol' dimensions are provided")


def apply_matrix(rows: Sequence[int], index: np.ndarray) -> np.ndarray:
    """Digits of the points ``index`` under a generator matrix, as integers
    whose most significant of ``len(rows)`` bits is the first digit."""
    index = np.asarray(index, dtype=np.int64)
    bits = len(rows)
    out = np.zeros_like(index)
    for r, mask in enumerate(rows):
        parity = np.zeros_like(index)
        m = index & mask
        while np.any(m):
            parity ^= m & 1
            m >>= 1
        out |= parity << (bits - 1 - r)
    return out


def gf2_rank(rows: Sequence[int]) -> int:
    """Rank over GF(2) of row bit masks."""
    rows = [int(r) for r in rows]
    rank = 0
    for bit in range(max((r.bit_length() for r in rows), default=0)):
        pivot = next((k for k in range(rank, len(rows)) if rows[k] >> bit & 1), None)
        if pivot is None:
            continue
        rows[rank], rows[pivot] = rows[pivot], rows[rank]
        for k in range(len(rows)):
            if k != rank and rows[k] >> bit & 1:
                rows[k] ^= rows[rank]
        rank += 1
    return rank


def is_zero_t_net(matrices: Sequence[Sequence[int]], m: int) -> bool:
    """Whether the 2^m points made by ``matrices`` (one per dimension, rows over
    m input bits) form a (0, m, s)-net: for every split d_1 + ... + d_s = m the
    first d_k rows of matrix k are linearly independent, i.e. every elementary
    box of volume 2^-m holds exactly one point."""
    s = len(matrices)

    def splits(total: int, parts: int):
        if parts == 1:
            yield (total,)
            return
        for first in range(total + 1):
            for rest in splits(total - first, parts - 1):
                yield (first, *rest)

    for split in splits(m, s):
        rows = [row for mat, d in zip(matrices, split) for row in mat[:d]]
        if gf2_rank(rows) < m:
            return False
    return True


def compose(rows: Sequence[int], columns: Sequence[int]) -> list[int]:
    """The matrix product G = C A over GF(2): ``rows`` are C's rows (masks over
    n's bits) and ``columns[c]`` is the n-bit mask of A's column c."""
    out = []
    for row in rows:
        v = 0
        for c, col in enumerate(columns):
            if bin(row & col).count("1") % 2:
                v |= 1 << c
        out.append(v)
    return out


class OwenScramble:
    """Nested uniform scrambling of ``bits`` base-2 digits (Owen 1995).

    Digit r of a coordinate is flipped by a random bit chosen by the r digits
    before it, so the map sends every elementary interval onto another of the
    same size: nets stay nets, and the point set becomes a random one.
    """

    def __init__(self, rng: np.random.Generator, bits: int) -> None:
        self.bits = bits
        # one random bit per node of the binary tree of digit prefixes
        self.flips = [(rng.random(1 << r) < 0.5).astype(np.int64) for r in range(bits)]

    def __call__(self, digits: np.ndarray) -> np.ndarray:
        digits = np.asarray(digits, dtype=np.int64)
        out = np.zeros_like(digits)
        for r in range(self.bits):
            prefix = digits >> (self.bits - r)            # the r digits before digit r
            bit = (digits >> (self.bits - 1 - r)) & 1
            out |= (bit ^ self.flips[r][prefix]) << (self.bits - 1 - r)
        return out


# --------------------------------------------------------------------------
# Square -> disk -> hemisphere; spheres
# --------------------------------------------------------------------------

def polar_disk(u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The area-preserving polar map of [0,1)^2 onto the unit disk: r^2 = u,
    angle = 2 pi v. Elementary intervals of the square become annular sectors
    of equal area, so a net on the square is stratified in r^2 (for Malley's
    lift: in cos^2(theta)) and in azimuth at once."""
    r = np.sqrt(np.asarray(u, dtype=np.float64))
    phi = 2.0 * math.pi * np.asarray(v, dtype=np.float64)
    return r * np.cos(phi), r * np.sin(phi)


def inverse_polar_disk(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The inverse of :func:`polar_disk`."""
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    v = np.mod(np.arctan2(y, x) / (2.0 * math.pi), 1.0)
    return x * x + y * y, v


def malley(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Malley's method: uniform unit-disk points lifted to the +z hemisphere are
    distributed with pdf cos(theta) / pi. Returns (N, 3) unit vectors."""
    z = np.sqrt(np.maximum(0.0, 1.0 - x * x - y * y))
    d = np.stack([x, y, z], axis=-1)
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))


def fibonacci_sphere(n: int) -> np.ndarray:
    """n near-uniform unit vectors: equal-area bands in z, golden-angle azimuths."""
    k = np.arange(n, dtype=np.float64)
    z = 1.0 - (2.0 * k + 1.0) / n
    rho = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = k * GOLDEN_ANGLE
    return np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=-1)


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """A uniformly random rotation matrix (Shoemake's uniform unit quaternion)."""
    u1, u2, u3 = rng.random(3)
    a, b = math.sqrt(1.0 - u1), math.sqrt(u1)
    w, x, y, z = (a * math.sin(2 * math.pi * u2), a * math.cos(2 * math.pi * u2),
                  b * math.sin(2 * math.pi * u3), b * math.cos(2 * math.pi * u3))
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


# --------------------------------------------------------------------------
# The interleaving tile
# --------------------------------------------------------------------------

#: The 4x4 Bayer (ordered-dither) matrix, indexed [row][column]. Each aligned
#: 2x2 block of it holds {r, r+4, r+8, r+12}: placing the k-th of 16 sorted
#: strata at the pixel whose Bayer value is k gives every 2x2 block of pixels
#: four strata a quarter of the range apart.
BAYER4 = np.array([[0, 8, 2, 10],
                   [12, 4, 14, 6],
                   [3, 11, 1, 9],
                   [15, 7, 13, 5]], dtype=np.int64)

