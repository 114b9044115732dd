"""An Embree scene built from a :class:`~compositor.scene.model.Scene`, and surface queries.

One Embree geometry per mesh (empty meshes are skipped), so a hit's
``geomID`` names the mesh and its ``primID`` the face within it; ``u, v`` are
Embree's barycentrics, ``hit = (1 - u - v) v0 + u v1 + v v2``, which is how
the rasteriser interpolates vertex attributes too.

embreex takes float32 rays and fixes ``tnear`` at 0; ``run`` releases the GIL,
so several threads may query one committed scene at once. The scene is
committed here, once, before any thread sees it (embreex commits lazily on
the first ``run`` without a lock).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from compositor.errors import UsageError
from compositor.scene.model import Mesh, Scene

#: float32 machine epsilon: the relative precision of the positions Embree sees.
F32_EPS = float(np.finfo(np.float32).eps)


@dataclass
class Hits:
    """Closest hits of a batch of rays; ``mesh`` is -1 where nothing was hit."""

    t: np.ndarray        # (n,) float32, ray parameter (distance for unit directions)
    mesh: np.ndarray     # (n,) int32, index into Scene.meshes
    face: np.ndarray     # (n,) int32, face index within that mesh
    u: np.ndarray        # (n,) float32 barycentric of vertex 1
    v: np.ndarray        # (n,) float32 barycentric of vertex 2

    @property
    def hit(self) -> np.ndarray:
        return self.mesh >= 0


@dataclass
class SurfacePoints:
    """Surface attributes at hits, float64: where the AO is integrated."""

    position: np.ndarray          # (n, 3) on the triangle, from the barycentrics
    shading_normal: np.ndarray    # (n, 3) unit, interpolated vertex normal
    geometric_normal: np.ndarray  # (n, 3) unit, the face's winding normal


def validate_mesh(mesh: Mesh, scene_name: str = "") -> None:
    """Raise :class:`UsageError` for mesh data the baker cannot trust."""
    where = f"mesh '{mesh.name}'" + (f" of scene '{scene_name}'" if scene_name else "")
    v = np.asarray(mesh.vertices)
    f = np.asarray(mesh.faces)
    n = np.asarray(mesh.normals)
    if v.ndim != 2 or v.shape[1] != 3:
        raise UsageError(f"{where}: vertices must be (N, 3), got {v.shape}")
    if f.ndim != 2 or f.shape[1] != 3:
        raise UsageError(f"{where}: faces must be (M, 3), got {f.shape}")
    if n.shape != v.shape:
        raise UsageError(f"{where}: normals must match vertices {v.shape}, got {n.shape}")
    if not np.all(np.isfinite(v)):
        bad = int(np.argwhere(~np.isfinite(v).all(axis=1))[0, 0])
        raise UsageError(f"{where}: vertex {bad} is not finite: {v[bad].tolist()}")
    if len(f) and (f.min() < 0 or f.max() >= len(v)):
        bad = int(np.argwhere((f < 0).any(axis=1) | (f >= len(v)).any(axis=1))[0, 0])
        raise UsageError(f"{where}: face {bad} indexes a vertex out of range "
                         f"(0..{len(v) - 1}): {f[bad].tolist()}")


class RayScene:
    """The scene's triangles in Embree, with the mesh data to shade hits.

    ``robust=True`` asks Embree for its watertight (Pluecker) triangle test:
    without it a ray through a shared edge can slip between two triangles,
    which shows as a line of background pixels or of false "open" directions.
    It costs about 15-20% of the ray rate on this machine, a price worth
    paying for a reference.
    """

    def __init__(self, scene: Scene, robust: bool = True) -> None:
        self.scene = scene
        self.meshes: list[Mesh] = []
        self._vertices: list[np.ndarray] = []
        self._normals: list[np.ndarray] = []
        self._faces: list[np.ndarray] = []
        # Imported here, so that the modules importing this one (the commands'
        # options among them) load without the 'eval' extra installed.
        from embreex import rtcore_scene
        from embreex.mesh_construction import TriangleMesh

        self._keep: list[TriangleMesh] = []
        self._embree = rtcore_scene.EmbreeScene(robust=robust)
        geom_to_mesh = []
        for index, mesh in enumerate(scene.meshes):
            validate_mesh(mesh, scene.name)
            if len(mesh.faces) == 0:
                continue
            vertices = np.ascontiguousarray(mesh.vertices, dtype=np.float64)
            faces = np.ascontiguousarray(mesh.faces, dtype=np.int64)
            self._keep.append(TriangleMesh(self._embree, vertices.astype(np.float32),
                                           faces.astype(np.int32)))
            self._vertices.append(vertices)
            self._normals.append(np.asarray(mesh.normals, dtype=np.float64))
            self._faces.append(faces)
            self.meshes.append(mesh)
            geom_to_mesh.append(index)
        self._geom_to_mesh = np.array(geom_to_mesh + [-1], dtype=np.int32)
        lo, hi = scene.bounds()
        self.extent = float(np.linalg.norm(hi - lo))
        self.max_abs = float(max(np.abs(lo).max(initial=0.0), np.abs(hi).max(initial=0.0)))
        self.empty = not self._keep
        if not self.empty:
            # Commit now, single-threaded (see the module docstring).
            one = np.zeros((1, 3), dtype=np.float32)
            self._embree.run(one, np.array([[0.0, 0.0, 1.0]], dtype=np.float32),
                             dists=np.zeros(1, dtype=np.float32), query="OCCLUDED")

    def offset_distance(self, relative: float) -> float:
        """How far to lift ray origins off the surface.

        ``relative`` times the scene's extent, and never less than 64 float32
        ulps of the largest coordinate: the error of an origin rounded to
        float32 plus Embree's own intersection error, which both grow with
        the magnitude of the coordinates rather than with the scene's size.
        """
        return max(relative * self.extent, 64.0 * F32_EPS * self.max_abs, 1e-30)

    # -- queries -------------------------------------------------------------
    def intersect(self, origins: np.ndarray, directions: np.ndarray,
                  tfar: np.ndarray | float) -> Hits:
        """Closest hits (float32 rays; ``tfar`` per ray or one value)."""
        n = len(origins)
        if self.empty or n == 0:
            return Hits(np.full(n, np.inf, np.float32), np.full(n, -1, np.int32),
                        np.full(n, -1, np.int32), np.zeros(n, np.float32),
                        np.zeros(n, np.float32))
        dists = (np.full(n, tfar, dtype=np.float32) if np.isscalar(tfar)
                 else np.array(tfar, dtype=np.float32))  # a copy: Embree writes it
        out = self._embree.run(np.ascontiguousarray(origins, dtype=np.float32),
                               np.ascontiguousarray(directions, dtype=np.float32),
                               dists=dists, query="INTERSECT", output=1)
        geom = out["geomID"]
        mesh = self._geom_to_mesh[np.where(geom >= 0, geom, len(self._geom_to_mesh) - 1)]
        return Hits(out["tfar"], mesh.astype(np.int32),
                    np.where(mesh >= 0, out["primID"], -1).astype(np.int32),
                    out["u"], out["v"])

    def occluded(self, origins: np.ndarray, directions: np.ndarray,
                 tfar: np.ndarray) -> np.ndarray:
        """Raw occlusion query: int32 per ray, -1 where nothing is hit within tfar."""
        if self.empty:
            return np.full(len(origins), -1, dtype=np.int32)
        return self._embree.run(origins, directions, dists=tfar, query="OCCLUDED")

    def hit_distance(self, origins: np.ndarray, directions: np.ndarray,
                     tfar: np.ndarray) -> np.ndarray:
        """Closest-hit distance per ray, ``tfar`` itself where nothing is hit.

        ``tfar`` is overwritten (Embree writes the hit distance into it).
        """
        if self.empty:
            return tfar
        return self._embree.run(origins, directions, dists=tfar, query="DISTANCE")

    # -- shading -------------------------------------------------------------
    def surface(self, hits: Hits, index: np.ndarray | None = None) -> SurfacePoints:
        """Position and normals at the hits selected by ``index`` (default: all hits).

        Positions come from the barycentrics on the float64 triangle, so they
        lie on the triangle's plane (a float32 ``o + t d`` would not), which is
        what the origin offset is measured from.
        """
        if index is None:
            index = np.flatnonzero(hits.hit)
        count = len(index)
        pos = np.empty((count, 3))
        ns = np.empty((count, 3))
        ng = np.empty((count, 3))
        mesh_of = hits.mesh[index]
        for m in np.unique(mesh_of):
            sel = np.flatnonzero(mesh_of == m)
            k = self._geom_index(int(m))
            face = self._faces[k][hits.face[index[sel]]]
            u = hits.u[index[sel]].astype(np.float64)[:, None]
            v = hits.v[index[sel]].astype(np.float64)[:, None]
            w = 1.0 - u - v
            p0, p1, p2 = (self._vertices[k][face[:, i]] for i in range(3))
            n0, n1, n2 = (self._normals[k][face[:, i]] for i in range(3))
            pos[sel] = w * p0 + u * p1 + v * p2
            ns[sel] = w * n0 + u * n1 + v * n2
            ng[sel] = np.cross(p1 - p0, p2 - p0)
        ng_len = np.linalg.norm(ng, axis=1, keepdims=True)
        ng = np.divide(ng, ng_len, out=np.zeros_like(ng), where=ng_len > 0.0)
        ns_len = np.linalg.norm(ns, axis=1, keepdims=True)
        # A zero or non-finite interpolated normal (bad mesh data, or opposite
        # vertex normals cancelling) falls back to the face's own normal.
        good = (ns_len[:, 0] > 1e-20) & np.isfinite(ns_len[:, 0])  # as GBufferFP.glsl
        ns = np.where(good[:, None], ns / np.where(good, ns_len[:, 0], 1.0)[:, None], ng)
        return SurfacePoints(pos, ns, ng)

    def _geom_index(self, mesh_index: int) -> int:
        return int(np.flatnonzero(self._geom_to_mesh[:-1] == mesh_index)[0])
