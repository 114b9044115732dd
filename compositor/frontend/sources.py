"""A GLSL program's source as OGRE's GLSL preprocessing finds it: the
``source`` file in the program's resource group, each ``#include "file"``
(or ``<file>``) replaced by that file, found the same way.

No GL: the executor compiles the text (:func:`compositor.gl.programs.load_source`
inserts its defines); the build records the files read (hot reload watches
them). One include rule for both.
"""
from __future__ import annotations

import re
from pathlib import PurePosixPath

from compositor.errors import CompositorError, ShaderError, SourceLoc
from compositor.frontend.catalog import Catalog
from compositor.frontend.payloads import ResolvedProgram
from compositor.resource_groups import ResourceFile

_INCLUDE = re.compile(r'^\s*#\s*include\s+["<]([^">]+)[">]')
_MAX_INCLUDE_DEPTH = 16
#: The largest a stage's source may be once its includes are expanded.
MAX_EXPANDED_BYTES = 4 * 1024 * 1024

#: One line of an expanded source: (text, file it came from, line there).
Line = tuple[str, str, int]


def expand(catalog: Catalog, rp: ResolvedProgram) -> tuple[ResourceFile, list[Line], list[str]]:
    """``rp``'s main source file, its lines with includes expanded, and every
    file read (display paths, the main one first)."""
    rf = catalog.find_file(rp.source, rp.group, rp.defn.loc, what="program source")
    inc = _Includes(catalog, rp)
    inc.files.append(rf.display)
    lines, _ = inc.expand(rf.display, rf.read_text(), 0, (rf.name,))
    return rf, lines, inc.files


def source_files(catalog: Catalog, rp: ResolvedProgram) -> list[str]:
    """The files ``rp``'s source is made of (display paths, the main one
    first), as far as they can be found: a broken include is the executor's
    to report, with its line, and the files before it are still the
    program's. Each file's include lines are read once per modification
    (the build asks for them on every rebuild)."""
    files: list[str] = []
    try:
        rf = catalog.find_file(rp.source, rp.group, rp.defn.loc, what="program source")
        if rf is not None:              # None: not looked for (Catalog.check_files off)
            _walk(catalog, rp.group, rf, files, 0)
    except (CompositorError, OSError, UnicodeDecodeError):
        pass
    return files


def _walk(catalog: Catalog, group: str, rf: ResourceFile, files: list[str], depth: int) -> None:
    if rf.display in files:
        return
    files.append(rf.display)
    if depth >= _MAX_INCLUDE_DEPTH:
        return
    for name, loc in _include_lines(rf):
        inc = catalog.find_file(name, group, loc, what="GLSL include")
        if inc is not None:
            _walk(catalog, group, inc, files, depth + 1)


#: display path -> (modification time, its #include lines): what the build
#: re-reads on every rebuild, bounded.
_INCLUDE_LINES: dict[str, tuple[int, list[tuple[str, SourceLoc]]]] = {}
_INCLUDE_LINES_MAX = 1024


def _include_lines(rf: ResourceFile) -> list[tuple[str, SourceLoc]]:
    mtime = rf.mtime_ns()
    got = _INCLUDE_LINES.get(rf.display)
    if got is not None and got[0] == mtime and mtime:
        return got[1]
    out = []
    for n, line in enumerate(rf.read_text().splitlines(), 1):
        m = _INCLUDE.match(line)
        if m is not None:
            out.append((m.group(1), SourceLoc(rf.display, n, line.find("#") + 1, line)))
    if len(_INCLUDE_LINES) >= _INCLUDE_LINES_MAX:
        _INCLUDE_LINES.pop(next(iter(_INCLUDE_LINES)))
    _INCLUDE_LINES[rf.display] = (mtime, out)
    return out


class _Includes:
    """``#include`` expansion of one program stage.

    Each file is read and expanded once per program (a memo by flat name), so
    an include DAG costs its number of files, not its number of paths (8
    files including each other 12 times are 12^7 paths); what the includes
    add up to is capped at :data:`MAX_EXPANDED_BYTES`.
    """

    def __init__(self, catalog: Catalog, rp: ResolvedProgram) -> None:
        self.catalog = catalog
        self.rp = rp
        self.memo: dict[str, tuple[list[Line], int]] = {}
        #: Every file read so far (display paths), in the order first read.
        self.files: list[str] = []

    def expand(self, display: str, text: str, depth: int,
               stack: tuple[str, ...]) -> tuple[list[Line], int]:
        lines: list[Line] = []
        size = 0
        for n, line in enumerate(text.splitlines(), 1):
            m = _INCLUDE.match(line)
            if m is None:
                lines.append((line, display, n))
                size += len(line) + 1
                continue
            name = m.group(1)
            flat = PurePosixPath(name.replace("\\", "/")).name
            loc = SourceLoc(display, n, line.find("#") + 1, line)
            if depth >= _MAX_INCLUDE_DEPTH or flat in stack:
                raise self._error(f"#include '{name}' nests too deep or includes itself",
                                  display, n, loc)
            got = self.memo.get(flat)
            if got is None:
                inc = self.catalog.find_file(name, self.rp.group, loc, what="GLSL include")
                if inc.display not in self.files:
                    self.files.append(inc.display)
                got = self.expand(inc.display, inc.read_text(), depth + 1, stack + (inc.name,))
                self.memo[flat] = got
            if size + got[1] > MAX_EXPANDED_BYTES:
                raise self._error(f"#include '{name}' makes the source larger than "
                                  f"{MAX_EXPANDED_BYTES // (1024 * 1024)} MiB once includes are "
                                  f"expanded", display, n, loc)
            lines.extend(got[0])
            size += got[1]
        return lines, size

    def _error(self, message: str, display: str, line: int, loc: SourceLoc) -> ShaderError:
        return ShaderError(message, program=self.rp.defn.name, source_file=display,
                           source_line=line, loc=loc)
