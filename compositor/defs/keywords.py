"""Keyword tables: how a translator checks and applies a property line.

Each object class's translator is a table ``keyword -> Keyword`` (a handler
with the number of arguments it takes and a short signature for messages),
so adding a keyword is one line, argument counts are checked in one place and
"did you mean" comes from the table:

    unknown keyword 'depth_chek' in pass; did you mean 'depth_check'?
    'depth_check' expects 1 argument (on|off), got 2

Values are read as OGRE reads them: booleans are on/off, true/false or
yes/no; numbers are parsed like C's ``strtod``/``strtol`` (base prefixes
``0x`` and ``0`` included, trailing characters ignored with a warning, as
OGRE silently does); enumerations list their choices when a value is not one
of them.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Mapping, Sequence

from lark import Token

from compositor.script.nodes import Obj, Prop
from compositor.script.report import Reporter, did_you_mean, show


class BadValue(Exception):
    """A value that cannot be used; the dispatcher reports it at ``tok``."""

    def __init__(self, tok: Token | None, message: str, notes: Sequence[str] = ()) -> None:
        super().__init__(message)
        self.tok = tok
        self.message = message
        self.notes = tuple(notes)


class Ctx:
    """What a translator needs: where to report, what it is translating, and
    where to put definitions found inside others (a program declared inside
    a pass, an unknown object kept)."""

    __slots__ = ("rep", "group", "origin", "out", "warned")

    def __init__(self, rep: Reporter, group: str, origin: str, out: Any = None) -> None:
        self.rep = rep
        self.group = group
        self.origin = origin
        self.out = out
        #: Unknown object classes already warned about in this script.
        self.warned: set[str] = set()

    def error(self, node: Prop | Obj, message: str, tok: Token | None = None,
              notes: Sequence[str] = ()) -> None:
        self.rep.error(node.loc(tok), message, notes)

    def warning(self, node: Prop | Obj, message: str, tok: Token | None = None,
                notes: Sequence[str] = ()) -> None:
        self.rep.warning(node.loc(tok), message, notes)

    def unknown_object(self, obj: Obj, where: str, known: Iterable[str],
                       plugins: bool = True) -> None:
        """An object class no translator knows.

        As OGRE with its plugins, classes such as ``rtshader_system`` in a
        texture unit (in a pass it is translated) are
        tolerated: kept (as :class:`UnknownObjectDef`) and warned about, once
        per class and script. A class that is one typo away from a known one
        is an error instead, and so is any unknown class where no plugin adds
        any (``plugins=False``: compositor techniques and targets).
        """
        from compositor.defs.model import UnknownObjectDef
        known = tuple(known)
        hint = did_you_mean(obj.cls, known)
        if hint:
            self.error(obj, f"unknown object '{show(obj.cls)}' in {where}{hint}")
            return
        if not plugins:
            # No OGRE plugin adds objects here and OGRE's compiler rejects them
            # ("token is not recognized"); kept as a warning, a one-line block such
            # as `target_output { input none pass render_quad {...} }` (read as an
            # object 'input') would lose its passes and render black.
            expected = ", ".join(f"'{k}'" for k in known)
            self.error(obj, f"unknown object '{show(obj.cls)}' in {where}: expected a "
                            f"property or {expected} (each property on a line of its own)")
            return
        if self.out is not None:
            self.out.unknown.append(UnknownObjectDef(obj.cls, obj.name, self.origin, obj.loc(),
                                                     "" if where == "a script" else where))
        if obj.cls in self.warned:
            return
        self.warned.add(obj.cls)
        plugin = PLUGIN_CLASSES.get(obj.cls)
        note = (f"'{obj.cls}' is read by OGRE's {plugin}" if plugin else
                "an OGRE plugin may define it; this compiler does not translate it")
        self.warning(obj, f"unknown object class '{show(obj.cls)}' in {where}: kept, not "
                          f"compiled (further '{show(obj.cls)}' objects in this script are not "
                          f"reported)",
                     notes=(note,))


#: Object classes of OGRE plugins and script kinds we do not compile.
PLUGIN_CLASSES = {
    "rtshader_system": "Run Time Shader System (RTSS)",
    "texture_source": "external texture source plugins",
    "particle_system": "particle scripts (.particle)",
    "overlay": "overlay scripts (.overlay)",
    "overlay_element": "overlay scripts (.overlay)",
}


Handler = Callable[[Any, Prop, Ctx], None]


@dataclass(frozen=True)
class Keyword:
    handler: Handler
    min_args: int = 1
    max_args: int | None = 1
    #: What the arguments are, for messages: "(on|off)", "R G B [A]".
    signature: str = ""
    #: Deprecated spellings (OGRE warns and goes on): the replacement.
    deprecated: str = ""

    def count_message(self, name: str, got: int) -> str:
        lo, hi = self.min_args, self.max_args
        if hi == lo:
            want = f"{lo} argument{'s' if lo != 1 else ''}"
        elif hi is None:
            want = f"at least {lo} argument{'s' if lo != 1 else ''}"
        elif hi == lo + 1:
            want = f"{lo} or {hi} arguments"
        else:
            want = f"{lo} to {hi} arguments"
        sig = f" ({self.signature})" if self.signature else ""
        return f"'{name}' expects {want}{sig}, got {got}"


class KeywordTable:
    """The properties (and child object classes) of one object class."""

    def __init__(self, where: str, keywords: Mapping[str, Keyword],
                 objects: Iterable[str] = ()) -> None:
        self.where = where
        self.keywords = dict(keywords)
        self.objects = tuple(objects)

    def apply(self, target: Any, prop: Prop, ctx: Ctx) -> bool:
        """Check ``prop`` against the table and run its handler.

        Returns False (after reporting) when the keyword is unknown, the
        argument count is wrong or a value is bad.
        """
        name = prop.key.value
        kw = self.keywords.get(name)
        if kw is None:
            self.unknown(prop, ctx)
            return False
        n = len(prop.values)
        if n < kw.min_args or (kw.max_args is not None and n > kw.max_args):
            ctx.error(prop, kw.count_message(name, n),
                      prop.values[kw.max_args] if kw.max_args is not None and n > kw.max_args
                      else None)
            return False
        if kw.deprecated:
            ctx.warning(prop, f"'{name}' is deprecated; use {kw.deprecated}")
        try:
            kw.handler(target, prop, ctx)
        except BadValue as bad:
            ctx.error(prop, bad.message, bad.tok, bad.notes)
            return False
        return True

    def unknown(self, prop: Prop, ctx: Ctx) -> None:
        name = prop.key.value
        hint = did_you_mean(name, list(self.keywords) + list(self.objects))
        ctx.error(prop, f"unknown keyword '{show(name)}' in {self.where}{hint}")


# --------------------------------------------------------------------------
# value readers (raise BadValue)
# --------------------------------------------------------------------------

BOOLEANS = {"on": True, "off": False, "true": True, "false": False, "yes": True, "no": False}

_FLOAT = re.compile(r"[+-]?(?:\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?)")
_INT = re.compile(r"[+-]?(?:0[xX][0-9a-fA-F]+|0[0-7]*|[1-9]\d*)")


def arg(prop: Prop, i: int) -> Token:
    if i >= len(prop.values):
        raise BadValue(None, f"'{prop.key.value}' is missing argument {i + 1}")
    return prop.values[i]


def boolean(prop: Prop, i: int = 0) -> bool:
    t = arg(prop, i)
    v = BOOLEANS.get(t.value)
    if v is None:
        raise BadValue(t, f"'{prop.key.value}' expects on or off, got '{show(t.value)}'"
                       + did_you_mean(t.value, BOOLEANS))
    return v


def parse_float(text: str) -> tuple[float, str] | None:
    """OGRE's (strtod's) reading: the number at the start, and what is left."""
    m = _FLOAT.match(text)
    if m is None:
        return None
    return float(m.group(0)), text[m.end():]


def parse_int(text: str) -> tuple[int, str] | None:
    """C's ``strtol(text, 0)``: decimal, ``0x`` hex or ``0`` octal, and the rest."""
    m = _INT.match(text)
    if m is None:
        return None
    s = m.group(0)
    sign = -1 if s.startswith("-") else 1
    body = s.lstrip("+-")
    if body[:2] in ("0x", "0X"):
        value = int(body[2:], 16)
    elif len(body) > 1 and body.startswith("0"):
        value = int(body, 8)
    else:
        value = int(body)
    return sign * value, text[m.end():]


