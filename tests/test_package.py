"""What ``import compositor`` shows a user: the main classes, docstrings, version."""
from __future__ import annotations

from importlib import metadata
from pathlib import Path

import compositor


def test_dir_shows_the_main_classes():
    names = dir(compositor)
    for name in ("Resources", "Graph", "Frame", "Scene", "Mesh", "Camera", "CompositorError",
                 "__version__"):
        assert name in names
    assert "TYPE_CHECKING" not in names and "Any" not in names


def test_version():
    assert compositor.__version__ == metadata.version("ogre-compositor")


def test_frame_and_mesh_have_docstrings():
    from compositor import Frame, Mesh
    assert "keep=" in Frame.__doc__ and "stale" in Frame.__doc__
    assert "counter-clockwise" in Mesh.__doc__ and "material" in Mesh.__doc__
    for cls in (compositor.Resources, compositor.Graph, compositor.Scene, compositor.Camera):
        assert cls.__doc__ and cls.__doc__.strip(), cls


def test_py_typed_marks_the_package_typed():
    assert (Path(compositor.__file__).parent / "py.typed").is_file()
