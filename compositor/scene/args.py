"""The scene options shared by ``render``, ``sheet``, ``bench`` (and ``scenes``).

    --sample NAME        a built-in scene of samples.cfg (default: cornell)
    --mesh FILE          any mesh file trimesh reads, or OGRE's .mesh/.mesh.xml,
                         instead of --sample
    --material NAME      draw every mesh with this material (default: the
                         materials the file names, BaseWhite where it names none)
    --camera PX,PY,PZ,TX,TY,TZ[,FOVY[,NEAR,FAR]]
                         the camera (with --mesh: default frames the scene;
                         with --sample: replaces the sample's camera)

A command calls :func:`add_scene_arguments` on its parser and
:func:`scene_from_args` on the parsed arguments.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from compositor.scene.camera import Camera
from compositor.scene.model import Scene

CAMERA_METAVAR = "PX,PY,PZ,TX,TY,TZ[,FOVY[,NEAR,FAR]]"


def parse_camera(text: str) -> Camera:
    """argparse type of ``--camera``: a bad value is a usage message, not a traceback."""
    from compositor.errors import UsageError

    try:
        return Camera.parse(text)
    except UsageError as exc:
        raise argparse.ArgumentTypeError(str(exc).replace("--camera ", "")) from None


def add_scene_arguments(parser: argparse.ArgumentParser,
                        default_sample: str | None = "cornell") -> None:
    group = parser.add_argument_group("scene")
    which = group.add_mutually_exclusive_group()
    which.add_argument("--sample", metavar="NAME", default=None,
                       help="a built-in scene from samples.cfg"
                            + (f" (default: {default_sample})" if default_sample else ""))
    which.add_argument("--mesh", metavar="FILE", type=Path, default=None,
                       help="a mesh file (OBJ, PLY, GLB/glTF, STL, OFF, OGRE .mesh, ...) "
                            "instead of --sample")
    group.add_argument("--material", metavar="NAME", default=None,
                       help="draw every mesh with this material (default: the materials the "
                            "mesh file names, BaseWhite where it names none)")
    group.add_argument("--camera", metavar=CAMERA_METAVAR, type=parse_camera, default=None,
                       help="camera position and target (and vertical field of view in "
                            "degrees, near and far); default: the sample's, or one that "
                            "frames the mesh")
    group.add_argument("--samples-cfg", metavar="FILE", type=Path, default=None,
                       help=argparse.SUPPRESS)
    parser.set_defaults(_default_sample=default_sample)


def scene_from_args(args: argparse.Namespace) -> Scene:
    """The scene the options name; user errors are CompositorErrors."""
    from compositor.errors import UsageError
    from compositor.scene.load import load_mesh
    from compositor.scene.presets import load_sample

    camera = getattr(args, "camera", None)
    mesh = getattr(args, "mesh", None)
    material = getattr(args, "material", None)
    if mesh is not None:
        return load_mesh(mesh, camera=camera, material=material)
    name = getattr(args, "sample", None) or getattr(args, "_default_sample", None)
    if not name:
        raise UsageError("give a scene: --sample NAME or --mesh FILE")
    scene = load_sample(name, getattr(args, "samples_cfg", None))
    if camera is not None:
        scene.camera = camera
    if material is not None:
        for m in scene.meshes:
            m.material = material
    return scene
