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


def atomic_write(path: Path, write: Callable[[BinaryIO], object]) -> None:
    """Write ``path`` through ``write(file)``, all or nothing.

    Creates the parent folder; raises OSError (the caller decides whether a
    cache that cannot be written matters).
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
