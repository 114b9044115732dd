"""The frame graph: passes that declare the versions of surfaces they read
and write, culled from the output backwards, with lifetimes and pooled
textures. It knows no script, definition or GL: a front end
(:mod:`compositor.frontend` for OGRE's compositor scripts) emits its passes,
each with a kind and a payload the graph never looks inside.
"""
from __future__ import annotations

import importlib
import warnings
from typing import Any

from compositor.graph.compile import finish
from compositor.graph.describe import describe, to_dot
from compositor.graph.model import (DEPTH, OUTPUT, Dependencies, LogicalTexture, PassNode,
                                    Persistence, PixelFormat, RenderGraph, Segment, Surface,
                                    TextureDesc, Version)
from compositor.graph.pool import TexturePool
from compositor.graph.textures import Limits

__all__ = [
    "finish", "describe", "to_dot", "DEPTH", "OUTPUT", "Dependencies", "LogicalTexture",
    "PassNode", "Persistence", "PixelFormat", "RenderGraph", "Segment", "Surface",
    "TextureDesc", "Version", "TexturePool", "Limits",
]

#: Names this package exported before the OGRE front end left it: resolved
#: by name on first use, with a DeprecationWarning, so the graph's own code
#: never depends on the front end (tests/test_architecture.py).
_MOVED = {name: "compositor.frontend" for name in
          ("BuildOptions", "build_graph", "Catalog", "ChainSpec", "chain_spec",
           "SCENE_COMPOSITOR")}


def __getattr__(name: str) -> Any:
    module = _MOVED.get(name)
    if module is None:
        raise AttributeError(f"module 'compositor.graph' has no attribute '{name}'")
    warnings.warn(f"compositor.graph.{name} is now {module}.{name}", DeprecationWarning,
                  stacklevel=2)
    return getattr(importlib.import_module(module), name)
