"""Which files and definitions a compiled graph depends on.

Hot reload rebuilds a graph only when something it uses changed, so this
walks a graph's plan (no GL) and lists:

- the script file of every definition it uses: the chain (when declared in
  a script), each compositor of the chain, each material its live passes
  draw with (quad materials, and for scene passes the material of every mesh
  of the scene, or the scheme's fallback material), each program;
- every GLSL file those programs read, ``#include`` s followed (the same
  expansion the executor compiles);
- every image file a texture unit samples;
- the scene's mesh file.

It also keeps the definitions themselves: after a script edit the new
library's definitions are compared with them, which catches what file names
alone miss (an edit of a file that another imports, a material whose base
moved to another file). Definitions are dataclasses and compare by value,
source positions included: a line added above a material rebuilds the graph,
so that later errors point at the right line.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from compositor.errors import CompositorError
from compositor.frontend.catalog import Catalog
from compositor.frontend.materials import resolve_material
from compositor.frontend.payloads import ResolvedPass
from compositor.graph.model import PassNode, RenderGraph

if TYPE_CHECKING:
    from compositor.scene.model import Scene

#: (kind, name) of a definition: kind is a name of compositor.library.KINDS.
DefKey = tuple[str, str]


@dataclass
class Dependencies:
    #: file (resource display path) -> what uses it ("material SSAO/Crytek", ...)
    files: dict[str, set[str]] = field(default_factory=dict)
    definitions: dict[DefKey, Any] = field(default_factory=dict)

    def add_file(self, path: str | None, user: str) -> None:
        if path and not path.startswith("<"):
            self.files.setdefault(path, set()).add(user)

    def add_definition(self, kind: str, name: str, defn: Any) -> None:
        if defn is None:
            return
        self.definitions[(kind, name)] = defn
        loc = getattr(defn, "loc", None)
        self.add_file(getattr(loc, "file", None), f"{kind} {name}")

    def uses(self, path: str) -> bool:
        return path in self.files

    def users(self, paths: set[str]) -> list[str]:
        """Who uses any of ``paths``, for messages."""
        return sorted({u for p in paths for u in self.files.get(p, ())})

    def changed_definitions(self, catalog: Catalog) -> list[str]:
        """Definitions that differ in ``catalog`` (or are gone), as "kind name"."""
        out = []
        for (kind, name), old in self.definitions.items():
            new = catalog.get(kind, name)
            if new != old:
                out.append(f"{kind} {name}")
        return out


def graph_dependencies(plan: RenderGraph, catalog: Catalog, scene: "Scene | None" = None
                       ) -> Dependencies:
    """What ``plan`` (compiled from ``catalog``) uses; ``scene``: the scene it draws."""
    deps = Dependencies()
    chain = catalog.chains.get(plan.chain_name)
    if chain is not None:
        deps.add_definition("chain", chain.name, chain)
    for inst in plan.instances:
        if inst.defn is not None:
            deps.add_definition("compositor", inst.defn.name, inst.defn)
    for p in plan.live_passes:
        if p.kind == "render_quad":
            for rp in p.payload.passes:
                _add_pass(deps, catalog, rp)
        if p.kind == "render_scene" and scene is not None:
            for material in scene_materials(catalog, scene, p):
                try:
                    passes = resolve_material(catalog, material, p.payload.scheme, p.loc)
                except CompositorError:
                    continue        # the executor reports it when it draws the scene
                for rp in passes:
                    _add_pass(deps, catalog, rp)
    if scene is not None and scene.source:
        from pathlib import Path
        deps.add_file(str(Path(scene.source).resolve()), f"scene {scene.name}")
    return deps


def scene_materials(catalog: Catalog, scene: "Scene", p: PassNode) -> set[str]:
    """The material each mesh is drawn with in pass ``p`` (as the executor picks it)."""
    return p.payload.materials.of_meshes(m.material for m in scene.meshes)


def _add_pass(deps: Dependencies, catalog: Catalog, rp: ResolvedPass) -> None:
    from compositor.gl.programs import load_source

    deps.add_definition("material", rp.material.name, rp.material)
    for prog in rp.programs.values():
        deps.add_definition("program", prog.defn.name, prog.defn)
        if prog.ref_name != prog.defn.name:
            deps.add_definition("program", prog.ref_name, catalog.programs.get(prog.ref_name))
        for p in prog.params:
            if p.kind == "shared_ref":
                deps.add_definition("shared_params", p.name, catalog.shared_params.get(p.name))
        user = f"program {prog.defn.name}"
        try:
            source = load_source(catalog, prog)
        except CompositorError:
            try:
                deps.add_file(catalog.find_file(prog.source, prog.group).display, user)
            except CompositorError:
                pass
            continue
        for file in {f for f, _ in source.origin}:
            deps.add_file(file, user)
    for unit in rp.units:
        if unit.kind == "file":
            try:
                rf = catalog.find_file(unit.file, unit.group)
            except CompositorError:
                continue
            deps.add_file(rf.display, f"texture {unit.file} of material {rp.material.name}")
