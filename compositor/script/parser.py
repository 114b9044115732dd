"""Text to syntax nodes: the lark grammar, an inline transformer, error recovery.

:func:`parse` never raises for bad input. Every syntax error becomes a
:class:`~compositor.errors.ScriptError` naming the file, line and column and
what was expected, and parsing goes on so that the rest of the file still
compiles, as OGRE's compiler does:

- an unmatched ``}`` is dropped;
- at the end of the file every block still open is closed (one error per
  unclosed ``{``, pointing at the brace and the object it opened);
- a ``{`` with no header in front gets an empty header (the object is then
  skipped by the compiler, the error is already reported);
- an object header that is followed by something other than ``{`` gets one;
- an unterminated string or comment ends the line (string) or the file
  (comment, as in OGRE);
- after more than :data:`MAX_ERRORS` errors the rest of the file is skipped.
"""
from __future__ import annotations

import re
import threading
from dataclasses import dataclass, field
from pathlib import Path

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from compositor.compat import line_counter, value_stack
from compositor.errors import ScriptError, SourceLoc
from compositor.script.nodes import Node, Obj, Prop, Source, is_synthetic
from compositor.script.report import show

GRAMMAR_FILE = Path(__file__).with_name("grammar.lark")

#: Syntax errors reported per file before the rest of it is skipped.
MAX_ERRORS = 50
#: Unclosed blocks reported one by one at the end of a file.
_MAX_UNCLOSED = 10

#: Object classes the translators know, used only to guess what a broken
#: header meant (a forgotten '{' or a stray ':').
OBJECT_CLASSES = frozenset({
    "material", "technique", "pass", "texture_unit", "vertex_program", "fragment_program",
    "geometry_program", "tessellation_hull_program", "tessellation_domain_program",
    "compute_program", "mesh_program", "task_program", "vertex_program_ref",
    "fragment_program_ref", "geometry_program_ref", "tessellation_hull_program_ref",
    "tessellation_domain_program_ref", "compute_program_ref", "mesh_program_ref",
    "task_program_ref", "shadow_caster_vertex_program_ref",
    "shadow_caster_fragment_program_ref", "shadow_receiver_vertex_program_ref",
    "shadow_receiver_fragment_program_ref", "default_params", "shared_params", "sampler",
    "compositor", "target", "target_output", "chain", "rtshader_system", "texture_source",
    "particle_system", "emitter", "affector", "overlay", "overlay_element", "container",
    "element"})

_TOKEN_NAMES = {
    "LBRACE": "'{'", "RBRACE": "'}'", "COLON": "':'", "WORD": "a word",
    "QUOTED": "a quoted string", "VARIABLE": "a variable", "_NL": "a newline",
    "$END": "the end of the file",
}


@dataclass
class ParsedScript:
    """The top-level nodes of one file and the syntax errors found in it."""

    src: Source
    nodes: list[Node]
    errors: list[ScriptError] = field(default_factory=list)


class _Build(Transformer):
    """Rule callbacks run by the LALR parser as it reduces (no parse tree).

    ``src`` is set per parse (under :data:`_LOCK`).
    """

    src: Source

    def __init__(self) -> None:
        super().__init__(visit_tokens=False)

    def start(self, c: list) -> list[Node]:
        if not c:
            return []
        nodes = c[0] if isinstance(c[0], list) else []
        if isinstance(c[-1], Prop):
            nodes.append(c[-1])
        return nodes

    # stmts, words and bases: left-recursive lists
    def list_first(self, c: list) -> list:
        return c

    def list_more(self, c: list) -> list:
        lst = c[0]
        lst.append(c[1])
        return lst

    def list_keep(self, c: list) -> list:
        return c[0]

    def list_first_quoted(self, c: list) -> list:
        t = c[0]
        return [Token.new_borrow_pos("QUOTED", unquote(t.value), t)]

    def list_more_quoted(self, c: list) -> list:
        lst = c[0]
        t = c[1]
        lst.append(Token.new_borrow_pos("QUOTED", unquote(t.value), t))
        return lst

    def prop(self, c: list) -> Prop:
        w = c[0]
        return Prop(w[0], w[1:], self.src)

    last = prop

    def block(self, c: list) -> tuple:
        # LBRACE [stmts] [last] RBRACE
        kids: list = []
        n = len(c)
        if n > 2:
            if isinstance(c[1], list):
                kids = c[1]
            if isinstance(c[n - 2], Prop) and (n == 4 or not isinstance(c[1], list)):
                kids.append(c[n - 2])
        return c[0], kids, c[-1]

    def obj(self, c: list) -> Obj:
        lb, kids, rb = c[1]
        return Obj(c[0], [], kids, self.src, lb, rb)

    def obj_bases(self, c: list) -> Obj:
        lb, kids, rb = c[3]
        return Obj(c[0], c[2], kids, self.src, lb, rb)


