"""Collecting diagnostics: errors and warnings with their source positions."""
from __future__ import annotations

import difflib
from typing import Iterable, Sequence

from compositor.errors import ScriptError, SourceLoc


class Reporter:
    """A list of :class:`ScriptError` (severity "error" or "warning")."""

    __slots__ = ("diagnostics",)

    def __init__(self, diagnostics: list[ScriptError] | None = None) -> None:
        self.diagnostics: list[ScriptError] = [] if diagnostics is None else diagnostics

    def error(self, loc: SourceLoc, message: str, notes: Sequence[str] = ()) -> None:
        self.diagnostics.append(ScriptError(message, loc, "error", notes))

    def warning(self, loc: SourceLoc, message: str, notes: Sequence[str] = ()) -> None:
        self.diagnostics.append(ScriptError(message, loc, "warning", notes))

    def extend(self, errors: Iterable[ScriptError]) -> None:
        self.diagnostics.extend(errors)

    @property
    def error_count(self) -> int:
        return sum(1 for d in self.diagnostics if d.severity == "error")


def did_you_mean(word: str, candidates: Iterable[str]) -> str:
    """``"; did you mean 'x'?"`` for the closest candidate, or ``""``."""
    close = difflib.get_close_matches(word, list(candidates), n=1, cutoff=0.75)
    if not close:
        close = difflib.get_close_matches(word.lower(), list(candidates), n=1, cutoff=0.75)
    return f"; did you mean '{close[0]}'?" if close else ""


def show(word: str, limit: int = 48) -> str:
    """A user's word for a message: control characters escaped, long ones
    shortened (a binary file's "word" can be thousands of bytes)."""
    text = "".join(ch if ch.isprintable() else ch.encode("unicode_escape").decode("ascii")
                   for ch in word[:limit + 1])
    return text[:limit] + "..." if len(word) > limit or len(text) > limit else text
