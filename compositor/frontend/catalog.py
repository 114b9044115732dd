"""Every definition the graph may use, across resource groups, by name.

OGRE's material, compositor and program names are global, while files
(shader sources, images) are found in the resource group of the definition
that names them. A :class:`Catalog` keeps both: one merged name table per kind
of :data:`~compositor.library.kinds.KINDS` (``catalog.materials``, ...; the
first group to define a name wins, so a user's group overrides the built-in
one that comes last) and, for each definition, the group it came from.
"""
from __future__ import annotations

from typing import Any, Mapping

from compositor.errors import ResourceNotFound, SourceLoc
from compositor.library import KINDS, Kind, Library
from compositor.resource_groups import ResourceFile, ResourceGroup, data_root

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
        self.tables: dict[str, dict[str, Any]] = {k.table: {} for k in KINDS.values()}
        # (table, name) -> the group whose definition won
        self._group_of: dict[tuple[str, str], str] = {}
        for gname, lib in self.libraries.items():
            for kind in KINDS.values():
                table = self.tables[kind.table]
                for k, v in lib.table(kind).items():
                    if k not in table:
                        table[k] = v
                        self._group_of[(kind.table, k)] = gname
        #: scheme -> material used for objects whose material lacks the scheme
        #: (what OGRE's SSAO sample does with a MaterialManager listener).
        self.scheme_materials: dict[str, str] = dict(scheme_materials or {})
        #: Whether the graph checks that shader sources and images exist
        #: (off only to study a script corpus whose files are not at hand).
        self.check_files = True

    def __getattr__(self, name: str) -> dict[str, Any]:
        # only reached for what is not an attribute: the kinds' tables
        tables = self.__dict__.get("tables")
        if tables is not None and name in tables:
            return tables[name]
        raise AttributeError(f"'Catalog' object has no attribute '{name}'")

    def get(self, kind: str | Kind, name: str) -> Any:
        """The definition of ``kind`` (a name of :data:`KINDS` or a kind) called
        ``name``, from the first group that defines it, or None."""
        kind = KINDS[kind] if isinstance(kind, str) else kind
        return self.tables.get(kind.table, {}).get(name)

    # -- groups ------------------------------------------------------------
    def group_of(self, kind: str | Kind, name: str) -> str:
        """The group whose definition of ``name`` the catalog holds."""
        kind = KINDS[kind] if isinstance(kind, str) else kind
        return self._group_of.get((kind.table, name), self.default_group)

    def group_of_program(self, name: str) -> str:
        return self.group_of("program", name)

    def group_of_material(self, name: str) -> str:
        m = self.materials.get(name)
        if m is not None and m.group in self.groups:
            return m.group
        return self.group_of("material", name)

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

    @staticmethod
    def is_own_shader(rf: ResourceFile) -> bool:
        """Whether a file found here is one of the project's own shaders
        (``shaders/`` of its data root), which follow GL's v convention
        (:func:`compositor.gl.convention.uses_ogre_convention`); a zip member
        or a copy elsewhere is not."""
        if rf.path is None:
            return False
        return (data_root() / "shaders").resolve() in rf.path.resolve().parents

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
