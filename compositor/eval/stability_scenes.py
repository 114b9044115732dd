"""The scenes of the numerical-stability sweep, each built for one extreme.

Every builder returns a plain :class:`~compositor.scene.model.Scene` that the
rasteriser and the ray-traced reference both take, so each case has a
ground truth:

* ``cornell`` and its variants: the sample's room with the camera's near and
  far planes moved (:func:`with_clip`), scaled as a whole (:func:`scaled`),
  or its normals broken (:func:`broken_normals`: zero, NaN or flipped, given
  to the G-buffer directly through a ``Scene``), or the same normals written
  to an OBJ file and read back through :func:`compositor.scene.load.load_mesh`
  (:func:`through_obj`), which repairs zero ones and keeps flipped ones;
* :func:`grazing_plane`: one large plane seen at an angle to its normal (an
  open plane: AO 1 everywhere, up to the horizon, sky above);
* :func:`sphere_in_void`: a sphere filling a tenth of the view, the rest
  background; :func:`empty`: no geometry at all;
* :func:`depth_step`: a near plane in front of a wall 1000 times farther
  away, a depth discontinuity across the middle of the view.
"""
from __future__ import annotations

import math
import tempfile
from dataclasses import replace
from pathlib import Path
from typing import Any, Literal

import numpy as np

from compositor.scene.camera import Camera
from compositor.scene.model import Mesh, Scene
from compositor.scene.primitives import MeshBuilder, sphere


def cornell() -> Scene:
    from compositor.scene.presets import load_sample

    return load_sample("cornell")


def with_clip(scene: Scene, near: float, far: float) -> Scene:
    """The scene with its camera's near and far planes moved."""
    return replace(scene, camera=scene.camera.with_(near=near, far=far))


def with_camera(scene: Scene, **changes: Any) -> Scene:
    """The scene with its camera changed (``fovy=``, ``near=``, ...)."""
    return replace(scene, camera=scene.camera.with_(**changes))


def scaled(scene: Scene, factor: float) -> Scene:
    """The whole scene, camera and clip planes scaled by ``factor`` about the origin."""
    meshes = [replace(m, vertices=(m.vertices.astype(np.float64) * factor).astype(np.float32))
              for m in scene.meshes]
    c = scene.camera
    cam = c.with_(position=tuple(factor * x for x in c.position),
                  target=tuple(factor * x for x in c.target),
                  near=c.near * factor, far=c.far * factor)
    return replace(scene, meshes=meshes, camera=cam, name=f"{scene.name} x{factor:g}")


NormalDamage = Literal["zero", "nan", "flipped"]


def broken_normals(scene: Scene, damage: NormalDamage) -> Scene:
    """The scene with every vertex normal zero, NaN or negated."""
    meshes = []
    for m in scene.meshes:
        n = m.normals.astype(np.float32)
        if damage == "zero":
            n = np.zeros_like(n)
        elif damage == "nan":
            n = np.full_like(n, np.nan)
        elif damage == "flipped":
            n = -n
        else:
            raise ValueError(f"unknown normal damage '{damage}'")
        meshes.append(replace(m, normals=n))
    return replace(scene, meshes=meshes, name=f"{scene.name} ({damage} normals)")


def write_obj(scene: Scene, path: Path) -> Path:
    """The scene's meshes as an OBJ file, one ``o`` object per mesh, with its normals."""
    lines = ["# written by compositor.eval.stability_scenes"]
    base = 1
    for m in scene.meshes:
        lines.append(f"o {m.name or 'mesh'}")
        lines.extend(f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in m.vertices.astype(np.float64))
        lines.extend(f"vn {x:.9g} {y:.9g} {z:.9g}" for x, y, z in m.normals.astype(np.float64))
        for a, b, c in m.faces.astype(np.int64) + base:
            lines.append(f"f {a}//{a} {b}//{b} {c}//{c}")
        base += len(m.vertices)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def through_obj(scene: Scene) -> Scene:
    """The scene written to an OBJ file and loaded back with ``load_mesh`` (the
    path a user's mesh file takes), with the original camera."""
    from compositor.scene.load import load_mesh

    with tempfile.TemporaryDirectory(prefix="stability-") as tmp:
        path = write_obj(scene, Path(tmp) / "scene.obj")
        loaded = load_mesh(path, camera=scene.camera)
    return replace(loaded, name=f"{scene.name} (OBJ)", background=scene.background)


