"""Watching the resource locations for edits, by polling.

A poll stats every file of the locations (a few hundred stats: well under a
millisecond for the project's media) and reports a file as changed when its
content digest differs from the one last reported, so saving without a
change (or ``touch``) rebuilds nothing. A file is reported once its size and
modification time have held still for one poll, so an editor that writes a
file in two steps is not caught half-way. Polling needs no package and sees
the same files the resource group reads, recursive locations included; a
zip location is watched as one file.

With the default interval of 0.1 s an edit is reported within about 0.2 s.
"""
from __future__ import annotations

import hashlib
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable

from compositor.resource_groups import Location, ResourceGroup

#: Names that are never resources: editor backups, swap and lock files.
_TRANSIENT_SUFFIXES = ("~", ".swp", ".swx", ".swo", ".tmp", ".bak", ".orig")


def _transient(name: str) -> bool:
    return (name.startswith((".", "#")) or name.endswith(_TRANSIENT_SUFFIXES)
            or name.lower().endswith(".md"))


@dataclass
class Changes:
    """Files (as resource display paths) modified, added or removed."""

    modified: set[str] = field(default_factory=set)
    added: set[str] = field(default_factory=set)
    removed: set[str] = field(default_factory=set)

    @property
    def all(self) -> set[str]:
        return self.modified | self.added | self.removed

    def __bool__(self) -> bool:
        return bool(self.modified or self.added or self.removed)

    def __str__(self) -> str:
        parts = []
        for what, files in (("modified", self.modified), ("added", self.added),
                            ("removed", self.removed)):
            if files:
                parts.append(f"{what}: " + ", ".join(sorted(Path(f).name for f in files)))
        return "; ".join(parts) or "no changes"


#: Files larger than this are compared by size and time only (not read).
MAX_DIGEST_BYTES = 64 << 20


def _digest(path: str) -> str | None:
    try:
        if os.path.getsize(path) > MAX_DIGEST_BYTES:
            st = os.stat(path)
            return f"stat:{st.st_mtime_ns}:{st.st_size}"
        with open(path, "rb") as f:
            return hashlib.sha1(f.read()).hexdigest()
    except OSError:
        return None


class FileWatcher:
    """Polls the files of some resource locations."""

    def __init__(self, locations: Iterable[Location], interval: float = 0.1) -> None:
        self.locations = list(locations)
        self.interval = interval
        self._last_poll = -1e300
        self._stats = self._scan()
        self._digests = {p: _digest(p) for p in self._stats}
        #: path -> stat seen at the last poll, for files not yet reported.
        self._pending: dict[str, tuple[int, int] | None] = {}

    @classmethod
    def for_groups(cls, groups: Iterable[ResourceGroup], interval: float = 0.1
                   ) -> "FileWatcher":
        return cls([loc for g in groups for loc in g.locations], interval)

    # ------------------------------------------------------------------
    def _scan(self) -> dict[str, tuple[int, int]]:
        out: dict[str, tuple[int, int]] = {}
        for loc in self.locations:
            if loc.kind == "Zip":
                self._stat_into(out, str(loc.path))
                continue
            root = str(loc.path)
            if loc.recursive:
                for dirpath, dirs, files in os.walk(root):
                    dirs[:] = [d for d in dirs if not d.startswith(".")]
                    for name in files:
                        if not _transient(name):
                            self._stat_into(out, os.path.join(dirpath, name))
            else:
                try:
                    entries = list(os.scandir(root))
                except OSError:
                    continue
                for e in entries:
                    if not _transient(e.name) and e.is_file():
                        self._stat_into(out, e.path)
        return out

    @staticmethod
    def _stat_into(out: dict[str, tuple[int, int]], path: str) -> None:
        try:
            st = os.stat(path)
        except OSError:
            return
        out[str(Path(path))] = (st.st_mtime_ns, st.st_size)

    @property
    def files(self) -> list[str]:
        return sorted(self._stats)

    def poll(self, now: float | None = None, force: bool = False) -> Changes:
        """What changed since the last report; empty between intervals."""
        now = time.monotonic() if now is None else now
        if not force and now - self._last_poll < self.interval:
            return Changes()
        self._last_poll = now
        current = self._scan()
        changes = Changes()
        for path in set(self._stats) | set(current) | set(self._pending):
            old, new = self._stats.get(path), current.get(path)
            if old == new and path not in self._pending:
                continue
            if path in self._pending and self._pending[path] == new:
                # Held still for one poll: report it if its content changed.
                del self._pending[path]
                self._report(path, new, changes)
            else:
                self._pending[path] = new
        return changes

    def _report(self, path: str, stat: tuple[int, int] | None, changes: Changes) -> None:
        had = path in self._digests
        if stat is None:
            self._stats.pop(path, None)
            if had:
                del self._digests[path]
                changes.removed.add(path)
            return
        self._stats[path] = stat
        digest = _digest(path)
        if not had:
            self._digests[path] = digest
            changes.added.add(path)
        elif self._digests[path] != digest:
            self._digests[path] = digest
            changes.modified.add(path)

    def settle(self) -> None:
        """Take the files as they are now as the baseline (no pending reports)."""
        self._stats = self._scan()
        self._digests = {p: _digest(p) for p in self._stats}
        self._pending.clear()
