"""Files that definitions name: a program's GLSL ``source`` and a texture
unit's image, looked up as the graph will look them up (in the definition's
own group, :meth:`compositor.frontend.catalog.Catalog.find_file`), so that
``check`` reports a missing one at the script line naming it instead of the
first render failing on it.
"""
from __future__ import annotations

from typing import Iterator, Mapping

from compositor.defs.model import MaterialDef, TextureUnitDef
from compositor.errors import ResourceNotFound, ScriptError, SourceLoc
from compositor.frontend.catalog import Catalog
from compositor.ffp.programs import anim_frames
from compositor.frontend.cubemaps import cube_face_files
# the languages the executor runs: OGRE never opens the source of a program
# whose language its render system does not support (an HLSL one on GL)
from compositor.frontend.materials import GLSL_LANGUAGES
from compositor.library import Library
from compositor.resource_groups import ResourceGroup



def missing_files(libraries: Mapping[str, Library],
                  groups: Mapping[str, ResourceGroup]) -> dict[str, list[ScriptError]]:
    """Group name -> one error per program source or texture file of its
    definitions that cannot be found."""
    catalog = Catalog(libraries, groups)
    result: dict[str, list[ScriptError]] = {}
    seen: set[tuple[str, str, str]] = set()
    for gname, lib in libraries.items():
        out = result.setdefault(gname, [])
        for prog in lib.programs.values():
            if prog.source and any(lang.lower() in GLSL_LANGUAGES for lang in prog.languages):
                out.extend(_check(catalog, seen, prog.source, gname, "program source",
                                  prog.source_loc or prog.loc))
        for mat in lib.materials.values():
            for unit in _units(mat):
                if unit.content_type != "named" or not unit.texture:
                    continue
                group = catalog.group_of_material(mat.name)
                loc = unit.texture_loc or unit.loc
                faces = None
                if unit.texture_type == "cubic":       # as the graph looks them up
                    faces = cube_face_files(unit)
                for name in faces or anim_frames(unit) or [unit.texture]:
                    out.extend(_check(catalog, seen, name, group,
                                      "cube map face" if faces else "texture", loc))
    return result


def _units(mat: MaterialDef) -> Iterator[TextureUnitDef]:
    for tech in mat.techniques:
        for p in tech.passes:
            yield from p.texture_units


def _check(catalog: Catalog, seen: set[tuple[str, str, str]], name: str, group: str,
           what: str, loc: SourceLoc) -> list[ScriptError]:
    key = (name, group, str(loc))
    if key in seen:
        return []
    seen.add(key)
    try:
        catalog.find_file(name, group, loc, what=what)
    except ResourceNotFound as exc:
        return [ScriptError(exc.message, loc)]
    return []


__all__ = ["missing_files"]
