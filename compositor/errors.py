"""User-facing errors and diagnostics.

Every error a user can cause derives from :class:`CompositorError`, so the CLI
can print it without a traceback. Errors that come from a script carry a
:class:`SourceLoc`; the text form is ``FILE:LINE:COL: error: MESSAGE`` followed
by the offending source line and a caret, as compilers print them.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Literal, Sequence

Severity = Literal["error", "warning"]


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
        text = self.line_text.rstrip("\r\n").expandtabs(1)
        col = max(1, min(self.column, len(text) + 1))
        return f"    {text}\n    {' ' * (col - 1)}^"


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
        super().__init__(message, loc)
        self.severity: Severity = severity
        self.notes = tuple(notes)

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


class ScriptErrors(CompositorError):
    """Several script errors raised together (e.g. by a strict load)."""

    def __init__(self, errors: Iterable[ScriptError]) -> None:
        self.errors = list(errors)
        super().__init__("\n".join(e.format() for e in self.errors) or "script errors")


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
