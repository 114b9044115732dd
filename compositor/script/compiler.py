"""The compiler on the generic tree: imports, inheritance, ``abstract``, variables.

OGRE's ScriptCompiler does, for each script, in this order:

1. build the abstract tree: an object's header is split into class, name and
   values (a compositor ``pass`` has no name: its first value is its type);
   ``set $var value`` lines become variables of the enclosing object (or of
   the script when at the top level); ``import`` lines are collected;
2. imports: ``import NAME from FILE`` / ``import * from FILE`` compile FILE
   (a script of the same resource group, found by its flat name; imports of
   imports are followed, cycles are reported) and make its objects available
   as *bases*; imported objects are not themselves created by the importer;
3. inheritance: ``CLASS NAME : BASE [BASE...]`` overlays each base, in order,
   found among the script's top-level objects (any class) or the imported
   ones. The base's properties come first, so the object's own override
   them; child objects are matched with the base's by class and name (a
   ``*`` in a name is a wildcard), unnamed ones by their position among the
   base's unnamed children; unmatched base children are copied in;
4. variables: every ``$var`` in a non-abstract object is replaced by the
   words of its value, looked up in the enclosing objects, then the script.

Unlike OGRE, bases are resolved depth-first (a base's own bases are applied
before it is copied), so the result does not depend on the order in which
objects appear; inheritance cycles are reported instead of being copied
round. Abstract objects are never translated.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import PurePosixPath, PureWindowsPath
from typing import Protocol

from lark import Token

from compositor.script.nodes import Node, Obj, Prop, Source, is_synthetic
from compositor.script.parser import unquote
from compositor.script.report import Reporter, did_you_mean, show

#: Depth of ``$a`` -> ``$b`` -> ... expansions before we call it a loop.
MAX_VARIABLE_DEPTH = 32
#: Objects nested deeper than this are refused (OGRE's scripts nest 5 deep;
#: the limit keeps every recursive step of the compiler far from Python's).
MAX_NESTING = 64
#: Words one use of a variable may expand to (``set $v1 "$v0 $v0"`` doubles
#: per level: 29 levels would be 2^29 words). OGRE's largest value is 16.
MAX_VARIABLE_WORDS = 10_000
#: Words all variables of one script may expand to together.
MAX_SCRIPT_VARIABLE_WORDS = 500_000
#: Bases resolved within bases (``M3 : M2``, ``M2 : M1``, ...) before a chain
#: is refused: each level is a frame of the resolver, and OGRE's deepest
#: chain is 3.
MAX_INHERITANCE_DEPTH = 200
#: Nodes (objects and properties) a top-level object may grow to through
#: inheritance (``material Mi : M(i-1) M(i-1)`` doubles per level). OGRE's
#: largest sample material has a few hundred.
MAX_OBJECT_NODES = 50_000


@dataclass
class ImportStmt:
    target: Token          # "*" or an object name
    source: Token          # the file, a flat resource name
    prop: Prop


@dataclass
class Script:
    """One file after tree building: top-level nodes, imports, variables."""

    src: Source
    nodes: list[Node]
    imports: list[ImportStmt] = field(default_factory=list)
    env: dict[str, tuple[str, Token]] = field(default_factory=dict)
    #: Objects its imports make available as bases, in lookup order.
    import_table: list[Obj] = field(default_factory=list)
    #: Imports that failed: target name ("*" for all) -> file.
    failed_imports: dict[str, str] = field(default_factory=dict)


class ImportResolver(Protocol):
    """Finds, compiles (steps 1-3) and returns the script an import names."""

    def __call__(self, stmt: ImportStmt, chain: tuple[str, ...], rep: Reporter) -> Script | None:
        ...


# --------------------------------------------------------------------------
# 1. building the abstract tree
# --------------------------------------------------------------------------

#: Classes whose second header word is not a name when inside an ancestor of
#: the given class (OGRE's name exclusions).
_NAMELESS_INSIDE = {"pass": "compositor", "texture_source": "texture_unit",
                    "emitter": "particle_system", "affector": "particle_system"}


def build(src: Source, nodes: list[Node], rep: Reporter) -> Script:
    """Interpret headers, ``set`` and ``import`` (step 1)."""
    script = Script(src, [])
    for node in nodes:
        if isinstance(node, Prop):
            key = node.key.value
            if key == "import":
                stmt = _import_stmt(node, rep)
                if stmt is not None:
                    script.imports.append(stmt)
                continue
            if key == "set":
                _set_variable(node, script.env, rep)
                continue
            script.nodes.append(node)
        elif _interpret(node, None, (), rep):
            script.nodes.append(node)
    return script


def _interpret(obj: Obj, parent: Obj | None, ancestors: tuple[str, ...], rep: Reporter) -> bool:
    """Fill in class, name, values and variables; False if the object is
    only a leftover of syntax error recovery (already reported)."""
    head = obj.head
    if is_synthetic(head[0]) or (is_synthetic(obj.lbrace) and is_synthetic(obj.rbrace)):
        return False
    obj.parent = parent
    i = 0
    if head[0].value == "abstract":
        obj.abstract = True
        i = 1
        if len(head) < 2:
            rep.error(obj.src.loc_of(head[0]), "expected an object class after 'abstract'")
            return False
    cls_tok = head[i]
    if cls_tok.type != "WORD":
        rep.error(obj.src.loc_of(cls_tok), "expected an object class, got a "
                  + ("quoted string" if cls_tok.type == "QUOTED" else "variable"))
        return False
    obj.cls_tok = cls_tok
    obj.cls = cls_tok.value
    i += 1
    excluded = _NAMELESS_INSIDE.get(obj.cls)
    if i < len(head) and head[i].type != "VARIABLE" and not (excluded and excluded in ancestors):
        obj.name_tok = head[i]
        obj.name = head[i].value
        i += 1
    obj.values = head[i:]
    inner = ancestors + (obj.cls,)
    kids: list[Node] = []
    if len(inner) >= MAX_NESTING and any(isinstance(c, Obj) for c in obj.children):
        first = next(c for c in obj.children if isinstance(c, Obj))
        rep.error(first.loc(), f"objects are nested more than {MAX_NESTING} levels deep; "
                               f"the objects inside {obj.title()} are ignored")
        obj.children = [c for c in obj.children if isinstance(c, Prop)]
    for c in obj.children:
        if isinstance(c, Prop):
            key = c.key.value
            if key == "set":
                _set_variable(c, obj.variables, rep)
                continue
            if key == "import":
                rep.error(c.loc(), "'import' is only allowed at the top level of a script")
                continue
            kids.append(c)
        elif _interpret(c, obj, inner, rep):
            kids.append(c)
    obj.children = kids
    return True


def _import_stmt(prop: Prop, rep: Reporter) -> ImportStmt | None:
    v = prop.values
    if len(v) != 3 or v[1].value != "from" or v[0].type == "VARIABLE" or v[2].type == "VARIABLE":
        rep.error(prop.loc(), f"'import' expects 'import NAME from FILE' or "
                              f"'import * from FILE', got {len(v)} word(s)"
                  if len(v) != 3 else "'import' expects 'import NAME from FILE' or "
                                      "'import * from FILE'")
        return None
    return ImportStmt(v[0], v[2], prop)


def _set_variable(prop: Prop, env: dict[str, tuple[str, Token]], rep: Reporter) -> None:
    v = prop.values
    if len(v) != 2 or v[0].type != "VARIABLE" or v[1].type == "VARIABLE":
        if not v or v[0].type != "VARIABLE":
            rep.error(prop.loc(v[0] if v else None),
                      "'set' expects a variable name: 'set $name value'")
        elif len(v) != 2:
            rep.error(prop.loc(), f"'set' expects a variable and one value, got {len(v) - 1} "
                                  f"values", ('quote a value made of several words: '
                                              'set $colour "1 0 0 1"',))
        else:
            rep.error(prop.loc(v[1]), "'set' expects a word or a quoted string as the value, "
                                      "not a variable")
        return
    if v[0].value == "$":
        rep.error(prop.loc(v[0]), "expected a variable name after '$'")
        return
    env[v[0].value] = (v[1].value, v[0])


# --------------------------------------------------------------------------
# 2. imports
# --------------------------------------------------------------------------

def import_path_problem(source: str) -> str | None:
    """Why an import source is not a resource name of the group, or None.

    Scripts name resources of their own group by flat name; a path that
    climbs out (``..``) or is absolute could reach any file, so it is refused.
    """
    if not source:
        return "an empty file name"
    p = source.replace("\\", "/")
    if p.startswith("/") or PureWindowsPath(source).drive or ".." in PurePosixPath(p).parts:
        return "a path outside the group"
    return None


def process_imports(script: Script, resolve: ImportResolver, chain: tuple[str, ...],
                    rep: Reporter) -> None:
    """Fill ``script.import_table`` (step 2)."""
    seen: dict[str, Script | None] = {}
    for stmt in script.imports:
        key = PurePosixPath(stmt.source.value.replace("\\", "/")).name
        if key in seen:
            imported = seen[key]
        else:
            imported = resolve(stmt, chain, rep)
            seen[key] = imported
        if imported is None:
            script.failed_imports.setdefault(stmt.target.value, stmt.source.value)
            continue
        tops = [n for n in imported.nodes if isinstance(n, Obj)]
        if stmt.target.value == "*":
            script.import_table.extend(tops)
            continue
        found = None
        for o in tops:                # OGRE's locateTarget: the last of that name
            if o.name == stmt.target.value:
                found = o
        if found is None:
            rep.error(stmt.prop.loc(stmt.target),
                      f"'{stmt.target.value}' is not defined in '{imported.src.name}'"
                      + _names_hint(stmt.target.value, [o.name for o in tops]))
        else:
            script.import_table.append(found)


def _names_hint(name: str, names: list[str]) -> str:
    return did_you_mean(name, [n for n in names if n])


# --------------------------------------------------------------------------
# 3. inheritance
# --------------------------------------------------------------------------

class _Inheritance:
    def __init__(self, script: Script, rep: Reporter) -> None:
        self.rep = rep
        self.top: dict[str, Obj] = {}
        for n in script.nodes:            # the last object of a name wins, as in OGRE
            if isinstance(n, Obj) and n.name:
                self.top[n.name] = n
        self.imported: dict[str, Obj] = {}
        for o in script.import_table:
            if o.name and o.name not in self.imported:
                self.imported[o.name] = o
        self.stack: list[Obj] = []
        self.failed = script.failed_imports
        #: Top-level objects emptied because inheritance made them too large.
        self.oversized: set[int] = set()

    def resolve(self, obj: Obj) -> None:
        if obj.resolved:
            return
        self.stack.append(obj)
        skipped: list[Obj] = []
        try:
            for btok in obj.base_toks:
                if is_synthetic(btok):
                    continue
                base = self.top.get(btok.value) or self.imported.get(btok.value)
                if base is None:
                    source = self.failed.get(btok.value) or self.failed.get("*")
                    if source is not None:
                        self.rep.error(obj.loc(btok), f"base object '{btok.value}' of "
                                       f"{obj.title()} is missing: its import from '{source}' "
                                       f"failed; {obj.title()} is built without it")
                        continue
                    self.rep.error(obj.loc(btok), f"base object '{btok.value}' of "
                                   f"{obj.title()} not found in this script or its imports"
                                   + _names_hint(btok.value, list(self.top) + list(self.imported)),
                                   ("a base must be defined in the same script or imported with "
                                    f"'import {btok.value} from FILE'",))
                    continue
                if base in self.stack:
                    cycle = [o.name or o.cls for o in self.stack[self.stack.index(base):]]
                    self.rep.error(obj.loc(btok), "inheritance cycle: "
                                   + " -> ".join(cycle + [base.name or base.cls]))
                    continue
                if not base.resolved:
                    if len(self.stack) >= MAX_INHERITANCE_DEPTH:
                        self.rep.error(obj.loc(btok), f"inheritance nests more than "
                                       f"{MAX_INHERITANCE_DEPTH} levels deep at base object "
                                       f"'{btok.value}' of {obj.title()}; it is built "
                                       f"without it")
                        continue
                    self.resolve(base)
                if id(base) in self.oversized:
                    if base not in skipped:       # once, however often it is listed
                        skipped.append(base)
                        self.rep.error(obj.loc(btok), f"base object '{btok.value}' of "
                                       f"{obj.title()} was not built (inheritance made it too "
                                       f"large); {obj.title()} is built without it")
                    continue
                overlay(base, obj, self.rep)
            for child in obj.objects():
                self.resolve(child)
            if obj.overrides:
                obj.children[:0] = obj.overrides
                obj.overrides = []
            obj.resolved = True
            if obj.parent is None:
                self._check_size(obj)
        finally:
            self.stack.pop()

    def _check_size(self, obj: Obj) -> None:
        # Bases are checked before they are copied, so an object here is at
        # most (number of bases + 1) times the limit: counting stays bounded.
        size = _count_nodes(obj, MAX_OBJECT_NODES + 1)
        if size > MAX_OBJECT_NODES:
            self.rep.error(obj.loc(obj.name_tok), f"{obj.title()} grows to more than "
                           f"{MAX_OBJECT_NODES:,} objects and properties through inheritance; "
                           f"it is not built",
                           ("a base listed twice, directly or through other bases, is copied "
                            "twice: each level of such a diamond doubles the object",))
            obj.children = []
            self.oversized.add(id(obj))


def _count_nodes(obj: Obj, stop: int) -> int:
    """Objects and properties under ``obj``, counting no further than ``stop``."""
    total = 0
    todo = [obj]
    while todo and total < stop:
        o = todo.pop()
        for c in o.children:
            total += 1
            if isinstance(c, Obj):
                todo.append(c)
    return total


def process_objects(script: Script, rep: Reporter) -> None:
    """Apply every object's bases (step 3)."""
    inh = _Inheritance(script, rep)
    for n in script.nodes:
        if isinstance(n, Obj):
            inh.resolve(n)


