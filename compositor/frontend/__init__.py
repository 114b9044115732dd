"""The OGRE front end of the frame graph: compositor definitions (a chain of
compositors from a :class:`Catalog` of libraries) turned into graph passes.

Here OGRE's meaning lives: which compositors and textures a chain has,
``input previous`` and ``target_output``, material techniques and schemes,
GLSL programs and the files they read, texture units, pixel format names,
and what each pass type reads and writes. It hands :mod:`compositor.graph`
passes with a kind, an opaque payload (:mod:`.payloads`) and their declared
reads and writes; the graph culls them and assigns lifetimes.
"""
from compositor.frontend.build import BuildOptions, build_graph
from compositor.frontend.catalog import Catalog
from compositor.frontend.chain import ChainLike, ChainSpec, chain_spec
from compositor.frontend.payloads import (SCENE_COMPOSITOR, ClearPass, Instance, QuadPass,
                                          ResolvedPass, ResolvedProgram, ScenePass, UnitBinding)
from compositor.frontend.scene import SceneMaterials

__all__ = [
    "BuildOptions", "build_graph", "Catalog", "ChainLike", "ChainSpec", "chain_spec",
    "SCENE_COMPOSITOR", "ClearPass", "Instance", "QuadPass", "ResolvedPass", "ResolvedProgram",
    "ScenePass", "UnitBinding", "SceneMaterials",
]
