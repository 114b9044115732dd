"""Slider declarations of ``param_named`` lines, and the slider of a parameter.

A script author says how a parameter is shown in the viewer (and searched by
``evaluate --tune``) in a ``//!`` comment, at the end of the ``param_named``
line or on the comment lines just above it::

    param_named cSampleLengthScreenSpace float 0.06  //! range 0 100 scale 0.01 label "length (%)"
    //! range 0 pi/2 label "angle bias (rad)" help "ignores horizons below this angle"
    param_named cAngleBias float 0.2

Why a comment: OGRE's lexer (``ScriptLexer::_tokenize``) drops a ``//``
comment that starts a token before its parser sees the line, so a script
carrying declarations still loads in OGRE without even a warning; an extra property (``param_range ...``) or extra
values after ``param_named`` are words OGRE's translators would have to
accept (an unknown keyword in a program reference, a value count that does
not match the type), which a comment never needs. The declaration stays beside
the value it describes, so inheritance and ``import`` carry it with the line.

Words of a declaration (any order, any subset):

- ``range LO HI`` the slider's ends, in the units it shows (numbers, ``pi``,
  ``pi/N``, ``N*pi``);
- ``scale S`` the uniform's value is the slider's times ``S`` (a length shown
  in % of the screen, taken as a fraction: ``scale 0.01``);
- ``label "TEXT"``, ``help "TEXT"`` (the tooltip);
- ``int`` (a count held in a float uniform: an integer slider), ``bool``
  (a 0/1 switch: a checkbox), ``log`` (a logarithmic slider).

A parameter without a declaration gets a range guessed from its value
(:func:`guessed_spec`). The default is always the script's value: a
declaration never repeats it.
"""
from __future__ import annotations

import math
import re
import shlex
from dataclasses import dataclass, replace
from typing import Any, Literal

from compositor.errors import SourceLoc

MARK = "//!"

SliderKind = Literal["float", "bool", "int"]


@dataclass(frozen=True)
class SliderDef:
    """A ``//!`` declaration as written (slider units)."""

    lo: float | None = None
    hi: float | None = None
    scale: float = 1.0
    label: str = ""
    help: str = ""
    kind: SliderKind = "float"
    log: bool = False
    loc: SourceLoc | None = None


class SliderSyntaxError(ValueError):
    """A declaration that cannot be read; ``column`` is 1-based in its line."""

    def __init__(self, message: str, column: int) -> None:
        super().__init__(message)
        self.column = column


_PI = re.compile(r"^(?:(?P<k>[-+]?[0-9.]+(?:e[-+]?\d+)?)\*)?(?P<s>-)?pi(?:/(?P<d>[0-9.]+))?$",
                 re.I)


def _number(word: str) -> float:
    m = _PI.match(word)
    if m:
        v = math.pi * (float(m["k"]) if m["k"] else 1.0) / (float(m["d"]) if m["d"] else 1.0)
        return -v if m["s"] else v
    v = float(word)                          # ValueError: the caller says where
    if not math.isfinite(v):
        raise ValueError(word)
    return v


def parse(text: str, column: int = 1, loc: SourceLoc | None = None) -> SliderDef:
    """The declaration in ``text`` (what follows ``//!``); ``column``: where
    ``text`` starts in its line, for the error's position."""
    return SliderDef(loc=loc, **parse_fields(text, column))


def parse_fields(text: str, column: int = 1) -> dict[str, Any]:
    """The fields ``text`` sets (so that several comment lines add up)."""
    try:
        words = shlex.split(text, posix=True)
    except ValueError as exc:
        raise SliderSyntaxError(f"slider declaration: {exc} (quote labels with \")",
                                column) from None
    out: dict[str, Any] = {}
    i = 0

    def where(word: str) -> int:
        at = text.find(word)
        return column + (at if at >= 0 else 0)

    def numbers(key: str, n: int) -> list[float]:
        got = words[i + 1:i + 1 + n]
        if len(got) < n:
            raise SliderSyntaxError(f"slider declaration: '{key}' takes {n} number"
                                    f"{'s' if n > 1 else ''}", where(key))
        try:
            return [_number(w) for w in got]
        except ValueError:
            bad = next(w for w in got if not _is_number(w))
            raise SliderSyntaxError(f"slider declaration: '{key}' expected a number "
                                    f"(or pi, pi/N), got '{bad}'", where(bad)) from None

    while i < len(words):
        w = words[i]
        if w == "range":
            lo, hi = numbers(w, 2)
            if not lo < hi:
                raise SliderSyntaxError(f"slider declaration: range {lo:g} {hi:g} is empty; "
                                        f"expected LO < HI", where(w))
            out.update(lo=lo, hi=hi)
            i += 3
        elif w == "scale":
            (s,) = numbers(w, 1)
            if s == 0:
                raise SliderSyntaxError("slider declaration: scale 0 would map every slider "
                                        "value to 0", where(w))
            out["scale"] = s
            i += 2
        elif w in ("label", "help"):
            if i + 1 >= len(words):
                raise SliderSyntaxError(f"slider declaration: '{w}' takes a quoted text",
                                        where(w))
            out[w] = words[i + 1]
            i += 2
        elif w in ("int", "bool"):
            out["kind"] = w
            i += 1
        elif w == "log":
            out["log"] = True
            i += 1
        else:
            raise SliderSyntaxError(f"slider declaration: unknown word '{w}'; expected range, "
                                    f"scale, label, help, int, bool or log", where(w))
    if out.get("log") and out.get("lo", 1.0) <= 0:
        raise SliderSyntaxError("slider declaration: a log slider needs a range above 0",
                                where("log"))
    return out