def wildcard_match(pattern: str, name: str) -> bool:
    """Whether ``name`` matches ``pattern``, in which ``*`` is any run of
    characters (OGRE's wildcard object names).

    The classic greedy matcher that remembers only the last ``*``: at worst
    len(pattern) x len(name) steps. A regular expression of ``.*`` per star
    backtracks exponentially (``technique *********************x`` against a
    long name ran for minutes).
    """
    p = n = 0
    star = -1
    mark = 0
    while n < len(name):
        if p < len(pattern) and pattern[p] != "*" and pattern[p] == name[n]:
            p += 1
            n += 1
        elif p < len(pattern) and pattern[p] == "*":
            star, mark = p, n
            p += 1
        elif star >= 0:
            p = star + 1
            mark += 1
            n = mark
        else:
            return False
    while p < len(pattern) and pattern[p] == "*":
        p += 1
    return p == len(pattern)


def overlay(src: Obj, dest: Obj, rep: Reporter) -> None:
    """Copy base ``src`` into ``dest`` the way OGRE's overlayObject does."""
    for k, v in src.variables.items():
        if dest.get_variable(k) is None:
            dest.variables[k] = v
    pairs: list[list] = []                  # [base child, matched dest child | None]
    for c in src.children:
        if isinstance(c, Obj):
            pairs.append([c, None])
        else:
            dest.overrides.append(c)
    if not pairs:
        return
    indices: dict[int, int] = {}
    overridden: dict[int, bool] = {}
    max_index = 0
    kids = dest.children
    i = 0
    # name matching (a dest name with '*' matches several base children)
    while i < len(kids):
        node = kids[i]
        if not isinstance(node, Obj):
            i += 1
            continue
        indices[id(node)] = max_index
        overridden[id(node)] = False
        wild = "*" in node.name
        for j, pair in enumerate(pairs):
            base = pair[0]
            wmatch = wild and (wildcard_match(node.name, base.name)
                               or (node.name == "*" and not base.name))
            if base.cls == node.cls and node.name and (base.name == node.name or wmatch):
                if pair[1] is None:
                    current = node
                    if wmatch:
                        current = node.clone(dest)
                        current.name = base.name
                        kids.insert(i, current)
                        i += 1
                    pair[1] = current
                    max_index = max(j, max_index)
                    indices[id(current)] = max_index
                    overridden[id(current)] = True
                else:
                    rep.error(node.loc(node.name_tok),
                              f"{node.title()} overrides the same base {base.cls} twice")
                if not wmatch:
                    break
        if wild:
            del kids[i]       # replaced by one copy per base child it matched
        else:
            i += 1
    # index matching for the rest: unnamed base children, in order
    for node in kids:
        if isinstance(node, Obj) and not overridden.get(id(node), False):
            for j in range(indices.get(id(node), 0), len(pairs)):
                base, target = pairs[j]
                if not base.name and base.cls == node.cls and target is None:
                    pairs[j][1] = node
                    break
    # overlay the matched, insert copies of the unmatched
    insert_at = 0
    for base, target in pairs:
        if target is not None:
            overlay(base, target, rep)
            insert_at = _index_of(kids, target) + 1
        else:
            copy = base.clone(dest)
            copy.inherited = True
            kids.insert(insert_at, copy)
            insert_at += 1


