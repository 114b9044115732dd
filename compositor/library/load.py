"""Loading scripts: a resource group's (or a text's) definitions, cached.

The public entry points:

- :func:`load_group`: every script of a group, in OGRE's load order
  (``.program``, ``.material``, ``.compositor``, then our ``.chain``), into
  one :class:`~compositor.library.Library`; imports resolve inside the group
  only; every error is collected in ``Library.diagnostics`` and the rest is
  still built.
- :func:`load_config`: one library per group of a ``resources.cfg``.
- :func:`compile_text`: a script given as text (tests, tools); imports are
  looked up in ``group`` when one is given.

Each script is compiled on its own (text -> nodes -> compiled tree ->
definitions) and the result is cached on disk by content
(:mod:`compositor.library.cache`); :mod:`compositor.library.link` then checks
what needs the whole group.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import PurePosixPath

from compositor.defs.keywords import Ctx
from compositor.errors import ResourceNotFound, ScriptError, SourceLoc
from compositor.library import Library, link
from compositor.library.cache import Dependency, Entry, ScriptCache, entry_key
from compositor.library.translate import Definitions, translate
from compositor.resource_groups import DEFAULT_GROUP, ResourceConfig, ResourceFile, ResourceGroup
from compositor.script.compiler import (ImportStmt, Script, build, compile_script,
                                        import_path_problem, process_imports, process_objects)
from compositor.script.nodes import Source
from compositor.script.parser import parse
from compositor.script.report import Reporter


@dataclass
class FileResult:
    """One compiled script: what it defines, what went wrong, what it read."""

    name: str                       # flat resource name
    display: str                    # path for messages
    defs: Definitions
    diagnostics: list[ScriptError]
    deps: list[Dependency] = field(default_factory=list)

    # ScriptError does not pickle by itself (its constructor needs a
    # location); the cache stores its fields and rebuilds it.
    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state["diagnostics"] = [(d.message, d.loc, d.severity, d.notes) for d in self.diagnostics]
        return state

    def __setstate__(self, state: dict) -> None:
        state = dict(state)
        state["diagnostics"] = [ScriptError(m, loc, sev, notes)
                                for m, loc, sev, notes in state["diagnostics"]]
        self.__dict__.update(state)


#: Byte order marks of encodings other than UTF-8, longest first.
_BOMS = ((b"\xff\xfe\x00\x00", "UTF-32 (little-endian)"),
         (b"\x00\x00\xfe\xff", "UTF-32 (big-endian)"),
         (b"\xff\xfe", "UTF-16 (little-endian)"), (b"\xfe\xff", "UTF-16 (big-endian)"),
         (b"\x2b\x2f\x76", "UTF-7"), (b"\xdd\x73\x66\x73", "UTF-EBCDIC"),
         (b"\x84\x31\x95\x33", "GB18030"), (b"\xf7\x64\x4c", "UTF-1"),
         (b"\x0e\xfe\xff", "SCSU"), (b"\xfb\xee\x28", "BOCU-1"))


def _foreign_encoding(data: bytes) -> str | None:
    """The encoding of a file that is not UTF-8 or Latin-1 text, or None."""
    for bom, name in _BOMS:
        if data.startswith(bom):
            return name + ", with a byte order mark"
    head = data[:4096]
    if len(head) >= 4 and head.count(0) * 3 >= len(head):
        # ASCII text in UTF-16 is every other byte NUL; in UTF-32 three in four
        if head[1::2].count(0) * 4 >= len(head[1::2]) * 3:
            return "UTF-16 (little-endian), without a byte order mark"
        if head[0::2].count(0) * 4 >= len(head[0::2]) * 3:
            return "UTF-16 (big-endian), without a byte order mark"
        return "binary, not text"
    return None


def decode(data: bytes, display: str, rep: Reporter) -> str:
    """Script bytes as text. UTF-8 (a BOM is skipped); anything else is read
    as Latin-1, as OGRE reads bytes, with a warning at the first bad byte.
    A file in another Unicode encoding (UTF-16, ...) or a binary file is one
    error and no text: read as Latin-1 it would give dozens of errors."""
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    foreign = _foreign_encoding(data)
    if foreign is not None:
        what = "binary, not a text script" if foreign.startswith("binary") else \
            f"{foreign}; scripts are read as UTF-8 (convert it, e.g. iconv -t UTF-8)"
        rep.error(SourceLoc(display, 1, 1), f"this file is {what}")
        return ""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        before = data[:exc.start]
        line = before.count(b"\n") + 1
        col = exc.start - (before.rfind(b"\n") + 1) + 1
        text = data.decode("latin-1")
        line_text = text.split("\n")[line - 1] if line <= text.count("\n") + 1 else ""
        rep.warning(SourceLoc(display, line, col, line_text),
                    f"not valid UTF-8 (byte 0x{data[exc.start]:02x}); the file is read as "
                    f"Latin-1")
        return text


def _digest(data: bytes) -> str:
    return hashlib.sha1(data).hexdigest()


@dataclass
class _Imported:
    """An imported script compiled (steps 1-3) once per load, with what its
    compilation reported and the files it read in turn."""

    script: Script | None
    diagnostics: list[ScriptError]
    deps: list[Dependency]


@dataclass
class _Built:
    script: Script
    rep: Reporter


class ImportMemo:
    """What one load has compiled for imports, by flat name: each imported
    file is read, parsed and compiled once however many scripts import it
    (an import DAG of 48 files is 2^24 compilations otherwise)."""

    def __init__(self) -> None:
        self.compiled: dict[str, _Imported] = {}
        self.built: dict[str, _Built] = {}
        self.data: dict[str, tuple[ResourceFile, bytes | OSError]] = {}


class _GroupImports:
    """Resolves ``import`` statements against a resource group."""

    def __init__(self, group: ResourceGroup | None, deps: list[Dependency],
                 memo: ImportMemo | None = None) -> None:
        self.group = group
        self.deps = deps
        self.memo = memo if memo is not None else ImportMemo()

    def __call__(self, stmt: ImportStmt, chain: tuple[str, ...], rep: Reporter) -> Script | None:
        source = stmt.source.value
        loc = stmt.prop.loc(stmt.source)
        problem = import_path_problem(source)
        if problem is not None:
            rep.error(loc, f"cannot import from '{source}': scripts can only import resources "
                           f"of their group (by file name, without a path)")
            return None
        flat = PurePosixPath(source.replace("\\", "/")).name
        if flat in chain:
            rep.error(loc, "import cycle: " + " -> ".join(chain + (flat,)))
            return None
        if self.group is None:
            rep.error(loc, f"cannot import from '{source}': this script was compiled without a "
                           f"resource group to look in")
            return None
        try:
            rf = self.group.find(flat, loc, what="script")
        except ResourceNotFound as exc:
            self.deps.append(Dependency(flat, None, None))
            rep.error(loc, f"cannot import '{stmt.target.value}' from '{source}': {exc.message}",
                      ("objects that inherit from it are built without their base",))
            return None
        rf, data = self._read(flat, rf)
        if isinstance(data, OSError):
            rep.error(loc, f"cannot import from '{source}': cannot read {rf.display}: "
                           f"{data.strerror or data}")
            return None
        self.deps.append(Dependency(flat, rf.display, _digest(data)))
        done = self.memo.compiled.get(flat)
        if done is None:
            self._compile_in_order(flat, chain)
            done = self.memo.compiled[flat]
        rep.extend(done.diagnostics)
        self.deps.extend(done.deps)
        return done.script

    def _read(self, flat: str, rf: ResourceFile | None = None
              ) -> tuple[ResourceFile, bytes | OSError]:
        got = self.memo.data.get(flat)
        if got is None:
            rf = rf or self.group.find(flat)
            try:
                got = (rf, rf.read_bytes())
            except OSError as exc:
                got = (rf, exc)
            self.memo.data[flat] = got
        return got

    def _build(self, flat: str) -> _Built | None:
        """Steps 1 of an imported file (parse, headers), kept for its compile."""
        built = self.memo.built.get(flat)
        if built is None:
            if self.group is None or not self.group.exists(flat):
                return None
            rf, data = self._read(flat)
            if isinstance(data, OSError):
                return None
            rep = Reporter()
            text = decode(data, rf.display, rep)
            src = Source(rf.name, rf.display, text)
            parsed = parse(text, src)
            rep.extend(parsed.errors)
            built = _Built(build(src, parsed.nodes, rep), rep)
            self.memo.built[flat] = built
        return built

    def _compile_in_order(self, flat: str, chain: tuple[str, ...]) -> None:
        """Compile ``flat`` and every file it imports, imports first.

        The walk is iterative, so a chain of 1,000 imports needs no deeper
        recursion than one: when a file is compiled every file it imports is
        already in the memo (or is on the path, a cycle the compile reports).
        """
        first = self._build(flat)
        path = [flat]
        stack = [iter(_import_names(first))]
        while stack:
            nxt = next(stack[-1], None)
            if nxt is None:
                stack.pop()
                name = path.pop()
                if name not in self.memo.compiled:
                    self._compile_one(name, chain + tuple(path))
                continue
            if nxt in self.memo.compiled or nxt in path or nxt in chain:
                continue
            built = self._build(nxt)
            if built is None:
                continue
            path.append(nxt)
            stack.append(iter(_import_names(built)))

    def _compile_one(self, flat: str, chain: tuple[str, ...]) -> None:
        built = self._build(flat)
        if built is None:           # vanished or unreadable: its importer reports it
            self.memo.compiled[flat] = _Imported(None, [], [])
            return
        script, rep = built.script, built.rep
        deps: list[Dependency] = []
        if script.imports:
            process_imports(script, _GroupImports(self.group, deps, self.memo),
                            chain + (script.src.name,), rep)
        process_objects(script, rep)
        self.memo.compiled[flat] = _Imported(script, link.dedupe(rep.diagnostics),
                                             _dedupe_deps(deps))


def _import_names(built: _Built | None) -> list[str]:
    if built is None:
        return []
    return [PurePosixPath(stmt.source.value.replace("\\", "/")).name
            for stmt in built.script.imports if import_path_problem(stmt.source.value) is None]


def _dedupe_deps(deps: list[Dependency]) -> list[Dependency]:
    seen: set[str] = set()
    out = []
    for d in deps:
        if d.name not in seen:
            seen.add(d.name)
            out.append(d)
    return out


def compile_source(text: str, name: str, display: str, group_name: str,
                   group: ResourceGroup | None, rep: Reporter | None = None,
                   memo: ImportMemo | None = None) -> FileResult:
    """Compile one script's text (no cache); ``memo`` shares compiled imports
    between the scripts of one load."""
    rep = rep or Reporter()
    deps: list[Dependency] = []
    src = Source(name, display, text)
    parsed = parse(text, src)
    rep.extend(parsed.errors)
    script = build(src, parsed.nodes, rep)
    nodes = compile_script(script, _GroupImports(group, deps, memo), rep)
    defs = translate(nodes, Ctx(rep, group_name, name))
    return FileResult(name, display, defs, link.dedupe(rep.diagnostics), _dedupe_deps(deps))


def compile_file(rf: ResourceFile, group: ResourceGroup, data: bytes | None = None,
                 memo: ImportMemo | None = None) -> FileResult:
    """Compile one script file of ``group`` (no cache)."""
    rep = Reporter()
    try:
        data = rf.read_bytes() if data is None else data
    except OSError as exc:
        rep.error(SourceLoc(rf.display), f"cannot read script: {exc.strerror or exc}")
        return FileResult(rf.name, rf.display, Definitions(), rep.diagnostics)
    text = decode(data, rf.display, rep)
    return compile_source(text, rf.name, rf.display, group.name, group, rep, memo)


class _Loader:
    """One load of a group: the cache, and digests of files read so far."""

    def __init__(self, group: ResourceGroup, cache: bool) -> None:
        self.group = group
        self.cache = ScriptCache() if cache else None
        self.digests: dict[str, str] = {}
        self.memo = ImportMemo()

    def digest_of(self, rf: ResourceFile) -> str | None:
        d = self.digests.get(rf.display)
        if d is None:
            try:
                d = _digest(rf.read_bytes())
            except OSError:
                return None
            self.digests[rf.display] = d
        return d

    def deps_valid(self, deps: list[Dependency]) -> bool:
        for dep in deps:
            rf = self.group.index.get(dep.name)
            if dep.display is None:
                if rf is not None:
                    return False
                continue
            if rf is None or rf.display != dep.display or self.digest_of(rf) != dep.digest:
                return False
        return True

    def result(self, rf: ResourceFile) -> FileResult:
        try:
            data = rf.read_bytes()
        except OSError:
            return compile_file(rf, self.group, memo=self.memo)
        digest = _digest(data)
        self.digests[rf.display] = digest
        if self.cache is None or not self.cache.enabled:
            return compile_file(rf, self.group, data, self.memo)
        key = entry_key(digest, rf.display, self.group.name)
        entry = self.cache.load(key)
        if entry is not None and self.deps_valid(entry.deps):
            self.cache.hits += 1
            return entry.result
        self.cache.misses += 1
        result = compile_file(rf, self.group, data, self.memo)
        self.cache.store(key, Entry(result.deps, result))
        return result


def _assemble(group_name: str, results: list[FileResult],
              pre: list[ScriptError] = ()) -> tuple[Library, Reporter]:
    lib = Library(group=group_name)
    rep = Reporter()
    link.merge(lib, results, rep)
    diags: list[ScriptError] = list(pre)
    for r in results:
        diags.extend(r.diagnostics)
    lib.diagnostics = diags
    return lib, rep


def _finish(lib: Library, rep: Reporter, others: list[Library]) -> None:
    link.cross_reference(lib, rep, others)
    lib.diagnostics = link.sort_diagnostics(link.dedupe(lib.diagnostics + rep.diagnostics),
                                            lib.files)


def _load(group: ResourceGroup, cache: bool) -> tuple[Library, Reporter]:
    loader = _Loader(group, cache)
    files = group.script_files()        # builds the index (duplicate warnings)
    results = [loader.result(rf) for rf in files]
    return _assemble(group.name, results, group.diagnostics)


def load_group(group: ResourceGroup, *, cache: bool = True) -> Library:
    """Compile every script of ``group`` into a :class:`Library`."""
    lib, rep = _load(group, cache)
    _finish(lib, rep, [])
    return lib


def load_config(cfg: ResourceConfig, *, cache: bool = True) -> dict[str, Library]:
    """One :class:`Library` per group of ``cfg``, in the file's order.

    References a group cannot resolve are looked up in the other groups too,
    as OGRE falls back to any group for programs.
    """
    staged = {name: _load(g, cache) for name, g in cfg.groups.items()}
    libs = [lib for lib, _ in staged.values()]
    for lib, rep in staged.values():
        _finish(lib, rep, libs)
    return {name: lib for name, (lib, _) in staged.items()}


def compile_text(text: str, name: str = "<string>", *,
                 group: ResourceGroup | None = None) -> Library:
    """Compile a script given as text.

    ``name`` is what messages call it; imports are resolved in ``group`` if
    given. References (programs, samplers, compositors of a chain) are
    checked against what the text itself defines.
    """
    group_name = group.name if group is not None else DEFAULT_GROUP
    flat = PurePosixPath(name.replace("\\", "/")).name or name
    result = compile_source(text, flat, name, group_name, group)
    lib, rep = _assemble(group_name, [result])
    _finish(lib, rep, [])
    return lib