def _is_number(word: str) -> bool:
    try:
        _number(word)
    except ValueError:
        return False
    return True


def find(lines: list[str], line: int) -> list[tuple[str, int, int]]:
    """The ``//!`` texts that belong to the property on ``line`` (1-based):
    (text, line, column) for the comment lines just above it, then the end
    of the line itself."""
    found: list[tuple[str, int, int]] = []
    above = line - 1
    while above >= 1:
        stripped = lines[above - 1].lstrip()
        if not stripped.startswith(MARK):
            break
        col = len(lines[above - 1]) - len(stripped) + len(MARK) + 1
        found.insert(0, (stripped[len(MARK):], above, col))
        above -= 1
    if 0 < line <= len(lines):
        text = lines[line - 1]
        # A comment starts only at the start of a token, as OGRE lexes it.
        m = re.search(r"(?:^|\s)//!", text)
        if m:
            at = m.end()
            found.append((text[at:], line, at + 1))
    return found


# --------------------------------------------------------------------------
# the slider a parameter gets
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class ParamSpec:
    """One slider (or checkbox): range and default in the units it shows."""

    uniform: str
    label: str
    lo: float
    hi: float
    default: float                      # in slider units
    scale: float = 1.0                  # uniform value = slider value * scale
    #: "int": a float uniform that holds a count (an integer slider).
    kind: SliderKind = "float"
    used_by: tuple[str, ...] = ()
    description: str = ""
    #: False for our shaders' extra uniforms, which the OGRE sample lacks.
    ogre: bool = True
    #: The OGRE sample's name for the slider (the reference notes' wording).
    reference: str = ""
    log: bool = False
    #: True when the script declares the range (else it is guessed).
    declared: bool = False

    def to_uniform(self, slider: float) -> float:
        if self.kind == "bool":
            return 1.0 if slider else 0.0
        if self.kind == "int":
            return float(int(round(float(slider))))
        return float(slider) * self.scale

    def from_uniform(self, value: Any) -> float:
        v = float(value[0] if isinstance(value, (tuple, list)) else value)
        if self.kind == "bool":
            return 1.0 if v != 0.0 else 0.0
        return v / self.scale

    @property
    def default_uniform(self) -> float:
        return self.to_uniform(self.default)


def _first(value: Any) -> float:
    if isinstance(value, (tuple, list)):
        return float(value[0]) if value else 0.0
    return float(value or 0.0)


def guessed_spec(uniform: str, value: Any) -> ParamSpec:
    """A slider for an undeclared parameter: its range guessed from the
    script's value, which is its default."""
    v = _first(value)
    if v > 0:
        lo, hi = 0.0, max(1.0, 4.0 * v)
    elif v < 0:
        lo, hi = 4.0 * v, -4.0 * v
    else:
        lo, hi = 0.0, 1.0
    return ParamSpec(uniform, uniform, lo, hi, v, ogre=False)


def spec_for(uniform: str, value: Any, slider: SliderDef | None = None) -> ParamSpec:
    """The slider of ``uniform`` whose script value is ``value``: the
    declared one (its range widened to hold the value if the script goes
    beyond it), else a guessed one."""
    if slider is None:
        return guessed_spec(uniform, value)
    base = guessed_spec(uniform, _first(value) / slider.scale)
    lo = base.lo if slider.lo is None else slider.lo
    hi = base.hi if slider.hi is None else slider.hi
    if slider.kind == "bool":
        lo, hi = 0.0, 1.0
    spec = ParamSpec(uniform, slider.label or uniform, lo, hi, 0.0, scale=slider.scale,
                     kind=slider.kind, description=slider.help, log=slider.log, declared=True,
                     ogre=False)
    v = spec.from_uniform(value) if value is not None else lo
    spec = replace(spec, default=v)
    if spec.kind != "bool" and not lo <= v <= hi:
        spec = replace(spec, lo=min(lo, v), hi=max(hi, v))
    return spec