def _index_of(items: list, obj: object) -> int:
    for k, x in enumerate(items):
        if x is obj:
            return k
    return len(items) - 1


# --------------------------------------------------------------------------
# 4. variables
# --------------------------------------------------------------------------

_VALUE_WORD = re.compile(r'"(?:[^"\\]|\\+[^"\\]|\\+")*"|[^\s]+')


class _TooManyWords(Exception):
    pass


class _Variables:
    def __init__(self, env: dict[str, tuple[str, Token]], rep: Reporter) -> None:
        self.env = env
        self.rep = rep
        #: Words the script's variables may still expand to.
        self.script_budget = MAX_SCRIPT_VARIABLE_WORDS
        self.exhausted = False
        self._budget = 0

    def expand_object(self, obj: Obj) -> None:
        if obj.abstract:
            return
        if any(t.type == "VARIABLE" for t in obj.values):
            obj.values = self.expand(obj.values, obj, obj.src)
        kids = obj.children
        for k, c in enumerate(kids):
            if isinstance(c, Obj):
                self.expand_object(c)
            else:
                for t in c.values:
                    if t.type == "VARIABLE":
                        kids[k] = Prop(c.key, self.expand(c.values, obj, c.src), c.src)
                        break

    def expand(self, values: list[Token], scope: Obj, src: Source) -> list[Token]:
        """``values`` with every variable replaced by its words; a use that
        would expand past the limits is reported at the variable and left out."""
        out: list[Token] = []
        for t in values:
            if t.type != "VARIABLE":
                out.append(t)
                continue
            if self.exhausted:
                continue
            self._budget = min(MAX_VARIABLE_WORDS, self.script_budget)
            try:
                words = self._expand([t], scope, src, 0, ())
            except _TooManyWords:
                if self._budget_is_script():
                    self.exhausted = True
                    self.rep.error(src.loc_of(t), f"the variables of this script expand to "
                                   f"more than {MAX_SCRIPT_VARIABLE_WORDS:,} words; this and "
                                   f"later uses of variables are left out")
                else:
                    self.rep.error(src.loc_of(t), f"variable '{show(t.value)}' expands to more than "
                                   f"{MAX_VARIABLE_WORDS:,} words; it is left out",
                                   ("a value that names a variable twice doubles at each "
                                    "level",))
                continue
            self.script_budget -= len(words)
            out.extend(words)
        return out

    def _budget_is_script(self) -> bool:
        return self.script_budget < MAX_VARIABLE_WORDS

    def _expand(self, values: list[Token], scope: Obj, src: Source, depth: int,
                seen: tuple[str, ...]) -> list[Token]:
        out: list[Token] = []
        for t in values:
            if t.type != "VARIABLE":
                self._budget -= 1
                if self._budget < 0:
                    raise _TooManyWords
                out.append(t)
                continue
            name = t.value
            if name == "$":
                self.rep.error(src.loc_of(t), "expected a variable name after '$'")
                continue
            found = scope.get_variable(name) if scope is not None else None
            if found is None:
                found = self.env.get(name)
            if found is None:
                self.rep.error(src.loc_of(t), f"undefined variable '{show(name)}'",
                               (f"define it with 'set {show(name)} VALUE' in this object, an "
                                "enclosing one, a base, or at the top of the script",))
                continue
            if name in seen or depth >= MAX_VARIABLE_DEPTH:
                self.rep.error(src.loc_of(t), "variable expansion loops: "
                               + " -> ".join(seen + (name,)))
                continue
            words = [Token.new_borrow_pos("VARIABLE" if w.startswith("$") else
                                          ("QUOTED" if w.startswith('"') else "WORD"),
                                          _unquote_value(w), t)
                     for w in _VALUE_WORD.findall(found[0])]
            words = self._expand(words, scope, src, depth + 1, seen + (name,))
            out.extend(words)
        return out


def _unquote_value(word: str) -> str:
    if len(word) >= 2 and word[0] == '"' and word[-1] == '"':
        return unquote(word)
    return word


def process_variables(script: Script, rep: Reporter) -> None:
    """Expand every variable of the script's non-abstract objects (step 4)."""
    vs = _Variables(script.env, rep)
    for n in script.nodes:
        if isinstance(n, Obj):
            vs.expand_object(n)


def compile_script(script: Script, resolve: ImportResolver, rep: Reporter,
                   chain: tuple[str, ...] = ()) -> list[Node]:
    """Steps 2-4; returns the top-level nodes left to translate (abstract
    objects dropped)."""
    if script.imports:
        process_imports(script, resolve, chain + (script.src.name,), rep)
    process_objects(script, rep)
    process_variables(script, rep)
    return [n for n in script.nodes if not (isinstance(n, Obj) and n.abstract)]

