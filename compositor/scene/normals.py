"""Vertex normals for meshes that come without them.

A mesh file without normals says nothing about which edges are sharp, so the
rule of modelling tools ("auto smooth") is applied: an edge is smooth when the
faces on either side differ by less than a crease angle, sharp otherwise.
Faces meeting at a vertex across smooth edges share one angle-weighted normal;
across sharp edges the vertex is split, one copy per smoothing group. A cube comes out flat, a
tessellated sphere smooth, a cylinder smooth on its side and flat on its caps.
"""
from __future__ import annotations

import math

import numpy as np

#: Faces closer than this (degrees) across an edge are smoothed together.
DEFAULT_CREASE_ANGLE = 40.0


def face_normals(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(unit winding normals, doubled areas) of the faces; zero for degenerate ones."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    cross = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    length = np.linalg.norm(cross, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = np.where(length[:, None] > 0.0, cross / length[:, None], 0.0)
    return unit, length


def corner_angles(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(M, 3): the angle of each triangle at each of its corners (0 if degenerate)."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    out = np.zeros(f.shape)
    for k in range(3):
        a = v[f[:, (k + 1) % 3]] - v[f[:, k]]
        b = v[f[:, (k + 2) % 3]] - v[f[:, k]]
        na, nb = np.linalg.norm(a, axis=1), np.linalg.norm(b, axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            c = np.sum(a * b, axis=1) / (na * nb)
        out[:, k] = np.where((na > 0) & (nb > 0), np.arccos(np.clip(c, -1.0, 1.0)), 0.0)
    return out


def weld(vertices: np.ndarray, faces: np.ndarray,
         uvs: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Faces re-indexed so that vertices at the same position (and uv) are one:
    (welded faces, index of the original vertex kept for each welded one).
    Needed for triangle soups (STL) before normals can be smoothed."""
    key = np.asarray(vertices, dtype=np.float64)
    if uvs is not None:
        key = np.hstack([key, np.asarray(uvs, dtype=np.float64)])
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return inverse.reshape(-1)[np.asarray(faces, dtype=np.int64)], first


def crease_normals(vertices: np.ndarray, faces: np.ndarray,
                   crease_angle: float = DEFAULT_CREASE_ANGLE
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split vertices and give them normals by the crease-angle rule.

    The corners of the faces around a vertex fall into smoothing groups: two
    faces that share an edge are in one group when their normals differ by
    less than ``crease_angle`` (and groups chain across such edges, so a
    finely tessellated curve stays one group however much it turns). Each
    group gets the angle-weighted mean of its faces' normals.

    Returns (source, normals, faces): ``source[i]`` is the input vertex that
    output vertex i copies, ``normals`` its unit normal, ``faces`` the faces
    over the output vertices (same order and winding as the input).
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    m = len(f)
    fn, _ = face_normals(v, f)
    weight = corner_angles(v, f).ravel()          # corner c = 3 * face + k
    corner_vertex = f.ravel()
    cos_limit = math.cos(math.radians(crease_angle))

    # half-edges (face, k): from corner k to corner k+1 of the face
    face_of = np.repeat(np.arange(m), 3)
    k = np.tile(np.arange(3), m)
    start_c = 3 * face_of + k
    end_c = 3 * face_of + (k + 1) % 3
    a, b = corner_vertex[start_c], corner_vertex[end_c]
    key_lo, key_hi = np.minimum(a, b), np.maximum(a, b)
    order = np.lexsort((key_hi, key_lo))
    same = ((key_lo[order][1:] == key_lo[order][:-1])
            & (key_hi[order][1:] == key_hi[order][:-1]))
    h1, h2 = order[:-1][same], order[1:][same]   # half-edges of one edge (chained if > 2)
    f1, f2 = face_of[h1], face_of[h2]
    smooth = np.sum(fn[f1] * fn[f2], axis=1) >= cos_limit
    h1, h2, f1, f2 = h1[smooth], h2[smooth], f1[smooth], f2[smooth]
    # join the corners of the two faces at each end of the shared edge
    def corner_at(face: np.ndarray, vertex: np.ndarray) -> np.ndarray:
        tri = f[face]
        return 3 * face + np.argmax(tri == vertex[:, None], axis=1)

    ends = (a[h1], b[h1])
    src = np.concatenate([corner_at(f1, e) for e in ends])
    dst = np.concatenate([corner_at(f2, e) for e in ends])
    graph = coo_matrix((np.ones(len(src)), (src, dst)), shape=(3 * m, 3 * m))
    _, group = connected_components(graph, directed=False)

    weighted = fn[face_of] * weight[:, None]
    acc = np.zeros((group.max() + 1 if len(group) else 0, 3))
    np.add.at(acc, group, weighted)
    normal = acc[group]
    length = np.linalg.norm(normal, axis=1)
    # a group with nothing to average (degenerate faces only): its vertex's mean
    fallback = smooth_normals(v, f)[corner_vertex]
    normal = np.where(length[:, None] > 0, normal / np.where(length > 0, length, 1)[:, None],
                      fallback)
    # one output vertex per (vertex, group); groups never span two vertices
    _, first, inverse = np.unique(group, return_index=True, return_inverse=True)
    return corner_vertex[first], normal[first], inverse.reshape(-1, 3)


def smooth_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Angle-weighted vertex normals without splitting ((0, 0, 1) where no
    face with an area uses the vertex): to repair individual bad normals."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    fn, _ = face_normals(v, f)
    ang = corner_angles(v, f)
    acc = np.zeros((len(v), 3))
    np.add.at(acc, f.ravel(), np.repeat(fn, 3, axis=0) * ang.ravel()[:, None])
    length = np.linalg.norm(acc, axis=1)
    return np.where(length[:, None] > 0, acc / np.where(length > 0, length, 1.0)[:, None],
                    np.array([0.0, 0.0, 1.0]))
