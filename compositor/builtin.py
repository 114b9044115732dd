"""OGRE's built-in resources: what OGRE makes in C++ rather than in scripts.

OGRE's MaterialManager defines ``BaseWhite`` (white, lit) and
``BaseWhiteNoLighting`` before any script is read, so meshes and scripts may
name them with no script of their own. Here they are scripts of the project
(``materials/Builtin``, shaders in ``shaders/Base``), loaded as one more
resource group, :data:`BUILTIN_GROUP`, after the user's groups: a user's own
definition of a name wins, as the first group to define a name always does
(:class:`compositor.frontend.catalog.Catalog`).
"""
from __future__ import annotations

from typing import Mapping

from compositor.library import Library
from compositor.resource_groups import ResourceGroup, data_root

#: OGRE's name for the group of its own resources.
BUILTIN_GROUP = "OgreInternal"
#: The materials OGRE defines in C++.
BUILTIN_MATERIALS = ("BaseWhite", "BaseWhiteNoLighting")


def builtin_group() -> ResourceGroup:
    root = data_root()
    group = ResourceGroup(BUILTIN_GROUP)
    group.add_location("FileSystem", root / "materials" / "Builtin")
    group.add_location("FileSystem", root / "shaders" / "Base")
    return group


def with_builtins(libraries: Mapping[str, Library], groups: Mapping[str, ResourceGroup],
                  *, cache: bool = True) -> tuple[dict[str, Library], dict[str, ResourceGroup]]:
    """``libraries`` and ``groups`` with the built-in group last, when some
    built-in material is defined by none of them."""
    libs, grps = dict(libraries), dict(groups)
    if BUILTIN_GROUP in libs or all(any(name in lib.materials for lib in libs.values())
                                    for name in BUILTIN_MATERIALS):
        return libs, grps
    from compositor.library.load import load_group

    group = builtin_group()
    libs[BUILTIN_GROUP] = load_group(group, cache=cache)
    grps[BUILTIN_GROUP] = group
    return libs, grps
