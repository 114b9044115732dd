"""The project's one cache folder and the one way files are written into it.

``$COMPOSITOR_CACHE_DIR`` if set (``off``, ``0``, ``none`` or ``false``
disables every cache), else ``$XDG_CACHE_HOME/ogre-compositor``, else
``~/.cache/ogre-compositor``. The compiled-script cache and the reference-AO
cache live in sub-folders of it. Writes are atomic (a temporary file in the
same folder, then a rename), so a reader never sees half an entry and two
processes writing the same entry leave one whole one.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import BinaryIO, Callable


def cache_dir() -> Path | None:
    """The cache folder (not created here), or None when caching is off."""
    env = os.environ.get("COMPOSITOR_CACHE_DIR")
    if env is not None and env.strip():
        if env.strip().lower() in ("off", "0", "none", "false"):
            return None
        return Path(env).expanduser()
    base = os.environ.get("XDG_CACHE_HOME")
    root = Path(base).expanduser() if base else Path.home() / ".cache"
    return root / "ogre-compositor"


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
            os.chmod(tmp, _output_mode(path))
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


def _output_mode(path: Path) -> int:
    try:
        return path.stat().st_mode & 0o7777
    except OSError:
        mask = os.umask(0)
        os.umask(mask)
        return 0o666 & ~mask
