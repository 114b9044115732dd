"""Where a command writes: checked before the work starts, made when written.

Every ``-o`` is checked by :func:`check` first, so a mistyped suffix or a
folder that cannot be made fails before a long render or bake, not after it,
and without leaving anything behind; the folder is made only when the
result is written (:func:`made`), so ``-o out/report/sheet.png`` works on a
fresh checkout.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Sequence

from compositor.errors import UsageError


def check(path: str | Path, suffixes: Sequence[str] = (), what: str = "-o",
          folder: bool = False) -> Path:
    """``path``, if its suffix is one of ``suffixes`` (when given) and its
    folder (``path`` itself with ``folder``) exists or can be made."""
    path = Path(path)
    if suffixes and path.suffix.lower() not in suffixes:
        raise UsageError(f"{what} must end in {' or '.join(suffixes)}, got '{path}'")
    target = path if folder else path.parent
    ancestor = target
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise UsageError(f"{what}: cannot make folder '{target}': '{ancestor}' is not a folder")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise UsageError(f"{what}: cannot make folder '{target}': '{ancestor}' is not writable")
    return path


def made(path: str | Path) -> Path:
    """``path`` with its parent folder made, to write it now."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return path
