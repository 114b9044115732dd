"""Syntax nodes of a script: properties and objects, with their positions.

The parser (:mod:`compositor.script.parser`) makes these directly from the
tokens; the compiler (:mod:`compositor.script.compiler`) resolves imports,
inheritance and variables on them; the translators in :mod:`compositor.defs`
read them. Values are lark ``Token`` objects (``str`` subclasses that know
their line and column), so no position is ever lost and no copy is made of
the text; a token's file is its node's :class:`Source`.

Nodes are cheap on purpose (``__slots__``, no per-token wrapper objects):
the whole OGRE sample corpus is about 60,000 tokens and the budget for
compiling it is a few hundred milliseconds.
"""
from __future__ import annotations

from typing import Iterator, Union

from lark import Token

from compositor.errors import SourceLoc


class Source:
    """One script file: the name scripts know it by and where it lives."""

    __slots__ = ("name", "display", "lines", "_locs")

    def __init__(self, name: str, display: str, text: str) -> None:
        #: Flat resource name (``Examples.material``): what ``import`` names
        #: and what OGRE reports as a definition's origin.
        self.name = name
        #: A path a user can open, for messages.
        self.display = display
        self.lines = text.split("\n")
        self._locs: dict[tuple[int, int], SourceLoc] = {}

    def loc(self, line: int, column: int) -> SourceLoc:
        """A :class:`SourceLoc` with the line's text (shared per position)."""
        key = (line, column)
        loc = self._locs.get(key)
        if loc is None:
            text = self.lines[line - 1] if 0 < line <= len(self.lines) else ""
            loc = SourceLoc(self.display, line, column, text)
            self._locs[key] = loc
        return loc

    def loc_of(self, tok: Token | None) -> SourceLoc:
        if tok is None or tok.line is None:
            return SourceLoc(self.display)
        return self.loc(tok.line, tok.column)

    def end_loc(self) -> SourceLoc:
        """The position just after the last character of the file."""
        line = len(self.lines)
        return self.loc(line, len(self.lines[-1]) + 1)

    def __repr__(self) -> str:
        return f"Source({self.display!r})"


def is_synthetic(tok: Token) -> bool:
    """Tokens the parser inserted while recovering from an error are empty."""
    return tok.value == ""


class Prop:
    """A property: ``key value value ...`` on one line."""

    __slots__ = ("key", "values", "src")

    def __init__(self, key: Token, values: list[Token], src: Source) -> None:
        self.key = key
        self.values = values
        self.src = src

    @property
    def name(self) -> str:
        return self.key.value

    def loc(self, tok: Token | None = None) -> SourceLoc:
        return self.src.loc_of(self.key if tok is None else tok)

    def __repr__(self) -> str:
        return f"Prop({self.key.value!r}, {[v.value for v in self.values]!r})"


class Obj:
    """An object: ``[abstract] CLASS [NAME] [VALUES...] [: BASE...] { ... }``.

    ``head`` holds the header's words as written; :meth:`interpret` (called
    by the compiler, which knows the enclosing objects) splits them into
    class, name and values, because whether the second word is a name depends
    on the parent (a compositor ``pass`` has a type, not a name).
    """

    __slots__ = ("head", "base_toks", "children", "src", "lbrace", "rbrace",
                 "cls", "cls_tok", "name", "name_tok", "values", "abstract",
                 "variables", "overrides", "parent", "resolved", "inherited")

    def __init__(self, head: list[Token], base_toks: list[Token], children: list["Node"],
                 src: Source, lbrace: Token, rbrace: Token) -> None:
        self.head = head
        self.base_toks = base_toks
        self.children = children
        self.src = src
        self.lbrace = lbrace
        self.rbrace = rbrace
        self.cls = ""
        self.cls_tok: Token = head[0]
        self.name = ""
        self.name_tok: Token | None = None
        self.values: list[Token] = []
        self.abstract = False
        #: ``set $var value`` lines of this object: name -> (value, set token).
        self.variables: dict[str, tuple[str, Token]] = {}
        #: Properties inherited from bases, waiting to be put in front of the
        #: object's own children (OGRE's ``overrides`` list).
        self.overrides: list[Node] = []
        self.parent: Obj | None = None
        self.resolved = False
        #: Copied into its object from a base by inheritance (not written
        #: there): lets a translator say when a base's copy, placed after the
        #: object's own child by OGRE's overlay order, silently replaces it.
        self.inherited = False

    def loc(self, tok: Token | None = None) -> SourceLoc:
        return self.src.loc_of(self.cls_tok if tok is None else tok)

    def title(self) -> str:
        """How messages name this object: ``material 'Foo'`` or ``pass``."""
        return f"{self.cls} '{self.name}'" if self.name else self.cls

    def objects(self) -> Iterator["Obj"]:
        for c in self.children:
            if isinstance(c, Obj):
                yield c

    def props(self) -> Iterator[Prop]:
        for c in self.children:
            if isinstance(c, Prop):
                yield c

    def get_variable(self, name: str) -> tuple[str, Token] | None:
        """The value of ``$name`` in this object or an enclosing one."""
        obj: Obj | None = self
        while obj is not None:
            v = obj.variables.get(name)
            if v is not None:
                return v
            obj = obj.parent
        return None

    def clone(self, parent: "Obj | None") -> "Obj":
        """A deep copy of the object structure (properties are immutable and
        shared). As in OGRE the copy has no bases: it is already resolved."""
        c = Obj.__new__(Obj)
        c.head = self.head
        c.base_toks = []
        c.src = self.src
        c.lbrace = self.lbrace
        c.rbrace = self.rbrace
        c.cls = self.cls
        c.cls_tok = self.cls_tok
        c.name = self.name
        c.name_tok = self.name_tok
        c.values = self.values
        c.abstract = self.abstract
        c.variables = dict(self.variables)
        c.overrides = []
        c.parent = parent
        c.resolved = False
        c.inherited = self.inherited
        kids: list[Node] = []
        for k in self.children:
            kids.append(k.clone(c) if isinstance(k, Obj) else k)
        c.children = kids
        return c

    def __repr__(self) -> str:
        cls = self.cls or self.head[0].value
        return f"Obj({cls!r}, {self.name!r}, {len(self.children)} children)"


Node = Union[Prop, Obj]
