"""Whether a mesh's triangle winding agrees with its vertex normals.

A culling material (OGRE's ``cull_hardware clockwise``, its default) keeps
the faces that are counter-clockwise on screen. That shows the side the
normals light only when the winding agrees with them: meshes from files
come with either winding, and some with both. The scene draws cull as the
material says where the winding agrees, and draw both faces of a mesh
where it does not (:mod:`compositor.gl.scenedraws`), which is the picture
such a mesh had before culling was honoured.
"""
from __future__ import annotations

import numpy as np

from compositor.scene.model import Mesh


def winding_agrees(mesh: Mesh) -> bool:
    """True when no triangle faces away from its vertex normals: the
    counter-clockwise face normal and the sum of its three vertex normals
    point into the same half-space. Degenerate triangles and zero or
    non-finite normals say nothing either way; a mesh with none that says
    anything agrees (culling it loses nothing the normals would light)."""
    if len(mesh.faces) == 0:
        return True
    v = np.asarray(mesh.vertices, dtype=np.float64)
    n = np.asarray(mesh.normals, dtype=np.float64)
    f = np.asarray(mesh.faces, dtype=np.int64)
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    face = np.cross(b - a, c - a)
    normal = n[f[:, 0]] + n[f[:, 1]] + n[f[:, 2]]
    with np.errstate(invalid="ignore", over="ignore"):
        d = np.einsum("ij,ij->i", face, normal)
    # NaN (a non-finite normal) compares false: it does not disagree
    return not bool(np.any(d < 0.0))