def number(prop: Prop, i: int, ctx: Ctx, what: str = "a number") -> float:
    t = arg(prop, i)
    got = parse_float(t.value)
    if got is None:
        raise BadValue(t, f"'{prop.key.value}' expects {what}, got '{show(t.value)}'")
    value, rest = got
    if rest:
        ctx.warning(prop, f"'{t.value}' is read as {value:g}: OGRE ignores the trailing "
                          f"'{rest}'", t)
    return value


def integer(prop: Prop, i: int, ctx: Ctx, what: str = "an integer",
            unsigned: bool = False) -> int:
    t = arg(prop, i)
    got = parse_int(t.value)
    if got is None:
        raise BadValue(t, f"'{prop.key.value}' expects {what}, got '{show(t.value)}'")
    value, rest = got
    if rest:
        ctx.warning(prop, f"'{t.value}' is read as {value}: OGRE ignores the trailing "
                          f"'{rest}'", t)
    if unsigned and value < 0:
        wrapped = value % (1 << 32)
        ctx.warning(prop, f"'{t.value}' is negative; as an unsigned 32-bit value it is "
                          f"{wrapped}", t)
        value = wrapped
    return value


def index(prop: Prop, i: int, ctx: Ctx, what: str) -> int:
    """A texture unit or MRT index: OGRE reads it as unsigned, so -1 would be
    4294967295 and the message about it would not show what was written."""
    value = integer(prop, i, ctx, what)
    if value < 0:
        raise BadValue(prop.values[i], f"'{prop.key.value}' expects {what} >= 0, got {value}")
    return value


