"""Centroidal Voronoi tessellations of the unit disk (Lloyd's k-means).

The seed document made its volumetric-AO disk samples by k-means: many uniform
samples of the unit disk are clustered into as many clusters as the kernel has
samples, and the cluster centroids are the kernel (a blue-noise, Poisson-disk
like set). Here the same Lloyd iteration is run for several kernels at once
("multi-class" Lloyd, after Wei 2010, "Multi-class blue noise sampling"): every
point is pulled towards its centroid in its own kernel's Voronoi diagram *and*
in the diagrams of the unions it is part of (a 2x2 block of the interleaving
tile, the whole tile), so each kernel is a good set alone and the kernels
together are a good set too.

Cell areas (the weights of the samples) are computed exactly, by clipping the
disk (a fine polygon) with the Voronoi bisectors, not estimated from counts.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.spatial import cKDTree


def uniform_disk(rng: np.random.Generator, n: int) -> np.ndarray:
    """n uniform points of the unit disk (inverse-CDF polar sampling, two doubles each)."""
    u = rng.random((n, 2))
    r = np.sqrt(u[:, 0])
    phi = 2.0 * math.pi * u[:, 1]
    return np.stack([r * np.cos(phi), r * np.sin(phi)], axis=-1)


def _cell_stats(samples: np.ndarray, sites: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per site: its Voronoi cell's mass (fraction of the samples) and centroid."""
    _, owner = cKDTree(sites).query(samples, k=1)
    count = np.bincount(owner, minlength=len(sites)).astype(np.float64)
    sx = np.bincount(owner, weights=samples[:, 0], minlength=len(sites))
    sy = np.bincount(owner, weights=samples[:, 1], minlength=len(sites))
    with np.errstate(invalid="ignore", divide="ignore"):
        centroid = np.stack([sx / count, sy / count], axis=-1)
    centroid[count == 0] = sites[count == 0]      # an empty cell keeps its site
    return count / len(samples), centroid


def lloyd(samples: np.ndarray, sites: np.ndarray, iterations: int = 100,
          tol: float = 1e-7) -> np.ndarray:
    """Plain k-means (Lloyd) of ``samples`` starting from ``sites``."""
    sites = np.array(sites, dtype=np.float64)
    for _ in range(iterations):
        _, centroid = _cell_stats(samples, sites)
        moved = float(np.max(np.abs(centroid - sites)))
        sites = centroid
        if moved < tol:
            break
    return sites


@dataclass(frozen=True)
class Grouping:
    """A set of unions of kernels pulled together, with its weight.

    ``groups`` lists, for each union, the kernel indices in it; ``weight``
    scales the pull of this level relative to the single kernels (weight 1 per
    point of a kernel's cell mass)."""

    groups: tuple[tuple[int, ...], ...]
    weight: float


def multiclass_lloyd(samples: Sequence[np.ndarray], sites: np.ndarray,
                     levels: Sequence[Grouping], iterations: int = 60,
                     tol: float = 1e-6) -> np.ndarray:
    """Lloyd iteration of K kernels at once.

    ``samples[k]`` are the uniform disk samples of kernel k, ``sites`` is
    (K, n, 2). A site moves to the mass-weighted mean of its centroids in its
    own kernel's diagram and in the diagram of each union in ``levels`` it
    belongs to (the fixed point of the sum of the CVT energies); the samples of
    a union are the samples of its kernels.
    """
    sites = np.array(sites, dtype=np.float64)
    kernels, n = sites.shape[:2]
    for _ in range(iterations):
        num = np.zeros_like(sites)
        den = np.zeros(sites.shape[:2])
        for k in range(kernels):
            mass, centroid = _cell_stats(samples[k], sites[k])
            num[k] += mass[:, None] * centroid
            den[k] += mass
        for level in levels:
            for group in level.groups:
                members = list(group)
                pooled = np.concatenate([samples[k] for k in members])
                flat = sites[members].reshape(-1, 2)
                mass, centroid = _cell_stats(pooled, flat)
                w = level.weight * len(members)   # a union's cells are len(members) times smaller
                num[members] += (w * mass[:, None] * centroid).reshape(len(members), n, 2)
                den[members] += (w * mass).reshape(len(members), n)
        new = np.where(den[..., None] > 0, num / np.maximum(den, 1e-300)[..., None], sites)
        moved = float(np.max(np.abs(new - sites)))
        sites = new
        if moved < tol:
            break
    return sites


# --------------------------------------------------------------------------
# Exact cells
# --------------------------------------------------------------------------

def disk_polygon(segments: int = 2048) -> np.ndarray:
    t = np.arange(segments) * (2.0 * math.pi / segments)
    return np.stack([np.cos(t), np.sin(t)], axis=-1)


def _clip(poly: np.ndarray, normal: np.ndarray, offset: float) -> np.ndarray:
    """Sutherland-Hodgman: the part of a convex polygon where p . normal <= offset."""
    if len(poly) == 0:
        return poly
    val = poly @ normal - offset
    inside = val <= 0.0
    if inside.all():
        return poly
    if not inside.any():
        return poly[:0]
    nxt = np.roll(poly, -1, axis=0)
    vnext = np.roll(val, -1)
    crossing = inside != np.roll(inside, -1)
    with np.errstate(invalid="ignore", divide="ignore"):
        # t is only used where the edge crosses (val and vnext differ in sign)
        t = np.where(crossing, val / np.where(crossing, val - vnext, 1.0), 0.0)
    cross_pt = poly + t[:, None] * (nxt - poly)
    pts = np.stack([poly, cross_pt], axis=1)                 # (N, 2, 2)
    keep = np.stack([inside, crossing], axis=1)              # (N, 2)
    return pts[keep]


def voronoi_cells(sites: np.ndarray, segments: int = 2048) -> list[np.ndarray]:
    """The Voronoi cell of each site inside the unit disk, as convex polygons."""
    sites = np.asarray(sites, dtype=np.float64)
    disk = disk_polygon(segments)
    cells = []
    sq = np.sum(sites * sites, axis=1)
    for i in range(len(sites)):
        cell = disk
        for j in range(len(sites)):
            if j != i:
                cell = _clip(cell, sites[j] - sites[i], 0.5 * (sq[j] - sq[i]))
        cells.append(cell)
    return cells


def polygon_area(poly: np.ndarray) -> float:
    if len(poly) < 3:
        return 0.0
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def cell_area_fractions(sites: np.ndarray, segments: int = 2048) -> np.ndarray:
    """Each site's share of the disk's area (sums to 1)."""
    areas = np.array([polygon_area(c) for c in voronoi_cells(sites, segments)])
    return areas / areas.sum()


def coverage_radius(points: np.ndarray, resolution: int = 256) -> float:
    """The largest distance from a point of the disk (a fine grid) to the nearest
    of ``points``: how big a hole the set leaves."""
    g = (np.arange(resolution) + 0.5) / resolution * 2.0 - 1.0
    gx, gy = np.meshgrid(g, g)
    grid = np.stack([gx.ravel(), gy.ravel()], axis=-1)
    grid = grid[np.sum(grid * grid, axis=1) <= 1.0]
    d, _ = cKDTree(points).query(grid, k=1)
    return float(d.max())
