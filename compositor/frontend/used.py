"""The script errors of what a render graph uses.

A script error does not stop the rest of a group from loading (as in OGRE),
so a material whose ``param_named`` has a misspelled type still exists, minus
that line, and renders with a wrong value or black. ``check`` reports such
errors; a render of a graph that uses the object must fail on them too
rather than succeed in silence. An error belongs to an object when it lies
in the object's text: from the line the object starts on to the line the
next top-level object of the same file starts on.
"""
from __future__ import annotations

import bisect
from typing import Iterable, Iterator, Mapping

from compositor.errors import ScriptError, SourceLoc
from compositor.frontend.catalog import Catalog
from compositor.graph.model import RenderGraph
from compositor.library import Library, all_definitions


def used_locations(plan: RenderGraph, catalog: Catalog) -> Iterator[tuple[str, SourceLoc]]:
    """(what, where it starts) of every compositor, material and program the
    graph's live passes use."""
    for inst in plan.instances:
        if inst.defn is not None:
            yield f"compositor '{inst.defn.name}'", inst.defn.loc
    for p in plan.live_passes:
        names = [p.payload.material] if p.kind == "render_quad" and p.payload.material else []
        if p.kind == "render_scene" and p.payload.scheme_fallback:
            names.append(p.payload.scheme_fallback)
        for rp in (p.payload.passes if p.kind == "render_quad" else ()):
            yield f"material '{rp.material.name}'", rp.material.loc
            # Inherited techniques, passes and units keep the lines of the base
            # material they were copied from: its errors are this pass's too.
            yield f"technique of '{rp.material.name}'", getattr(rp.technique, "loc", None)
            yield f"pass of '{rp.material.name}'", rp.defn.loc
            for u in rp.units:
                yield f"texture_unit of '{rp.material.name}'", u.loc
            for prog in rp.programs.values():
                yield f"program '{prog.defn.name}'", prog.defn.loc
                yield f"program reference of '{rp.material.name}'", prog.ref_loc
        for name in names:
            mat = catalog.materials.get(name)
            if mat is not None:
                yield f"material '{name}'", mat.loc


def _starts(libraries: Iterable[Library]) -> dict[str, list[int]]:
    """file -> sorted first lines of its top-level objects."""
    starts: dict[str, set[int]] = {}
    for lib in libraries:
        for d in [d for _, d in all_definitions(lib)] + lib.unknown:
            loc = getattr(d, "loc", None)
            if loc is not None and loc.line > 0:
                starts.setdefault(loc.file, set()).add(loc.line)
    return {f: sorted(lines) for f, lines in starts.items()}


def errors_of_used(plan: RenderGraph, catalog: Catalog,
                   libraries: Mapping[str, Library] | None = None) -> list[ScriptError]:
    """The script errors (not warnings) inside the objects ``plan`` uses, in
    file order, each once."""
    return errors_within([loc for _, loc in used_locations(plan, catalog)], catalog, libraries)


def errors_of_chain(names: Iterable[str], catalog: Catalog,
                    libraries: Mapping[str, Library] | None = None) -> list[ScriptError]:
    """The script errors inside the compositors ``names`` (those a chain
    that failed to build names): the likely cause, to report first."""
    locs = [catalog.compositors[n].loc for n in names if n in catalog.compositors]
    return errors_within(locs, catalog, libraries)


def errors_within(locs: Iterable[SourceLoc | None], catalog: Catalog,
                  libraries: Mapping[str, Library] | None = None) -> list[ScriptError]:
    """The script errors inside the objects that start at ``locs``."""
    libs = list((libraries if libraries is not None else catalog.libraries).values())
    errors = [d for lib in libs for d in lib.errors if d.loc.line > 0]
    if not errors:
        return []
    starts = _starts(libs)
    spans: dict[str, list[tuple[int, float]]] = {}
    for loc in locs:
        if loc is None or loc.line <= 0:
            continue
        lines = starts.get(loc.file, [loc.line])
        i = bisect.bisect_right(lines, loc.line)
        end = lines[i] if i < len(lines) else float("inf")
        spans.setdefault(loc.file, []).append((loc.line, end))
    found: list[ScriptError] = []
    seen: set[tuple[str, int, int, str]] = set()
    for e in errors:
        key = (e.loc.file, e.loc.line, e.loc.column, e.message)
        if key in seen:
            continue
        if any(a <= e.loc.line < b for a, b in spans.get(e.loc.file, ())):
            seen.add(key)
            found.append(e)
    return found
