"""Writing scenes as binary glTF (GLB), the format of the built-in scenes.

GLB keeps what the SSAO workbench needs and other formats lose: float32
positions, per-vertex normals and texture coordinates as stored (no
re-merging, no recomputing), the material name of a mesh with texture
coordinates, one named node per mesh, several meshes in one file, and a defined convention
(right-handed, +Y up, counter-clockwise front faces), so that
:func:`compositor.scene.load.load_mesh` reads back exactly what was written.
"""
from __future__ import annotations

from pathlib import Path
from typing import Iterable

import numpy as np
import trimesh

from compositor.scene.model import Mesh


def to_trimesh_scene(meshes: Iterable[Mesh]) -> trimesh.Scene:
    scene = trimesh.Scene()
    for mesh in meshes:
        tm = trimesh.Trimesh(vertices=np.asarray(mesh.vertices, dtype=np.float64),
                             faces=np.asarray(mesh.faces, dtype=np.int64),
                             vertex_normals=np.asarray(mesh.normals, dtype=np.float64),
                             process=False)
        if mesh.uvs is not None:
            # glTF keeps a primitive's material name only beside its texture
            # coordinates; the loader maps the name back to a script material
            tm.visual = trimesh.visual.TextureVisuals(
                uv=np.asarray(mesh.uvs, dtype=np.float64),
                material=trimesh.visual.material.PBRMaterial(name=mesh.material))
        scene.add_geometry(tm, node_name=mesh.name, geom_name=mesh.name)
    return scene


def glb_bytes(meshes: Iterable[Mesh]) -> bytes:
    return to_trimesh_scene(meshes).export(file_type="glb", include_normals=True)


def save_glb(meshes: Iterable[Mesh], path: str | Path) -> Path:
    """Write ``meshes`` (world space, one node each, named by mesh name) to ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(glb_bytes(meshes))
    return path