_ESCAPED = re.compile(r'\\+(.)', re.S)


def unquote(text: str) -> str:
    """The value of a quoted token, as OGRE's lexer reads it.

    The quotes go; a backslash (or a run of them) before ``"`` is dropped,
    leaving the quote; before any other character one backslash is kept.
    """
    body = text[1:-1]
    if "\\" not in body:
        return body
    return _ESCAPED.sub(lambda m: '"' if m.group(1) == '"' else "\\" + m.group(1), body)


_LOCK = threading.Lock()
_BUILD = _Build()
_LARK: Lark | None = None


def _lark() -> Lark:
    global _LARK
    if _LARK is None:
        _LARK = Lark(GRAMMAR_FILE.read_text(encoding="utf-8"), parser="lalr",
                     lexer="contextual", transformer=_BUILD, maybe_placeholders=False,
                     propagate_positions=False, cache=_grammar_cache_path())
    return _LARK


def _grammar_cache_path() -> str | bool:
    """Lark can pickle the analysed grammar; keep it with our other caches."""
    from compositor.cachedir import cache_dir
    d = cache_dir()
    if d is None:
        return False
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return str(d / "grammar.lark-cache")


def parse(text: str, src: Source) -> ParsedScript:
    """Parse one script's text; ``src`` names it in nodes and errors."""
    recovery = _Recovery(text, src)
    with _LOCK:
        _BUILD.src = src
        parser = _lark()
        try:
            nodes = parser.parse(text, on_error=recovery.on_error)
        except UnexpectedInput as exc:  # recovery gave up: report, keep nothing
            recovery.report_final(exc)
            nodes = []
        except RecursionError:
            recovery.add(src.end_loc(), "script is nested too deeply to compile")
            nodes = []
    return ParsedScript(src, nodes or [], recovery.errors)


