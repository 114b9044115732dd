"""Scene data: meshes in world space with the material each is drawn with.

Plain numpy data, no GL: the executor uploads it, the reference baker builds
its Embree scene from it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from compositor.scene.camera import Camera


@dataclass
class Mesh:
    """One mesh of a :class:`Scene`: triangles in world space and the material
    script they are drawn with.

    Arrays are per vertex (``vertices``, ``normals``, optional ``uvs``) and per
    face (``faces``: three vertex indices, counter-clockwise seen from the
    front). ``material`` names a ``material`` of the resource group; the
    G-buffer pass of a chain draws it with that material's technique of the
    pass's scheme. Build one from numpy arrays, or load files with
    :func:`compositor.scene.load.load_mesh`.
    """

    name: str
    vertices: np.ndarray          # (N, 3) float32, world space
    normals: np.ndarray           # (N, 3) float32, unit
    faces: np.ndarray             # (M, 3) uint32, counter-clockwise = front
    uvs: np.ndarray | None = None  # (N, 2) float32
    material: str = "BaseWhite"   # the material script name it is drawn with
    #: Further vertex attributes by OGRE's GLSL names (``tangent``, ``binormal``,
    #: ``colour``, ``secondary_colour``, ``uv1``..``uv7``): (N, k) float32.
    attributes: dict[str, np.ndarray] = field(default_factory=dict)


@dataclass(frozen=True)
class Light:
    """The scene's one light, read by the auto constants ``light_*``.

    A ``directional`` light shines along ``direction``; a ``point`` light sits
    at ``position``. ``space`` "view" fixes the light to the camera (it moves
    with it, a light over the viewer's shoulder by default); "world" fixes it
    in the scene.
    """

    type: Literal["directional", "point"] = "directional"
    direction: tuple[float, float, float] = (0.3, -0.5, -1.0)
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    space: Literal["view", "world"] = "view"
    diffuse: tuple[float, float, float] = (0.8, 0.8, 0.8)
    specular: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Fog:
    """The scene's fog, as OGRE's SceneManager::setFog: passes without
    programs blend towards ``colour`` by the distance from the eye (``linear``
    from ``start`` to ``end``, ``exp`` and ``exp2`` by ``density``), unless
    their ``fog_override`` says otherwise. Read by the auto constants
    ``fog_colour`` and ``fog_params``."""

    mode: Literal["none", "linear", "exp", "exp2"] = "none"
    colour: tuple[float, float, float] = (1.0, 1.0, 1.0)
    density: float = 0.001
    start: float = 0.0
    end: float = 1.0


@dataclass
class Scene:
    name: str
    meshes: list[Mesh] = field(default_factory=list)
    camera: Camera = field(default_factory=Camera)
    background: tuple[float, float, float, float] = (0.5, 0.5, 0.5, 1.0)
    source: str = ""              # file it came from, for messages and cache keys
    light: Light = field(default_factory=Light)
    ambient: tuple[float, float, float] = (0.2, 0.2, 0.2)
    fog: Fog = field(default_factory=Fog)
    #: What loading left out on purpose (an OGRE mesh's skeleton), for listings.
    notes: list[str] = field(default_factory=list)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        if not self.meshes:
            z = np.zeros(3)
            return z, z
        lo = np.min([m.vertices.min(axis=0) for m in self.meshes], axis=0)
        hi = np.max([m.vertices.max(axis=0) for m in self.meshes], axis=0)
        return lo.astype(np.float64), hi.astype(np.float64)

    @property
    def extent(self) -> float:
        """Length of the bounding-box diagonal: the scene's scale."""
        lo, hi = self.bounds()
        return float(np.linalg.norm(hi - lo))

    @property
    def triangle_count(self) -> int:
        return int(sum(len(m.faces) for m in self.meshes))
