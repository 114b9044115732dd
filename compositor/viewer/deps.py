"""Which files and definitions a compiled graph depends on.

Hot reload rebuilds a graph only when something it uses changed. The build
has recorded it (:mod:`compositor.frontend.deps`): the graph's own
dependencies (the chain, when declared in a script, and each compositor of
the chain) and each live pass's (its compositor; each material it draws
with, its programs, every GLSL file they read with ``#include`` s followed,
every image a texture unit samples). Here they are gathered, with what only
the scene decides: the material every mesh of the scene is drawn with in
each scene pass (or the scheme's fallback), asked of the pass's resolver,
and the scene's mesh file.

The definitions are kept by value: after a script edit the new library's
definitions are compared with them, which catches what file names alone
miss (an edit of a file that another imports, a material whose base moved
to another file). Definitions are dataclasses and compare by value, source
positions included: a line added above a material rebuilds the graph, so
that later errors point at the right line.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from compositor.frontend.catalog import Catalog
from compositor.graph.model import Dependencies, PassNode, RenderGraph

if TYPE_CHECKING:
    from compositor.scene.model import Scene

__all__ = ["Dependencies", "graph_dependencies", "scene_materials"]


def graph_dependencies(plan: RenderGraph, catalog: Catalog | None = None,
                       scene: "Scene | None" = None) -> Dependencies:
    """What ``plan`` uses, as its build recorded it; ``scene``: the scene it
    draws. (``catalog``, the one ``plan`` was built from, is no longer
    needed: the passes' resolvers hold it.)"""
    deps = Dependencies()
    deps.update(plan.deps)
    for p in plan.live_passes:
        deps.update(p.deps)
        if p.kind == "render_scene" and scene is not None:
            deps.update(p.payload.materials.dependencies(m.material for m in scene.meshes))
    if scene is not None and scene.source:
        from pathlib import Path
        deps.add_file(str(Path(scene.source).resolve()), f"scene {scene.name}")
    return deps


def scene_materials(catalog: Catalog | None, scene: "Scene", p: PassNode) -> set[str]:
    """The material each mesh is drawn with in scene pass ``p`` (as the
    executor picks it; ``catalog`` is the pass's resolver's)."""
    return p.payload.materials.of_meshes(m.material for m in scene.meshes)
