"""User-facing errors and diagnostics.

Every error a user can cause derives from :class:`CompositorError`, so the CLI
can print it without a traceback. Errors that come from a script carry a
:class:`SourceLoc`; the text form is ``FILE:LINE:COL: error: MESSAGE`` followed
by the offending source line and a caret, as compilers print them.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Iterator, Literal, Sequence

Severity = Literal["error", "warning"]

#: Characters of a long source line an excerpt shows around the column (one
#: diagnostic on a 10 MB line must not print 10 MB).
EXCERPT_WIDTH = 120
#: Diagnostics printed per file, and in all, before the rest are only counted
#: (clang stops at 20 errors by default; these keep a whole group readable).
MAX_PER_FILE = 50
MAX_TOTAL = 500
#: The longest message or note a diagnostic keeps: a word of the input that
#: a message quotes (a 100,000-character variable name) is cut, not echoed.
MAX_MESSAGE = 2000


def clip(text: str, limit: int = MAX_MESSAGE) -> str:
    """``text`` cut to ``limit`` characters, saying how much was left out."""
    if len(text) <= limit:
        return text
    # the result is itself under the limit, so clipping again (a diagnostic
    # rebuilt from the cache) changes nothing
    keep = limit - 48
    return f"{text[:keep]}... ({len(text) - keep:,} more characters)"


@dataclass(frozen=True, slots=True)
class SourceLoc:
    """A position in a script: 1-based line and column."""

    file: str
    line: int = 0
    column: int = 0
    #: The text of the line (for the caret excerpt); empty when unknown.
    line_text: str = field(default="", compare=False, repr=False)

    def __str__(self) -> str:
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{self.column}"

    def excerpt(self) -> str:
        """The source line with a caret under the column, or '' if unknown."""
        if not self.line_text or self.line <= 0:
            return ""
        text = self.line_text.rstrip("\r\n")
        col = max(1, min(self.column, len(text) + 1))
        prefix = suffix = ""
        if len(text) > EXCERPT_WIDTH:
            start = max(0, min(col - 1 - EXCERPT_WIDTH // 2, len(text) - EXCERPT_WIDTH))
            end = start + EXCERPT_WIDTH
            prefix = "..." if start > 0 else ""
            suffix = "..." if end < len(text) else ""
            text = text[start:end]
            col -= start
        # one character per character, so the caret stays under the column;
        # control characters (a terminal escape in a binary file) are not echoed
        text = "".join(" " if ch == "\t" else ch if ch.isprintable() else "?" for ch in text)
        return f"    {prefix}{text}{suffix}\n    {' ' * (len(prefix) + col - 1)}^"


class CompositorError(Exception):
    """Base of every error a user's input can cause."""

    loc: SourceLoc | None = None

    def __init__(self, message: str, loc: SourceLoc | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.loc = loc

    def __str__(self) -> str:
        if self.loc is None:
            return self.message
        return f"{self.loc}: error: {self.message}"


class ScriptError(CompositorError):
    """An error (or warning) found while reading a script.

    ``severity`` is "error" or "warning"; warnings are collected in the same
    lists but do not make ``compositor check`` fail.
    """

    def __init__(self, message: str, loc: SourceLoc, severity: Severity = "error",
                 notes: Sequence[str] = ()) -> None:
        super().__init__(clip(message), loc)
        self.severity: Severity = severity
        self.notes = tuple(clip(n) for n in notes)

    @property
    def file(self) -> str:
        return self.loc.file

    @property
    def line(self) -> int:
        return self.loc.line

    @property
    def column(self) -> int:
        return self.loc.column

    def headline(self) -> str:
        return f"{self.loc}: {self.severity}: {self.message}"

    def __str__(self) -> str:
        return self.headline()

    def format(self, excerpt: bool = True) -> str:
        parts = [self.headline()]
        if excerpt and self.loc.excerpt():
            parts.append(self.loc.excerpt())
        parts.extend(f"    note: {n}" for n in self.notes)
        return "\n".join(parts)


def format_capped(diagnostics: Iterable[ScriptError], per_file: int | None = MAX_PER_FILE,
                  excerpt: bool = True, total: int | None = MAX_TOTAL) -> Iterator[str]:
    """Each diagnostic formatted, at most ``per_file`` of each file and
    ``total`` in all (None: no limit); what is left out is counted in note
    lines (99,999 duplicate definitions would print 21 MB)."""
    shown: dict[str, int] = {}
    hidden: dict[str, list[int]] = {}
    printed = 0
    past_total = [0, 0]
    past_total_files: set[str] = set()
    for d in diagnostics:
        f = d.loc.file
        kind = 0 if d.severity == "error" else 1
        n = shown.get(f, 0)
        if per_file is not None and n >= per_file:
            hidden.setdefault(f, [0, 0])[kind] += 1
            continue
        if total is not None and printed >= total:
            past_total[kind] += 1
            past_total_files.add(f)
            continue
        shown[f] = n + 1
        printed += 1
        yield d.format(excerpt=excerpt)
    for f, counts in hidden.items():
        yield (f"{f}: note: {_counted(counts)} not shown (the first {per_file} of this "
               f"file are; --max-per-file 0 shows all)")
    if any(past_total):
        files = len(past_total_files)
        yield (f"note: {_counted(past_total)} in {files:,} file{'s' if files != 1 else ''} not "
               f"shown (the first {total} are; --max-total 0 shows all)")


def _counted(counts: Sequence[int]) -> str:
    parts = [f"{n:,} more {word}{'s' if n != 1 else ''}"
             for n, word in zip(counts, ("error", "warning")) if n]
    return " and ".join(parts)


class ScriptErrors(CompositorError):
    """Several script errors raised together (e.g. by a strict load)."""

    def __init__(self, errors: Iterable[ScriptError]) -> None:
        self.errors = list(errors)
        super().__init__("\n".join(format_capped(self.errors)) or "script errors")


class ResourceNotFound(CompositorError):
    """A named resource is in none of the group's locations."""

    def __init__(self, name: str, group: str, searched: Sequence[str],
                 loc: SourceLoc | None = None, what: str = "resource") -> None:
        self.name = name
        self.group = group
        self.searched = tuple(searched)
        where = ", ".join(self.searched) if self.searched else "(no locations)"
        super().__init__(f"{what} '{name}' not found in resource group '{group}'; "
                         f"searched: {where}", loc)


class GraphError(CompositorError):
    """An error found while compiling a chain into a render graph."""


class ShaderError(CompositorError):
    """A GLSL program failed to compile or link.

    ``program`` is the script name of the program, ``source_file`` and
    ``source_line`` point into the GLSL file, ``material`` names the material
    whose pass uses the program.
    """

    def __init__(self, message: str, program: str = "", source_file: str = "",
                 source_line: int = 0, material: str = "",
                 loc: SourceLoc | None = None) -> None:
        self.program = program
        self.source_file = source_file
        self.source_line = source_line
        self.material = material
        where = source_file + (f":{source_line}" if source_line else "")
        head = f"program '{program}'" if program else "program"
        if where:
            head += f" ({where})"
        if material:
            head += f" used by material '{material}'"
        super().__init__(f"{head}: {message}", loc)


class OutputError(CompositorError):
    """An output could not be written; whatever was there before is unchanged."""


class UsageError(CompositorError):
    """Bad command-line or API arguments."""
