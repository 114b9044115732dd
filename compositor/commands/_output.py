"""Where a command writes: checked before the work starts, made when written.

Every ``-o`` is checked by :func:`check` first, so a mistyped suffix or a
folder that cannot be made fails before a long render or bake, not after it,
and without leaving anything behind; the folder is made only when the
result is written (:func:`made`), so ``-o out/report/sheet.png`` works on a
fresh checkout.

Every output is written whole or not at all: files through
:func:`compositor.cachedir.atomic_write` (a temporary file in the same folder,
then a rename), report folders through :func:`replaced_folder` (a temporary
folder, then swapped in). A failed write names the file and leaves the old
one as it was. :func:`refuse_inputs` stops a command from writing over a file
it reads.
"""
from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Iterable, Iterator, Sequence

from compositor.cachedir import atomic_write, output_mode
from compositor.errors import OutputError, UsageError

if TYPE_CHECKING:
    from compositor.resource_groups import ResourceGroup


def check(path: str | Path, suffixes: Sequence[str] = (), what: str = "-o",
          folder: bool = False) -> Path:
    """``path``, if its suffix is one of ``suffixes`` (when given) and its
    folder (``path`` itself with ``folder``) exists or can be made."""
    path = Path(path)
    if suffixes and path.suffix.lower() not in suffixes:
        raise UsageError(f"{what} must end in {' or '.join(suffixes)}, got '{path}'")
    if not folder and path.is_dir():
        raise UsageError(f"{what} '{path}' is a folder; give a file name")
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


def write_text(path: str | Path, text: str) -> Path:
    """``text`` as UTF-8 into ``path``, atomically."""
    data = text.encode("utf-8")
    return atomic_write(Path(path), lambda f: f.write(data), output=True)


def check_replaceable(path: str | Path, marker: str, what: str = "-o") -> Path:
    """``path`` as a folder that :func:`replaced_folder` may replace: new, empty,
    or one this command wrote before (it holds ``marker``). Any other folder
    is the user's, and replacing it would delete their files."""
    path = check(path, what=what, folder=True)
    if path.exists() and not path.is_dir():
        raise UsageError(f"{what}: '{path}' is a file, not a folder")
    if path.is_dir() and any(path.iterdir()) and not (path / marker).is_file():
        raise UsageError(f"{what}: '{path}' is a folder with other files in it (no {marker}); "
                         f"give a new or empty folder, or an earlier report's")
    return path


@contextlib.contextmanager
def replaced_folder(path: str | Path) -> Iterator[Path]:
    """Yields an empty temporary folder beside ``path``; when the block ends
    without an error it takes the place of ``path`` (the old folder is
    removed), else it is removed and ``path`` is left as it was."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp"))
    except OSError as exc:
        raise OutputError(f"cannot write '{path}': {exc.strerror or exc}") from None
    try:
        yield tmp
        os.chmod(tmp, output_mode(path, 0o777))
        if path.exists():
            old = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.",
                                        suffix=".old"))
            # Two renames: the window between them has no folder, never half of one.
            os.replace(path, old)
            try:
                os.replace(tmp, path)
            except BaseException:
                os.replace(old, path)
                raise
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, path)
    except BaseException as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        if isinstance(exc, (OSError, OutputError)):
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else \
                getattr(exc, "reason", None) or str(exc)
            kept = "; the folder there is left as it was" if path.exists() else ""
            raise OutputError(f"cannot write '{path}': {reason}{kept}") from None
        raise


def refuse_inputs(out: str | Path | None, inputs: Iterable[str | Path | None],
                  what: str = "-o") -> None:
    """A usage error if ``out`` is one of ``inputs`` (the same file, through
    any link), so that a command never writes over what it reads."""
    if out is None:
        return
    out = Path(out)
    if not out.exists():
        return
    for item in inputs:
        if item is None:
            continue
        try:
            same = os.path.samefile(out, item)
        except OSError:
            continue
        if same:
            raise UsageError(f"{what} '{out}' is one of this command's inputs ('{item}'); "
                             f"writing it would destroy it: choose another file")


def refuse_inputs_inside(folder: str | Path, inputs: Iterable[str | Path | None],
                         what: str = "-o") -> None:
    """A usage error if one of ``inputs`` lies in ``folder``, which is about to
    be replaced as a whole (the input would go with it)."""
    folder = Path(folder)
    if not folder.is_dir():
        return
    root = folder.resolve()
    for item in inputs:
        if item is None:
            continue
        try:
            inside = Path(item).resolve().is_relative_to(root)
        except OSError:
            continue
        if inside:
            raise UsageError(f"{what} '{folder}' holds '{item}', one of this command's inputs; "
                             f"replacing the folder would delete it: choose another folder")


def script_files(groups: Iterable["ResourceGroup"]) -> Iterator[Path]:
    """The script files of these resource groups (every one is compiled):
    :func:`resource_files` narrowed to what is read whatever is drawn."""
    from compositor.resource_groups import SCRIPT_EXTENSIONS
    for path in resource_files(groups):
        if path.suffix.lower() in SCRIPT_EXTENSIONS or path.suffix.lower() == ".zip":
            yield path


def resource_files(groups: Iterable["ResourceGroup"]) -> Iterator[Path]:
    """Every file on disk a command reading these resource groups may read:
    the files of folder locations and the zip files themselves."""
    for group in groups:
        seen_zips = set()
        for rf in group.index.values():
            if rf.path is not None:
                yield rf.path
            elif rf.location.path not in seen_zips:
                seen_zips.add(rf.location.path)
                yield rf.location.path
