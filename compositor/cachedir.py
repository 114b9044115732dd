"""The project's one cache folder and the one way files are written into it.

``$COMPOSITOR_CACHE_DIR`` if set (``off``, ``0``, ``none`` or ``false``
disables every cache), else ``$XDG_CACHE_HOME/ogre-compositor``, else
``~/.cache/ogre-compositor``. The compiled-script cache and the reference-AO
cache live in sub-folders of it (namespaces). Writes are atomic (a temporary
file in the same folder, then a rename), so a reader never sees half an entry
and two processes writing the same entry leave one whole one.

The cache is bounded: ``$COMPOSITOR_CACHE_MAX_MB`` (default
:data:`DEFAULT_MAX_MB`; ``0`` means no limit). When a process has written
enough to possibly cross the limit, the least recently used entries (by
modification time, which a cache hit refreshes) are deleted until the cache
is back under 80 % of it. Only namespace folders this code made (they carry
a :data:`MARKER` file) are ever pruned or cleared, so a cache folder pointed
at a folder of the user's own never loses the user's files.
"""
from __future__ import annotations

import os
import re
import shutil
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO, Callable

from compositor.errors import UsageError

#: Default size limit of the whole cache, in MiB.
DEFAULT_MAX_MB = 1024
#: Written into every namespace folder the project creates; only those are
#: pruned or cleared.
MARKER = ".ogre-compositor-cache"
#: Namespaces made before markers existed (still ours).
_LEGACY_NAMESPACES = ("reference",)
#: A process's first write skips the size check when another process did it
#: this recently (the stamp file's time says when).
_PRUNE_EVERY_S = 300.0
_PRUNE_STAMP = ".last-pruned"
#: How entry files are named (a content hash, or a temporary file of one).
_ENTRY = re.compile(r"(?:[0-9a-f]{32,64}\.(?:pickle|npy|json)|\..*\.tmp)\Z")
#: A hit refreshes an entry's time only when it is older than this: a warm
#: load then costs no writes.
_TOUCH_AFTER_S = 3600.0


def cache_dir() -> Path | None:
    """The cache folder (not created here), or None when caching is off.

    Raises :class:`UsageError` when ``$COMPOSITOR_CACHE_DIR`` names a home
    folder that does not exist (``~nouser/x``).
    """
    env = os.environ.get("COMPOSITOR_CACHE_DIR")
    if env is not None and env.strip():
        if env.strip().lower() in ("off", "0", "none", "false"):
            return None
        return _expand(env, "COMPOSITOR_CACHE_DIR")
    base = os.environ.get("XDG_CACHE_HOME")
    try:
        root = _expand(base, "XDG_CACHE_HOME") if base else Path.home() / ".cache"
    except RuntimeError:
        raise UsageError("cannot find the home folder for the cache; set "
                         "COMPOSITOR_CACHE_DIR to a folder (or 'off')") from None
    return root / "ogre-compositor"


def _expand(value: str, variable: str) -> Path:
    if "\0" in value:
        raise UsageError(f"{variable} contains a NUL character")
    try:
        return Path(value).expanduser()
    except RuntimeError:
        user = value.split("/", 1)[0]
        raise UsageError(f"{variable}='{value}': cannot expand '{user}' (no such user or no "
                         f"home folder); set it to a folder, or 'off' to disable the "
                         f"cache") from None


def max_bytes() -> int | None:
    """The cache's size limit in bytes, None for no limit."""
    env = os.environ.get("COMPOSITOR_CACHE_MAX_MB", "").strip()
    if not env:
        return DEFAULT_MAX_MB * 1024 * 1024
    try:
        mb = float(env)
    except ValueError:
        raise UsageError(f"COMPOSITOR_CACHE_MAX_MB expects a number of MiB, got '{env}'") \
            from None
    if not mb == mb or mb < 0:         # NaN or negative
        raise UsageError(f"COMPOSITOR_CACHE_MAX_MB expects a number >= 0, got '{env}'")
    return None if mb == 0 else int(mb * 1024 * 1024)


def atomic_write(path: Path, write: Callable[[BinaryIO], object], *,
                 output: bool = False) -> Path:
    """Write ``path`` through ``write(file)``, all or nothing.

    Creates the parent folder; raises OSError (the caller decides whether a
    cache that cannot be written matters). With ``output`` (a file the user
    asked for, not a cache entry) the data is flushed to disk before the
    rename, so a crash cannot leave an empty file where a good one was; the
    file gets the permissions of the one it replaces (else the umask's, not
    mkstemp's 0600); and a failure is an :class:`OutputError` naming the file.
    """
    path = Path(path)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        with os.fdopen(fd, "wb") as f:
            write(f)
            if output:
                f.flush()
                os.fsync(f.fileno())
        if output:
            os.chmod(tmp, output_mode(path))
        os.replace(tmp, path)
    except BaseException as exc:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
        if output and isinstance(exc, OSError):
            from compositor.errors import OutputError
            kept = " (the file there is left as it was)" if path.exists() else ""
            raise OutputError(f"cannot write '{path}': {exc.strerror or exc}{kept}") from None
        raise
    return path


