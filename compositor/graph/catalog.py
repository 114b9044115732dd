"""Every definition the graph may use, across resource groups, by name.

OGRE's material, compositor and program names are global, while files
(shader sources, images) are found in the resource group of the definition
that names them. A :class:`Catalog` keeps both: merged name tables (the first
group to define a name wins, as with :meth:`Library.merge`) and, for each
definition, the group it came from.
"""
from __future__ import annotations

from typing import Mapping

from compositor.defs.model import (ChainDef, CompositorDef, GpuProgramDef, MaterialDef,
                                   SharedParamsDef)
from compositor.errors import ResourceNotFound, SourceLoc
from compositor.library import Library
from compositor.resources import ResourceFile, ResourceGroup

#: OGRE's group whose resources are looked up in every group.
AUTODETECT_GROUP = "Autodetect"


class Catalog:
    def __init__(self, libraries: Mapping[str, Library] | Library,
                 groups: Mapping[str, ResourceGroup] | ResourceGroup | None = None,
                 scheme_materials: Mapping[str, str] | None = None) -> None:
        if isinstance(libraries, Library):
            libraries = {libraries.group: libraries}
        if isinstance(groups, ResourceGroup):
            groups = {groups.name: groups}
        self.libraries: dict[str, Library] = dict(libraries)
        self.groups: dict[str, ResourceGroup] = dict(groups or {})
        self.materials: dict[str, MaterialDef] = {}
        self.compositors: dict[str, CompositorDef] = {}
        self.programs: dict[str, GpuProgramDef] = {}
        self.chains: dict[str, ChainDef] = {}
        self.shared_params: dict[str, SharedParamsDef] = {}
        self.samplers: dict[str, object] = {}      # SamplerDef, when the library has them
        self._program_group: dict[str, str] = {}
        self._material_group: dict[str, str] = {}
        for gname, lib in self.libraries.items():
            for k, v in lib.materials.items():
                if k not in self.materials:
                    self.materials[k] = v
                    self._material_group[k] = gname
            for k, v in lib.programs.items():
                if k not in self.programs:
                    self.programs[k] = v
                    self._program_group[k] = gname
            for k, v in lib.compositors.items():
                self.compositors.setdefault(k, v)
            for k, v in lib.chains.items():
                self.chains.setdefault(k, v)
            for k, v in lib.shared_params.items():
                self.shared_params.setdefault(k, v)
            for k, v in getattr(lib, "samplers", {}).items():
                self.samplers.setdefault(k, v)
        #: scheme -> material used for objects whose material lacks the scheme
        #: (what OGRE's SSAO sample does with a MaterialManager listener).
        self.scheme_materials: dict[str, str] = dict(scheme_materials or {})
        #: Whether the graph checks that shader sources and images exist
        #: (off only to study a script corpus whose files are not at hand).
        self.check_files = True

    # -- groups ------------------------------------------------------------
    def group_of_program(self, name: str) -> str:
        return self._program_group.get(name, self.default_group)

    def group_of_material(self, name: str) -> str:
        m = self.materials.get(name)
        if m is not None and m.group in self.groups:
            return m.group
        return self._material_group.get(name, self.default_group)

    @property
    def default_group(self) -> str:
        if "General" in self.groups or not self.groups:
            return "General"
        return next(iter(self.groups))

    def _search_order(self, group: str) -> list[str]:
        """The groups a file named by a definition of ``group`` is looked up in.

        OGRE 1.12's ResourceGroupManager (OGRE_RESOURCEMANAGER_STRICT, its
        default) opens a resource in the group of the resource being loaded
        only; other groups are searched when that group is the special
        ``Autodetect`` one. A group with no locations here (a library
        compiled from text) has nothing to restrict to, so every group is
        searched for it.
        """
        if group == AUTODETECT_GROUP or group not in self.groups:
            return [group] + [g for g in self.groups if g != group]
        return [group]

    def find_file(self, name: str, group: str, loc: SourceLoc | None = None,
                  what: str = "file") -> ResourceFile:
        """The file ``name`` in ``group`` (see :meth:`_search_order`); the
        error lists every location searched."""
        order = self._search_order(group)
        if not self.check_files and not any(
                self.groups[g].exists(name) for g in order if g in self.groups):
            return None  # type: ignore[return-value]
        searched: list[str] = []
        for g in order:
            rg = self.groups.get(g)
            if rg is None:
                continue
            if rg.exists(name):
                return rg.find(name)
            searched.extend(rg.searched())
        raise ResourceNotFound(name, group, searched, loc, what)

    def has_file(self, name: str, group: str) -> bool:
        return any(self.groups[g].exists(name) for g in self._search_order(group)
                   if g in self.groups)

    # -- schemes -----------------------------------------------------------
    def scheme_fallback(self, scheme: str) -> str | None:
        """The material drawn for objects whose material has no technique of
        ``scheme``: an explicit mapping first, then a material named after the
        scheme (``GBuffer``), then the only material named ``*/SCHEME``
        (``SSAO/GBuffer``)."""
        if not scheme or scheme == "Default":
            return None
        explicit = self.scheme_materials.get(scheme)
        if explicit is not None:
            return explicit
        if scheme in self.materials:
            return scheme
        tails = [n for n in self.materials if n.endswith("/" + scheme)]
        if len(tails) == 1:
            return tails[0]
        return None
