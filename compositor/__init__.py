"""OGRE-style compositor scripts rendered with moderngl, and an SSAO workbench.

The public API is imported lazily, so ``import compositor`` stays cheap for
commands that never render::

    from compositor import Resources
    from compositor.scene.presets import load_sample

    res = Resources.from_cfg()                    # the package's own scripts
    with res.compile("SSAO/HemisphereMC/CrossBilateralFilter", (640, 480)) as graph:
        frame = graph.render(load_sample("cornell"))
        frame.save("out.png")

``Scene``, ``Mesh`` and ``Camera`` build a scene of your own; ``compositor.testing``
is the pytest plugin for golden images.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

_EXPORTS = {
    "Resources": "compositor.api",
    "Graph": "compositor.api",
    "Frame": "compositor.gl.frame",
    "GLContext": "compositor.gl.context",
    "shared_context": "compositor.gl.context",
    "Camera": "compositor.scene.camera",
    "Scene": "compositor.scene.model",
    "Mesh": "compositor.scene.model",
    "Light": "compositor.scene.model",
    "ChainSpec": "compositor.frontend.chain",
    "RenderGraph": "compositor.graph.model",
    "CompositorError": "compositor.errors",
    "GraphError": "compositor.errors",
    "ShaderError": "compositor.errors",
    "ScriptError": "compositor.errors",
    "ResourceNotFound": "compositor.errors",
}

__all__ = sorted(_EXPORTS) + ["__version__"]


def __dir__() -> list[str]:
    # The lazily imported names are part of the module (tab completion, help()).
    return sorted(set(__all__) | {n for n in globals() if n.startswith("__")})


def __getattr__(name: str) -> Any:
    if name == "__version__":
        from compositor.cli import version
        return version()
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'compositor' has no attribute '{name}'")
    import importlib
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


if TYPE_CHECKING:   # for type checkers and IDEs
    from compositor.api import Graph, Resources
    from compositor.errors import (CompositorError, GraphError, ResourceNotFound, ScriptError,
                                   ShaderError)
    from compositor.gl.context import GLContext, shared_context
    from compositor.gl.frame import Frame
    from compositor.frontend.chain import ChainSpec
    from compositor.graph.model import RenderGraph
    from compositor.scene.camera import Camera
    from compositor.scene.model import Light, Mesh, Scene
