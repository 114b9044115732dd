"""GLSL programs with OGRE's conventions: sources by name, defines, errors.

- Sources are found by ``source`` file name in the program's resource group;
  ``#include "file"`` (or ``<file>``) lines are replaced by that file, found
  the same way, as OGRE's GLSL preprocessing does.
- ``preprocessor_defines`` of the program and the executor's own defines
  (``COMPOSITOR_MRT_MASK`` for specialised G-buffer programs, see
  :mod:`compositor.gl.executor`) are inserted as ``#define`` lines right
  after the ``#version`` line (at the top when there is none), so a shader
  that tests them can skip work and one that does not still compiles.
- ``#pragma compositor specialize NAME`` lines (:mod:`compositor.gl.specialize`)
  are found here (:attr:`StageSource.pragmas`); a variant of the text with a
  uniform's value compiled in is :meth:`StageSource.specialised`.
- Any ``#version`` the driver accepts works; Mesa compiles ``#version 120``
  sources (``attribute``/``varying``/``gl_FragColor``) in its core context.
- Vertex attributes are bound by OGRE's names, by moderngl when a vertex
  array is made: ``vertex``, ``normal``, ``tangent``, ``colour``,
  ``uv0``..``uv7``.
- A compile or link error is a :class:`~compositor.errors.ShaderError` naming
  the program, the GLSL file and line (mapped back through includes and
  inserted defines) and the material that uses it.

Compiled programs are cached by their final source text and shared by every
pass and graph that uses the same text, with reference counts so released
graphs give them back.
"""
from __future__ import annotations

import re
import time
from dataclasses import dataclass, field

import moderngl

from compositor.errors import ShaderError, SourceLoc
from compositor.frontend.catalog import Catalog
from compositor.frontend.payloads import ResolvedProgram
# the include rule is the front end's too (it records the files a program reads)
from compositor.frontend.sources import MAX_EXPANDED_BYTES, expand  # noqa: F401
from compositor.gl.specialize import Pragma, find_pragmas
from compositor.gl.tracker import ObjectTracker

_VERSION = re.compile(r"^\s*#\s*version\b")
_STAGE_ARG = {"vertex": "vertex_shader", "fragment": "fragment_shader",
              "geometry": "geometry_shader", "tessellation_hull": "tess_control_shader",
              "tessellation_domain": "tess_evaluation_shader", "compute": "compute_shader"}
_SECTION = {v: k for k, v in _STAGE_ARG.items()}
# Mesa "0:12(5): error: ...", AMD/Intel "ERROR: 0:12: ...", NVIDIA "0(12) : error ..."
_ERROR_LINE = (re.compile(r"^\s*\d+:(\d+)\(\d+\):\s*(?:error|warning)?:?\s*(.*)$"),
               re.compile(r"^\s*ERROR:\s*\d+:(\d+):\s*(.*)$"),
               re.compile(r"^\s*\d+\((\d+)\)\s*:\s*(?:error|warning)?\s*\w*:?\s*(.*)$"))


@dataclass
class StageSource:
    """The final text of one stage and where each of its lines came from."""

    stage: str
    text: str
    origin: list[tuple[str, int]]       # line i (0-based) -> (file, line)
    program: str                        # script name of the program
    file: str                           # its main source file (display path)
    #: Names declared with ``uniform`` in the text (active or not).
    declared_uniforms: frozenset[str] = frozenset()
    #: name -> GLSL type of each declared uniform (``float[4]`` for arrays).
    uniform_types: dict[str, str] = field(default_factory=dict)
    #: The names its ``#pragma compositor specialize`` lines give.
    pragmas: list[Pragma] = field(default_factory=list)
    #: The expanded lines without the inserted defines, and the defines: what
    #: :meth:`specialised` assembles again with more defines.
    lines: list = field(default_factory=list, repr=False)
    defines: dict[str, str] = field(default_factory=dict)

    def specialised(self, extra: dict[str, str]) -> "StageSource":
        """This stage's text with ``extra`` defines inserted beside its own."""
        if not extra:
            return self
        return _assemble(self.stage, self.program, self.file, self.lines,
                         {**self.defines, **extra}, self.pragmas)

    def where(self, line: int) -> tuple[str, int]:
        if 1 <= line <= len(self.origin):
            return self.origin[line - 1]
        return self.file, line