def choice(prop: Prop, i: int, choices: Mapping[str, Any], what: str = "") -> Any:
    t = arg(prop, i)
    if t.value in choices:
        return choices[t.value]
    listed = "|".join(choices)
    raise BadValue(t, f"'{prop.key.value}' expects {what or listed}, got '{show(t.value)}'"
                   + did_you_mean(t.value, choices))


def numbers(prop: Prop, start: int, count: int, ctx: Ctx) -> tuple[float, ...]:
    return tuple(number(prop, k, ctx) for k in range(start, start + count))


def colour(prop: Prop, ctx: Ctx, default_alpha: float = 1.0, start: int = 0,
           ) -> tuple[float, float, float, float]:
    """``R G B [A]`` (OGRE needs at least three numbers)."""
    vals = [number(prop, k, ctx) for k in range(start, min(len(prop.values), start + 4))]
    if len(vals) < 3:
        raise BadValue(prop.values[-1] if prop.values else None,
                       f"'{prop.key.value}' expects a colour R G B [A], got {len(vals)} "
                       f"value{'s' if len(vals) != 1 else ''}")
    if len(vals) == 3:
        vals.append(default_alpha)
    return (vals[0], vals[1], vals[2], vals[3])


# --------------------------------------------------------------------------
# keyword builders
# --------------------------------------------------------------------------

def flag(field: str) -> Keyword:
    """``KEY on|off`` -> ``target.field``."""
    def h(t: Any, p: Prop, c: Ctx) -> None:
        setattr(t, field, boolean(p))
    return Keyword(h, 1, 1, "on|off")


def enum(field: str, choices: Mapping[str, Any]) -> Keyword:
    def h(t: Any, p: Prop, c: Ctx) -> None:
        setattr(t, field, choice(p, 0, choices))
    return Keyword(h, 1, 1, "|".join(choices))


def real(field: str, signature: str = "number") -> Keyword:
    def h(t: Any, p: Prop, c: Ctx) -> None:
        setattr(t, field, number(p, 0, c))
    return Keyword(h, 1, 1, signature)


def uint(field: str, signature: str = "integer") -> Keyword:
    def h(t: Any, p: Prop, c: Ctx) -> None:
        setattr(t, field, integer(p, 0, c, "a non-negative integer", unsigned=True))
    return Keyword(h, 1, 1, signature)


def string(field: str, signature: str = "name") -> Keyword:
    def h(t: Any, p: Prop, c: Ctx) -> None:
        setattr(t, field, p.values[0].value)
    return Keyword(h, 1, 1, signature)


def keep(min_args: int = 1, max_args: int | None = 1, signature: str = "",
         check: Callable[[Prop, Ctx], None] | None = None, deprecated: str = "") -> Keyword:
    """Validated (count, and ``check`` if given) and kept verbatim in
    ``target.attributes``: properties with no effect on a programmable
    pipeline, or that only a later stage interprets."""
    def h(t: Any, p: Prop, c: Ctx) -> None:
        if check is not None:
            check(p, c)
        t.attributes[p.key.value] = tuple(v.value for v in p.values)
    return Keyword(h, min_args, max_args, signature, deprecated)


def check_numbers(start: int = 0, end: int | None = None) -> Callable[[Prop, Ctx], None]:
    def c(p: Prop, ctx: Ctx) -> None:
        for k in range(start, len(p.values) if end is None else min(end, len(p.values))):
            number(p, k, ctx)
    return c


def check_choice(i: int, choices: Iterable[str]) -> Callable[[Prop, Ctx], None]:
    opts = {k: k for k in choices}

    def c(p: Prop, ctx: Ctx) -> None:
        if i < len(p.values):
            choice(p, i, opts)
    return c


def check_all(*checks: Callable[[Prop, Ctx], None]) -> Callable[[Prop, Ctx], None]:
    def c(p: Prop, ctx: Ctx) -> None:
        for chk in checks:
            chk(p, ctx)
    return c