class _Recovery:
    """The ``on_error`` handler of one parse: reports, then repairs."""

    def __init__(self, text: str, src: Source) -> None:
        self.text = text
        self.src = src
        self.errors: list[ScriptError] = []
        self.last_pos: tuple[int, int] | None = None
        self.gave_up = False

    # -- reporting -----------------------------------------------------------
    def add(self, loc: SourceLoc, message: str, notes: tuple[str, ...] = ()) -> None:
        self.errors.append(ScriptError(message, loc, "error", notes))

    def report(self, line: int, column: int, message: str, notes: tuple[str, ...] = ()) -> None:
        # Cascades: a second complaint about the same spot says nothing new.
        if self.last_pos == (line, column):
            return
        self.last_pos = (line, column)
        self.add(self.src.loc(line, column), message, notes)

    def report_final(self, exc: UnexpectedInput) -> None:
        line = getattr(exc, "line", 0) or len(self.src.lines)
        col = getattr(exc, "column", 0) or 1
        self.add(self.src.loc(line, col), "cannot recover from the syntax errors before this "
                                          "point; the file is ignored")

    # -- the handler ---------------------------------------------------------
    def on_error(self, e: UnexpectedInput) -> bool:
        if len(self.errors) >= MAX_ERRORS and not self.gave_up:
            self._give_up(e)
        if isinstance(e, UnexpectedCharacters):
            if self.gave_up:
                self._skip_rest(e.interactive_parser)
                return True
            return self._bad_characters(e)
        if isinstance(e, UnexpectedToken):
            if e.token.type == "$END":
                self._close_all(e, report=not self.gave_up)
                return True
            if self.gave_up:
                self._skip_rest(e.interactive_parser)
                return True
            return self._bad_token(e)
        return False

    def _give_up(self, e: UnexpectedInput) -> None:
        self.gave_up = True
        line = getattr(e, "line", 1) or 1
        col = getattr(e, "column", 1) or 1
        self.add(self.src.loc(line, col),
                 f"too many errors ({MAX_ERRORS}); the rest of the file is skipped")

    def _skip_rest(self, ip) -> None:
        counter = line_counter(ip)
        pos = counter.char_pos
        counter.feed(self.text[pos:])

    def _skip_line(self, ip, newline: bool) -> None:
        """Drop the rest of the current line (the statement is beyond repair);
        with ``newline`` also the line break, so no statement is left open."""
        counter = line_counter(ip)
        pos = counter.char_pos
        end = self.text.find("\n", pos)
        if end < 0:
            end = len(self.text)
        elif newline:
            end += 1
        counter.feed(self.text[pos:end])

    def _bad_characters(self, e: UnexpectedCharacters) -> bool:
        ip = e.interactive_parser
        counter = line_counter(ip)
        pos = counter.char_pos
        rest = self.text[pos:pos + 2]
        if rest.startswith("/*"):
            self.report(e.line, e.column, "unterminated comment: '/*' has no closing '*/'")
            self._skip_rest(ip)                      # OGRE: a comment to the end of file
        elif rest.startswith('"'):
            self.report(e.line, e.column, "unterminated string: expected a closing '\"' "
                                          "before the end of the line",
                        ('a quote inside a string is written \\"',))
            self._skip_line(ip, newline=False)       # the property still ends here
        else:
            ch = self.text[pos:pos + 1]
            self.report(e.line, e.column, f"unexpected character '{show(ch)}'")
            counter.feed(ch)
        return True

    def _header(self, ip) -> list[Token]:
        """The words of the header being parsed, from the parser's value
        stack: ``[... words, COLON, bases]`` or ``[... words]``."""
        stack = value_stack(ip)
        for i in range(len(stack) - 1, 0, -1):
            v = stack[i]
            if isinstance(v, Token) and v.type == "COLON" and isinstance(stack[i - 1], list):
                return stack[i - 1]
        for v in reversed(stack):
            if isinstance(v, list) and v and isinstance(v[0], Token) and v[0].type == "WORD":
                return v
        return []

    @staticmethod
    def _header_end(ip) -> tuple[int, int] | None:
        """Where the header's last word ends (where its '{' belongs)."""
        for v in reversed(value_stack(ip)):
            if isinstance(v, list) and v and isinstance(v[-1], Token):
                t = v[-1]
                if t.end_line is not None:
                    return t.end_line, t.end_column
                return None
        return None

    @staticmethod
    def _header_text(ip) -> str:
        stack = value_stack(ip)
        for i in range(len(stack) - 1, 0, -1):
            v = stack[i]
            if isinstance(v, Token) and v.type == "COLON" and isinstance(stack[i - 1], list):
                bases = stack[i + 1] if i + 1 < len(stack) and isinstance(stack[i + 1], list) \
                    else []
                return (" ".join(t.value for t in stack[i - 1]) + " : "
                        + " ".join(t.value for t in bases)).strip()
        for v in reversed(stack):
            if isinstance(v, list) and v and isinstance(v[0], Token):
                return " ".join(t.value for t in v)
        return ""

    def _bad_token(self, e: UnexpectedToken) -> bool:
        tok: Token = e.token
        ip = e.interactive_parser
        expected = set(e.expected) if e.expected else set(ip.accepts())
        line, col = tok.line or 1, tok.column or 1
        if is_synthetic(tok):
            return True
        in_header = "LBRACE" in expected and "WORD" not in expected
        if tok.type == "RBRACE":
            if in_header:
                # `key a:b` in a block: the colon made this an object header
                self._no_block(ip, tok, line, col)
                ip.feed_token(tok)
                return True
            self.report(line, col, "unmatched '}': no block is open here")
            return True                                   # drop it
        if tok.type == "LBRACE":
            if "WORD" in expected:
                if "QUOTED" in expected:      # right after ':'
                    self.report(line, col, "expected the name of a base object after ':'")
                else:                         # at the start of a statement
                    self.report(line, col, "expected an object header (a class and optional "
                                           "name) before '{'")
                ip.feed_token(Token.new_borrow_pos("WORD", "", tok))
                ip.feed_token(tok)
                return True
            self.report(line, col, f"unexpected '{{'; expected {self._describe(expected)}")
            return True
        if tok.type == "COLON":
            self.report(line, col, "unexpected ':'; a colon introduces the bases of an object "
                                   "header ('material NAME : BASE {')")
            return True
        if tok.type in ("WORD", "QUOTED", "VARIABLE"):
            if in_header:
                self._no_block(ip, tok, line, col)
                ip.feed_token(tok)
                return True
            if tok.type == "VARIABLE" and "QUOTED" in expected:
                self.report(line, col, f"a variable ({tok.value}) cannot name a base object")
                return True
            if "WORD" in expected:
                what = "a quoted string" if tok.type == "QUOTED" else f"variable {tok.value}"
                self.report(line, col, f"expected a keyword or object class at the start of "
                                       f"a line, got {what}")
                self._skip_line(ip, newline=True)
                return True
        self.report(line, col, f"unexpected {self._describe_token(tok)}; expected "
                               f"{self._describe(expected)}")
        return True

    def _no_block(self, ip, tok: Token, line: int, col: int) -> None:
        """A header (``NAME : BASE``) followed by something other than '{'.

        For an object class the brace was probably forgotten: open the block
        here, so what follows becomes its contents. For any other word the
        colon was probably meant as part of a value: give the header an empty
        block (the compiler skips it) and go on with the token.
        """
        head = self._header(ip)
        cls = head[0].value if head else ""
        if cls == "abstract" and len(head) > 1:
            cls = head[1].value
        if cls in OBJECT_CLASSES:
            end = self._header_end(ip)
            if end is not None:
                line, col = end
            self.report(line, col, f"expected '{{' after object header '{self._header_text(ip)}'")
            ip.feed_token(Token.new_borrow_pos("LBRACE", "", tok))
        else:
            self.report(head[0].line if head else line, head[0].column if head else col,
                        f"unexpected ':' in '{show(cls)}': a colon introduces the bases of an "
                        f"object header ('material NAME : BASE {{'); this line is ignored")
            ip.feed_token(Token.new_borrow_pos("LBRACE", "", tok))
            ip.feed_token(Token.new_borrow_pos("RBRACE", "", tok))

    def _close_all(self, e: UnexpectedToken, report: bool) -> None:
        """End of file inside blocks: report each open '{' and close it."""
        ip = e.interactive_parser
        tok = e.token
        line = tok.line or len(self.src.lines)
        col = tok.column or 1
        open_braces = self._open_braces()
        if report:
            for brace, header in open_braces[:_MAX_UNCLOSED]:
                what = f"'{header}'" if header else "the block"
                self.add(self.src.loc(brace.line, brace.column),
                         f"expected '}}' to close {what} opened here, before the end of the file")
            if len(open_braces) > _MAX_UNCLOSED:
                self.add(self.src.end_loc(), f"{len(open_braces) - _MAX_UNCLOSED} more blocks "
                                             f"are not closed")
        # Close what the scan found in one go (asking the parser what it
        # accepts after every brace would be quadratic in the depth), then
        # finish whatever statement is left half-written.
        for _ in open_braces:
            try:
                ip.feed_token(Token("RBRACE", "", 0, line, col))
            except UnexpectedToken:
                break
        for _ in range(1000):
            acc = ip.accepts()
            if "$END" in acc:
                return
            if "RBRACE" in acc:
                ip.feed_token(Token("RBRACE", "", 0, line, col))
            elif "LBRACE" in acc:
                if report:
                    self.report(line, col, "expected '{' after object header")
                ip.feed_token(Token("LBRACE", "", 0, line, col))
            elif "WORD" in acc:
                if report:
                    self.report(line, col, "expected the name of a base object after ':'")
                ip.feed_token(Token("WORD", "", 0, line, col))
            else:
                return

    def _open_braces(self) -> list[tuple[Token, str]]:
        """Braces never closed, with the first words of their header.

        Re-lexes the file (only on this error path) and matches braces the
        way the parser does: an unmatched '}' closes nothing.
        """
        stack: list[tuple[Token, str]] = []
        words: list[str] = []
        after_nl = True
        for t in self._lex_all():
            if t.type == "LBRACE":
                stack.append((t, " ".join(words[:3])))
                words = []
                after_nl = True
            elif t.type == "RBRACE":
                if stack:
                    stack.pop()
                words = []
                after_nl = True
            elif t.type == "_NL":
                after_nl = True
            else:
                if after_nl:
                    words = []
                    after_nl = False
                words.append(t.value)
        return stack

    def _lex_all(self) -> list[Token]:
        """Every token of the file; characters that cannot start a token are
        blanked out (positions stay right: they are only used for braces)."""
        text = self.text
        for _ in range(10000):
            try:
                return list(_lark().lex(text, dont_ignore=False))
            except UnexpectedCharacters as exc:
                p = exc.pos_in_stream
                if text.startswith("/*", p):
                    text = text[:p]
                else:
                    end = text.find("\n", p)
                    end = len(text) if end < 0 else end
                    text = text[:p] + " " * (end - p) + text[end:]
        return []

    @staticmethod
    def _describe_token(tok: Token) -> str:
        if tok.type == "WORD":
            return f"word '{show(tok.value)}'"
        if tok.type == "QUOTED":
            return "quoted string"
        if tok.type == "VARIABLE":
            return f"variable '{tok.value}'"
        return {"_NL": "newline", "$END": "end of file"}.get(tok.type, tok.type)

    @staticmethod
    def _describe(expected: set[str]) -> str:
        names = sorted({_TOKEN_NAMES.get(t, t) for t in expected if not t.startswith("__")})
        return ", ".join(names) if names else "nothing more"
