"""The on-disk cache of compiled scripts, keyed by file content.

A script's compiled result (its definitions and its diagnostics, errors
included) is stored under a key made of

- the compiler's own fingerprint (a digest of the source of the script
  compiler, the translators and this layer, so that changing the compiler
  invalidates everything it compiled) and the registry of kinds (a kind
  registered at run time changes what a script compiles to),
- the file's content digest, its display path and its resource group's name
  (both appear in the definitions it produced).

Whether an entry is still good also depends on the files the script
imported: an entry records each import it resolved (flat name, the file's
display path and content digest, or "missing") and is used only if the group
resolves every one of them to the same content today. A changed file is
therefore recompiled, and so is every file that imports it; an unchanged file
whose imports are unchanged is not.

The directory is the project's cache folder (:mod:`compositor.cachedir`). Entries
are pickles written atomically (temporary file + rename); an unreadable or
corrupt entry (random bytes included: unpickling them can raise almost
anything) counts as a miss and is overwritten. Entries are pickles, so
the directory must be the user's own (as ``~/.cache`` is): never point
``COMPOSITOR_CACHE_DIR`` at a folder others can write.
"""
from __future__ import annotations

import hashlib
import pickle
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from compositor.cachedir import atomic_write, cache_dir, note_written, prepare_namespace, touch
from compositor.library.kinds import fingerprint as kinds_fingerprint

#: Bump when the pickled layout changes in a way the fingerprint cannot see.
FORMAT = 2

_FINGERPRINT: str | None = None


def fingerprint() -> str:
    """A digest of the code that turns script text into definitions."""
    global _FINGERPRINT
    if _FINGERPRINT is None:
        package = Path(__file__).resolve().parent.parent
        h = hashlib.sha1(f"format={FORMAT}".encode())
        files = [p for layer in ("script", "defs", "library")
                 for p in sorted((package / layer).glob("*.py"))
                 + sorted((package / layer).glob("*.lark"))] + [package / "errors.py"]
        for p in files:
            try:
                h.update(p.name.encode())
                h.update(p.read_bytes())
            except OSError:
                h.update(b"?")
        _FINGERPRINT = h.hexdigest()
    return _FINGERPRINT


@dataclass
class Dependency:
    """An import a compiled script relied on."""

    name: str                    # the flat name the script imported
    display: str | None          # where the group found it, None if missing
    digest: str | None           # its content digest, None if missing


@dataclass
class Entry:
    """What the cache keeps for one compiled script."""

    deps: list[Dependency]
    result: Any                  # compositor.library.load.FileResult
    meta: dict = field(default_factory=dict)


def entry_key(content_digest: str, display: str, group: str) -> str:
    h = hashlib.sha1()
    for part in (fingerprint(), kinds_fingerprint(), content_digest, display, group):
        h.update(part.encode("utf-8", "surrogateescape"))
        h.update(b"\0")
    return h.hexdigest()


class ScriptCache:
    """Load and store :class:`Entry` objects by key."""

    def __init__(self, root: Path | None = None) -> None:
        base = root if root is not None else cache_dir()
        self.root = None if base is None else base / f"scripts-v{FORMAT}"
        self.hits = 0
        self.misses = 0

    @property
    def enabled(self) -> bool:
        return self.root is not None

    def _path(self, key: str) -> Path:
        assert self.root is not None
        return self.root / key[:2] / f"{key}.pickle"

    def load(self, key: str) -> Entry | None:
        if self.root is None:
            return None
        path = self._path(key)
        try:
            with open(path, "rb") as f:
                entry = pickle.load(f)
        except Exception:   # noqa: BLE001 - any damage to an entry is a miss
            return None
        if not (isinstance(entry, Entry) and isinstance(entry.deps, list)
                and hasattr(entry.result, "defs") and hasattr(entry.result, "diagnostics")):
            return None
        touch(path)
        return entry

    def store(self, key: str, entry: Entry) -> None:
        if self.root is None:
            return
        path = self._path(key)
        try:
            prepare_namespace(self.root)
            atomic_write(path, lambda f: pickle.dump(entry, f,
                                                     protocol=pickle.HIGHEST_PROTOCOL))
            note_written(path.stat().st_size)
        except (OSError, pickle.PicklingError, RecursionError):
            # a cache that cannot be written is only slower, never wrong
            return