_UNIFORM_DECL = re.compile(r"\buniform\s+(?:(?:lowp|mediump|highp|layout\s*\([^)]*\))\s+)*"
                           r"(\w+)\s+([^;]+);")


def _declared_uniforms(text: str) -> dict[str, str]:
    names: dict[str, str] = {}
    for m in _UNIFORM_DECL.finditer(text):
        for part in m.group(2).split(","):
            decl = part.split("=")[0].strip()
            name = decl.split("[")[0].strip()
            if name:
                names.setdefault(name, m.group(1) + ("[]" if "[" in decl else ""))
    return names


def load_source(catalog: Catalog, rp: ResolvedProgram,
                defines: dict[str, str] | None = None) -> StageSource:
    """The text of ``rp``'s source with includes expanded and defines inserted."""
    rf, lines, _ = expand(catalog, rp)
    all_defines = dict(rp.defn.defines)
    all_defines.update(defines or {})
    return _assemble(rp.stage, rp.defn.name, rf.display, lines, all_defines,
                     find_pragmas(lines, rp.defn.name))


def _assemble(stage: str, program: str, file: str, source: list, all_defines: dict[str, str],
              pragmas: list[Pragma]) -> StageSource:
    lines = list(source)
    define_lines = [(f"#define {k} {v}".rstrip(), "<defines>", 0)
                    for k, v in sorted(all_defines.items())]
    at = 0
    for i, (text, _, _) in enumerate(lines):
        if _VERSION.match(text):
            at = i + 1
            break
        if text.strip() and not text.strip().startswith("//"):
            break
    lines[at:at] = define_lines
    text = "\n".join(t for t, _, _ in lines) + "\n"
    types = _declared_uniforms(text)
    return StageSource(stage, text, [(f, n) for _, f, n in lines], program, file,
                       frozenset(types), types, pragmas, source, all_defines)


@dataclass(eq=False)
class CachedProgram:
    key: tuple
    #: A moderngl Program, or a ComputeShader for a compute program.
    program: moderngl.Program | moderngl.ComputeShader
    stages: dict[str, StageSource]
    refs: int = 0
    #: Active uniforms: name -> moderngl Uniform.
    uniforms: dict[str, object] = field(default_factory=dict)
    attributes: set[str] = field(default_factory=set)
    #: The constants token of the pass whose uniforms the program holds now
    #: (see PreparedPass.token): equal constants are not written again.
    owner: object = None
    tokens: dict = field(default_factory=dict)
    #: The pass and frame whose per-frame auto constants the program holds
    #: (consecutive meshes drawn with one material pass write them once).
    auto_pass: object = None
    auto_frame: int = -1
    #: The key of the program's unspecialised text when it is a variant of it
    #: (values compiled in: :mod:`compositor.gl.specialize`), else None.
    family: tuple | None = None

    def declares(self, name: str) -> bool:
        return any(name in s.declared_uniforms for s in self.stages.values())


