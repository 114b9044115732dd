"""The library layer: OGRE's ScriptCompilerManager and the definitions of a group.

:mod:`compositor.script` turns text into syntax trees; this package turns a
resource group's scripts into definitions and keeps them:

- :mod:`.kinds`: the registry of object kinds (material, compositor,
  program, shared_params, sampler, chain), read by everything that lists them;
- :mod:`.translate`: a compiled tree's top-level objects sent to the
  translator of their kind (:mod:`compositor.defs`);
- :mod:`.load`: loading a group, a ``resources.cfg`` or a text, each script
  compiled on its own and cached (:mod:`.cache`), then linked (:mod:`.link`:
  duplicates, cross-references);
- :mod:`.dump`: definitions as plain data with OGRE's model field names;
- :class:`Library` (here): every definition of one group by name, with the
  diagnostics of its scripts.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Iterable

from compositor.errors import ScriptError
from compositor.library.kinds import KINDS, Kind

if TYPE_CHECKING:
    from compositor.library.translate import Definitions


class Library:
    """Every definition of one resource group, by kind and name.

    Each kind of :data:`~compositor.library.kinds.KINDS` has a table named
    after it (``lib.materials``, ``lib.programs``, ...: name -> definition).
    """

    def __init__(self, group: str = "General", *, unknown: list | None = None,
                 diagnostics: list[ScriptError] | None = None, files: list[str] | None = None,
                 **tables: dict[str, Any]) -> None:
        self.group = group
        self.tables: dict[str, dict[str, Any]] = {k.table: {} for k in KINDS.values()}
        for name, table in tables.items():
            if name not in self.tables:
                raise TypeError(f"Library() got an unexpected table '{name}' (the kinds' "
                                f"tables are {', '.join(self.tables)})")
            self.tables[name] = table
        #: Objects of classes no kind knows (OGRE plugins' classes), kept.
        self.unknown: list = unknown if unknown is not None else []
        #: Errors and warnings of every script, in load order.
        self.diagnostics: list[ScriptError] = diagnostics if diagnostics is not None else []
        #: Script file display names, in load order.
        self.files: list[str] = files if files is not None else []

    def __getattr__(self, name: str) -> dict[str, Any]:
        # only reached for what is not an attribute: the kinds' tables
        tables = self.__dict__.get("tables")
        if tables is not None and name in tables:
            return tables[name]
        raise AttributeError(f"'Library' object has no attribute '{name}'")

    def __repr__(self) -> str:
        counts = ", ".join(f"{len(t)} {name}" for name, t in self.tables.items() if t)
        return f"Library({self.group!r}: {counts or 'empty'})"

    def table(self, kind: str | Kind) -> dict[str, Any]:
        """The definitions of ``kind`` (a name of :data:`KINDS` or a kind), by name."""
        kind = KINDS[kind] if isinstance(kind, str) else kind
        return self.tables.setdefault(kind.table, {})

    def get(self, kind: str | Kind, name: str) -> Any:
        """The definition of ``kind`` called ``name``, or None."""
        return self.table(kind).get(name)

    def copy(self) -> "Library":
        """A new library sharing every definition: its tables are new, so
        replacing a definition in the copy leaves this one as it was."""
        return Library(self.group, unknown=list(self.unknown),
                       diagnostics=list(self.diagnostics), files=list(self.files),
                       **{name: dict(t) for name, t in self.tables.items()})

    @property
    def errors(self) -> list[ScriptError]:
        return [d for d in self.diagnostics if d.severity == "error"]

    @property
    def warnings(self) -> list[ScriptError]:
        return [d for d in self.diagnostics if d.severity == "warning"]

    def add(self, kind: Kind, defn: Any) -> ScriptError | None:
        """Add one definition. A name the kind already has is not replaced
        (OGRE's ResourceManager refuses a second resource of a name with a
        duplicate-item error and keeps the first): the error is returned."""
        table = self.table(kind)
        first = table.get(defn.name)
        if first is not None:
            return ScriptError(f"{kind.name} '{defn.name}' already defined at {first.loc}",
                               defn.loc, notes=("the first definition is kept, as OGRE keeps it",))
        table[defn.name] = defn
        return None

    def merge(self, other: "Library | Definitions") -> list[ScriptError]:
        """Add ``other``'s definitions (a :class:`Library` or one script's
        :class:`~compositor.library.translate.Definitions`) after this one's.

        The first definition of a name is kept; each later one is an error,
        returned (the caller decides where it is reported). A library's
        files and diagnostics follow its definitions.
        """
        duplicates: list[ScriptError] = []
        for kind in KINDS.values():
            table = other.tables.get(kind.table, ())
            for defn in (table.values() if isinstance(table, dict) else table):
                err = self.add(kind, defn)
                if err is not None:
                    duplicates.append(err)
        self.unknown.extend(other.unknown)
        if isinstance(other, Library):
            self.diagnostics.extend(other.diagnostics)
            self.files.extend(other.files)
        return duplicates


def all_definitions(lib: Library) -> Iterable[tuple[Kind, Any]]:
    """Every definition of ``lib`` with its kind, kind by kind."""
    for kind in KINDS.values():
        for defn in lib.table(kind).values():
            yield kind, defn


__all__ = ["KINDS", "Kind", "Library", "all_definitions"]