def output_mode(path: Path, new: int = 0o666) -> int:
    """The permissions an output at ``path`` gets: those of the one it
    replaces, else ``new`` less the umask (not mkstemp's 0600)."""
    try:
        return path.stat().st_mode & 0o7777
    except OSError:
        mask = os.umask(0)
        os.umask(mask)
        return new & ~mask


# --------------------------------------------------------------------------
# namespaces, size limit, LRU
# --------------------------------------------------------------------------

_marked: set[Path] = set()
_written_since_prune = 0
_pruned_once = False


def prepare_namespace(folder: Path) -> None:
    """Create a namespace folder and mark it as the project's (raises OSError)."""
    if folder in _marked:
        return
    folder.mkdir(parents=True, exist_ok=True)
    marker = folder / MARKER
    if not marker.exists():
        marker.write_text("a cache folder of ogre-compositor; safe to delete\n",
                          encoding="utf-8")
    _marked.add(folder)


def is_namespace(folder: Path) -> bool:
    """A folder of the project's cache: marked, or (made before markers) one
    of the old namespace names holding nothing but entry files."""
    if not folder.is_dir() or folder.is_symlink():
        return False
    if (folder / MARKER).is_file():
        return True
    if folder.name not in _LEGACY_NAMESPACES and not folder.name.startswith("scripts-v"):
        return False
    for _dirpath, _dirs, files in os.walk(folder):
        if not all(_ENTRY.match(name) for name in files):
            return False                # someone else's folder that happens to be named so
    return True


def namespaces(root: Path) -> list[Path]:
    try:
        return sorted(p for p in root.iterdir() if is_namespace(p))
    except OSError:
        return []


def touch(path: Path) -> None:
    """Mark an entry as used now (for LRU); quietly does nothing on a
    read-only cache."""
    try:
        if time.time() - path.stat().st_mtime > _TOUCH_AFTER_S:
            os.utime(path)
    except OSError:
        pass


@dataclass
class _File:
    path: Path
    size: int
    mtime: float


def _entries(root: Path) -> list[_File]:
    return [f for ns in namespaces(root) for f in _files(ns)]


def _files(ns: Path) -> list[_File]:
    out: list[_File] = []
    for dirpath, _dirs, files in os.walk(ns):
        for name in files:
            if name == MARKER:
                continue
            p = Path(dirpath) / name
            try:
                st = p.lstat()
            except OSError:
                continue
            out.append(_File(p, st.st_size, st.st_mtime))
    return out


def usage(root: Path) -> dict[str, tuple[int, int]]:
    """Namespace name -> (entry files, bytes)."""
    out: dict[str, tuple[int, int]] = {}
    for ns in namespaces(root):
        files = _files(ns)
        out[ns.name] = (len(files), sum(f.size for f in files))
    return out


def prune(root: Path, limit: int | None) -> int:
    """Delete least recently used entries until the cache is under 80 % of
    ``limit``; returns the bytes freed (0 when under the limit)."""
    if limit is None:
        return 0
    files = _entries(root)
    total = sum(f.size for f in files)
    if total <= limit:
        return 0
    freed = 0
    for f in sorted(files, key=lambda f: f.mtime):
        if total - freed <= limit * 0.8:
            break
        try:
            f.path.unlink()
            freed += f.size
        except OSError:
            pass
    return freed


def note_written(nbytes: int) -> None:
    """Called after an entry is stored: prunes on the first write of the
    process (unless another process pruned in the last :data:`_PRUNE_EVERY_S`
    seconds: a walk of a large cache on every short command adds up) and then
    each time a tenth of the limit has been written."""
    global _written_since_prune, _pruned_once
    _written_since_prune += nbytes
    try:
        limit = max_bytes()
        root = cache_dir()
    except UsageError:
        return
    if limit is None or root is None:
        return
    if _pruned_once and _written_since_prune < limit / 10:
        return
    stamp = root / _PRUNE_STAMP
    if not _pruned_once and _written_since_prune < limit / 10:
        try:
            if time.time() - stamp.stat().st_mtime < _PRUNE_EVERY_S:
                _pruned_once = True
                return
        except OSError:
            pass
    _pruned_once = True
    _written_since_prune = 0
    prune(root, limit)
    try:
        stamp.touch()
    except OSError:
        pass


def clear(root: Path) -> tuple[int, int]:
    """Remove every namespace folder of the cache; (files, bytes) removed."""
    files = _entries(root)
    for ns in namespaces(root):
        shutil.rmtree(ns, ignore_errors=True)
        _marked.discard(ns)
    return len(files), sum(f.size for f in files)
