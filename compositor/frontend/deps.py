"""Recording what a pass is built from, as the build resolves it.

Each pass's :attr:`~compositor.graph.model.PassNode.deps` gets the
definitions it uses (its compositor, each material, program and
shared_params block, kept by value so an edit that moves or changes one is
seen even when no file it names changed) and the files: the script of each
definition, every GLSL file its programs read (``#include`` s followed, the
rule the executor compiles with: :mod:`.sources`) and every image a texture
unit samples. The graph's own :attr:`~compositor.graph.model.RenderGraph.deps`
get the chain and its compositors. Hot reload reads them
(:mod:`compositor.viewer.deps`).
"""
from __future__ import annotations

from typing import Any

from compositor.errors import CompositorError
from compositor.frontend.catalog import Catalog
from compositor.frontend.cubemaps import cube_face_files
from compositor.frontend.payloads import ResolvedPass
from compositor.frontend.sources import source_files
from compositor.graph.model import Dependencies


def record_definition(deps: Dependencies, kind: str, name: str, defn: Any) -> None:
    """``defn`` (a definition of ``kind`` of :data:`compositor.library.KINDS`)
    and the script it was read from."""
    loc = getattr(defn, "loc", None)
    deps.add_definition(kind, name, defn, getattr(loc, "file", None))


def record_material(deps: Dependencies, catalog: Catalog, rp: ResolvedPass) -> None:
    """One resolved material pass: the material, its programs (the name the
    material used, when a unified program delegated), their shared
    parameters and source files, and its texture units' images."""
    record_definition(deps, "material", rp.material.name, rp.material)
    for prog in rp.programs.values():
        record_definition(deps, "program", prog.defn.name, prog.defn)
        if prog.ref_name != prog.defn.name:
            record_definition(deps, "program", prog.ref_name, catalog.programs.get(prog.ref_name))
        for p in prog.params:
            if p.kind == "shared_ref":
                record_definition(deps, "shared_params", p.name,
                                  catalog.shared_params.get(p.name))
        for file in source_files(catalog, prog):
            deps.add_file(file, f"program {prog.defn.name}")
    for unit in rp.units:
        if unit.kind != "file":
            continue
        faces = (cube_face_files(unit.defn) if unit.defn is not None
                 and unit.defn.texture_type == "cubic" else None)
        for name in faces or [unit.file]:
            try:
                rf = catalog.find_file(name, unit.group)
            except CompositorError:
                continue
            if rf is not None:
                deps.add_file(rf.display, f"texture {unit.file} of material {rp.material.name}")