def _plane(half: float, y: float = 0.0, name: str = "plane") -> Mesh:
    b = MeshBuilder()
    b.quad((-half, y, -half), (half, y, -half), (half, y, half), (-half, y, half),
           facing=(0.0, 1.0, 0.0))
    return b.mesh(name)


def grazing_plane(angle: float, height: float = 1.0) -> Scene:
    """A camera ``height`` above the plane y = 0, its view axis ``angle`` degrees
    from the plane's normal (0: looking straight down, 90: along the plane).

    The plane reaches 50 times past where the view axis meets it, so it
    spans the view's lower part out to a horizon with background above.
    """
    if not 0.0 <= angle < 90.0:
        raise ValueError("angle must be in [0, 90)")
    a = math.radians(angle)
    reach = height * math.tan(a)
    half = 50.0 * max(reach, height)
    if angle == 0.0:
        cam = Camera(position=(0.0, height, 0.0), target=(0.0, 0.0, 0.0), up=(0.0, 0.0, -1.0),
                     fovy=45.0, near=0.01 * height, far=4.0 * half)
    else:
        cam = Camera(position=(0.0, height, 0.0), target=(0.0, 0.0, -reach), fovy=45.0,
                     near=0.01 * height, far=4.0 * half)
    return Scene(f"plane at {angle:g} degrees", [_plane(half)], cam)


def sphere_in_void() -> Scene:
    """A unit sphere ten units in front of the camera: most pixels see nothing."""
    b = MeshBuilder()
    sphere(b, (0.0, 0.0, 0.0), 1.0, subdivisions=3)
    cam = Camera(position=(0.0, 0.0, 10.0), target=(0.0, 0.0, 0.0), fovy=45.0, near=0.1,
                 far=100.0)
    return Scene("sphere in the void", [b.mesh("sphere")], cam)


def empty() -> Scene:
    """No geometry: every pixel is background."""
    return Scene("empty", [], Camera())


def depth_step(ratio: float = 1000.0) -> Scene:
    """A plane one unit from the eye covering the left half of the view, and a
    wall ``ratio`` units away behind everything: a depth jump of ``ratio``."""
    near = MeshBuilder()
    near.quad((-10.0, -10.0, -1.0), (0.0, -10.0, -1.0), (0.0, 10.0, -1.0), (-10.0, 10.0, -1.0),
              facing=(0.0, 0.0, 1.0))
    far = MeshBuilder()
    s = ratio * 2.0
    far.quad((-s, -s, -ratio), (s, -s, -ratio), (s, s, -ratio), (-s, s, -ratio),
             facing=(0.0, 0.0, 1.0))
    cam = Camera(position=(0.0, 0.0, 0.0), target=(0.0, 0.0, -1.0), fovy=45.0, near=0.05,
                 far=2.0 * ratio)
    return Scene(f"depth step 1:{ratio:g}", [near.mesh("near"), far.mesh("far")], cam)


def wide_camera(camera: Camera, size: tuple[int, int], reference_aspect: float = 4.0 / 3.0
                ) -> Camera:
    """``camera`` with its vertical field of view narrowed for a very wide
    viewport, so its horizontal field of view is that of a ``reference_aspect``
    view (the scene fills the width instead of a sliver of a 180-degree view)."""
    w, h = size
    aspect = w / h
    if aspect <= reference_aspect:
        return camera
    t = math.tan(math.radians(camera.fovy) / 2.0) * reference_aspect / aspect
    return camera.with_(fovy=math.degrees(2.0 * math.atan(t)))