class ProgramCache:
    """Compiled programs by source text, reference counted. Programs no graph
    uses are kept (the ``keep_idle`` most recently released) so that compiling
    the same chain again, or another chain sharing its programs, compiles
    nothing. Of the variants of one program (its specialisation constants'
    values, :mod:`compositor.gl.specialize`) at most ``keep_variants`` are
    kept idle: dragging a slider through its values must not push every
    other chain's programs out of the cache."""

    def __init__(self, ctx: moderngl.Context, tracker: ObjectTracker,
                 keep_idle: int = 64, keep_variants: int = 16) -> None:
        self.ctx = ctx
        self.tracker = tracker
        self.keep_idle = keep_idle
        self.keep_variants = keep_variants
        self._cache: dict[tuple, CachedProgram] = {}
        self._idle: dict[tuple, None] = {}       # insertion order = release order
        self.compiled = 0
        #: Seconds spent compiling and linking, in all (what a variant costs).
        self.compile_s = 0.0

    def get(self, stages: dict[str, StageSource], material: str = "",
            loc: SourceLoc | None = None, family: tuple | None = None) -> CachedProgram:
        """The program of ``stages``' texts, compiled on first use; ``family``
        is the key of the unspecialised program a variant belongs to."""
        key = text_key(stages)
        cp = self._cache.get(key)
        if cp is None:
            t0 = time.perf_counter()
            cp = self._compile(key, stages, material, loc)
            self.compile_s += time.perf_counter() - t0
            self.compiled += 1
            cp.family = family if family != key else None
            self._cache[key] = cp
        cp.refs += 1
        self._idle.pop(key, None)
        return cp

    def release(self, cp: CachedProgram) -> None:
        cp.refs -= 1
        if cp.refs <= 0 and self._cache.get(cp.key) is cp:
            self._idle[cp.key] = None
            if cp.family is not None:
                kin = [k for k in self._idle if self._cache[k].family == cp.family]
                for old in kin[:max(0, len(kin) - self.keep_variants)]:
                    self._evict(old)
            while len(self._idle) > self.keep_idle:
                self._evict(next(iter(self._idle)))

    def _evict(self, key: tuple) -> None:
        del self._idle[key]
        self.tracker.release(self._cache.pop(key).program)

    def clear(self) -> None:
        for cp in list(self._cache.values()):
            self.tracker.release(cp.program)
        self._cache.clear()
        self._idle.clear()

    def __len__(self) -> int:
        return len(self._cache)

    def _compile(self, key: tuple, stages: dict[str, StageSource], material: str,
                 loc: SourceLoc | None) -> CachedProgram:
        kwargs = {_STAGE_ARG[s]: src.text for s, src in stages.items()}
        try:
            if "compute" in stages:
                # A compute program is a program of its one stage (GL 4.3).
                if len(stages) != 1:
                    raise ShaderError("a compute program links with no other stage",
                                      program=stages["compute"].program, material=material,
                                      loc=loc)
                prog = self.ctx.compute_shader(stages["compute"].text)
            else:
                prog = self.ctx.program(**kwargs)
        except moderngl.Error as exc:
            raise _shader_error(str(exc), stages, material, loc) from None
        self.tracker.add("program", prog)
        cp = CachedProgram(key, prog, dict(stages))
        for name in prog:
            member = prog[name]
            if isinstance(member, moderngl.Attribute):
                cp.attributes.add(name)
            elif isinstance(member, moderngl.Uniform):
                cp.uniforms[name] = member
        return cp


def text_key(stages: dict[str, StageSource]) -> tuple:
    """What the cache knows a program by: its stages' final texts."""
    return tuple(sorted((s, src.text) for s, src in stages.items()))


def _shader_error(log: str, stages: dict[str, StageSource], material: str,
                  loc: SourceLoc | None) -> ShaderError:
    """The first error of a GLSL log, mapped to the file and line it came from."""
    stage = None
    linking = log.startswith("GLSL Linker")
    for raw in log.splitlines():
        line = raw.strip()
        if line in _SECTION:
            stage = _SECTION[line]
            continue
        for pat in _ERROR_LINE:
            m = pat.match(line)
            if m and stage in stages:
                src = stages[stage]
                file, lineno = src.where(int(m.group(1)))
                more = sum(1 for x in log.splitlines() if "error" in x.lower()) - 1
                msg = m.group(2).strip() or line
                if more > 0:
                    msg += f" (and {more} more error{'s' if more > 1 else ''})"
                return ShaderError(f"{stage} shader: {msg}", program=src.program,
                                   source_file=file, source_line=lineno, material=material,
                                   loc=loc)
    # No line to point at (a link error, or a driver's unusual log format).
    body = " ".join(x.strip() for x in log.splitlines()[1:] if x.strip() and "===" not in x)
    first = next(iter(stages.values()))
    names = "+".join(sorted({s.program for s in stages.values()}))
    what = "link error" if linking else "compile error"
    return ShaderError(f"{what}: {body or log.strip()}", program=names,
                       source_file=first.file if not linking else "", material=material,
                       loc=loc)
