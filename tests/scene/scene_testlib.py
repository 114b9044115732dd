"""Helpers of the scene tests (a module name unique in the whole suite)."""
from __future__ import annotations

import numpy as np
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh

from compositor.scene.camera import Camera
from compositor.scene.model import Scene


def embree(scene: Scene) -> rtcore_scene.EmbreeScene:
    """An Embree scene with one geometry per mesh (geomID = mesh index)."""
    es = rtcore_scene.EmbreeScene()
    for m in scene.meshes:
        TriangleMesh(es, np.ascontiguousarray(m.vertices, dtype=np.float32),
                     np.ascontiguousarray(m.faces, dtype=np.int32))
    return es


def cast(es, origins: np.ndarray, dirs: np.ndarray) -> dict:
    origins = np.ascontiguousarray(np.broadcast_to(origins, dirs.shape), dtype=np.float32)
    return es.run(origins, np.ascontiguousarray(dirs, dtype=np.float32), output=1)


def primary(scene: Scene, width: int = 160, height: int = 120, camera: Camera | None = None):
    """(hits dict, ray directions (N, 3), camera) of the camera's pixel rays."""
    cam = camera or scene.camera
    origin, dirs = cam.world_rays(width, height)
    dirs = dirs.reshape(-1, 3)
    return cast(embree(scene), origin[None, :], dirs), dirs, cam


def project(camera: Camera, points: np.ndarray, aspect: float) -> np.ndarray:
    """Normalised device coordinates (N, 3) of world points."""
    p = np.hstack([np.asarray(points, dtype=np.float64), np.ones((len(points), 1))])
    clip = (camera.projection_matrix(aspect) @ camera.view_matrix() @ p.T).T
    assert np.all(clip[:, 3] > 0), "a point is behind the camera"
    return clip[:, :3] / clip[:, 3:4]


def box_corners(lo, hi) -> np.ndarray:
    return np.array([[hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1],
                      hi[2] if i & 4 else lo[2]] for i in range(8)], dtype=np.float64)


def winding_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    return n / np.linalg.norm(n, axis=1, keepdims=True)
