"""Making a material pass drawable: program, uniforms, samplers, state.

Everything that can be looked up is looked up here, once, when a graph is
made ready: the program is compiled (or found in the cache), every
``param_named`` is packed into bytes for its uniform's location, every
``param_named_auto`` is resolved to either a constant (``viewport_size``,
``texture_size``, surface colours, the quad's identity matrices) or an
entry in the per-frame :class:`AutoTable`, and every texture unit gets a
sampler bound to its texture. At run time a draw only writes bytes and
binds objects.

Uniform names a script sets must be declared by the program's source; a
declared uniform the GLSL compiler optimised away is skipped silently (as
OGRE does), a name declared nowhere is an error at the parameter's line.

Specialisation constants (:mod:`compositor.gl.specialize`): the uniforms a
source's ``#pragma compositor specialize`` names and the pass's
``param_named`` sets are compiled in as defines; ``set_param`` of one to a
value compiled in nowhere yet swaps the pass's program for that variant
(compiled once, then the cache's), keeping its constants and overrides, and
tells the pass's draws (:attr:`PreparedPass.on_swap`: their vertex arrays
name the program). A uniform only code sets (``set_uniform``, compositor
logic) stays on the uniform path: a value a frame would be a compile a frame.

A sampler uniform takes a texture unit: ``param_named src float 0.5`` on a
``sampler2D``, or a unit GL cannot have (-1, 10^6), is an error at the line;
a unit in GL's range that the pass gives no texture (OGRE accepts it, and
the shader reads black) is a warning in :attr:`Preparer.warnings`.
"""
from __future__ import annotations

import weakref
from dataclasses import dataclass, field
from typing import Callable

import moderngl

from compositor.defs.model import ParamDef
from compositor.errors import GraphError, ShaderError, SourceLoc
from compositor.gl import autoparams
from compositor.gl.autoparams import FrameValues, ResolvedAuto
from compositor.gl.programs import (CachedProgram, ProgramCache, StageSource, load_source,
                                    text_key)
from compositor.gl.specialize import check as check_pragmas
from compositor.gl.specialize import declared_uniform, defines_for
from compositor.gl.rawgl import RawGL
from compositor.gl.renderstate import RenderState, state_for
from compositor.gl.textures import make_sampler
from compositor.gl.tracker import ObjectTracker
from compositor.gl.uniforms import PackError, is_sampler, pack, writer
from compositor.frontend.catalog import Catalog
from compositor.frontend.copies import find_copy
from compositor.frontend.payloads import ResolvedPass
from compositor.graph.model import GraphWarning


@dataclass
class UnitTexture:
    """What the executor binds to one texture unit."""

    texture: moderngl.Texture
    size: tuple[int, int]
    mipmapped: bool = False
    integer: bool = False


class AutoTable:
    """Per-frame auto constants, each distinct one computed once a frame."""

    def __init__(self) -> None:
        self._index: dict[tuple, int] = {}
        self.entries: list[tuple[ResolvedAuto, object]] = []
        self.values: list[bytes] = []

    def index(self, ra: ResolvedAuto, uniform) -> int:
        key = (ra.key, ra.derived, uniform.gl_type, uniform.array_length, uniform.dimension)
        i = self._index.get(key)
        if i is None:
            i = len(self.entries)
            self._index[key] = i
            self.entries.append((ra, uniform))
            self.values.append(b"")
        return i

    def compute(self, frame: FrameValues) -> list[bytes]:
        values = self.values
        for i, (ra, uniform) in enumerate(self.entries):
            values[i] = pack(uniform, autoparams.evaluate(ra, frame), truncate=True)
        return values


@dataclass(eq=False)
class Specialisation:
    """A pass's specialisation constants: the sources as written and which of
    their uniforms' values are compiled in now."""

    base: dict[str, StageSource]
    #: name -> GLSL type of each uniform a pragma names.
    types: dict[str, str]
    #: name -> the stages whose pragmas name it (only those get its defines).
    stages_of: dict[str, frozenset[str]]
    #: The names whose values the pass gives (``param_named``): set_param of
    #: one of these compiles a variant; the others stay uniforms.
    live: frozenset[str]
    #: name -> its defines in the program now (absent: the uniform path).
    values: dict[str, dict[str, str]]
    #: The key of the unspecialised program, which its variants share.
    family: tuple
    swap: Callable[["PreparedPass", dict[str, dict[str, str]]], None]

    def stages(self, values: dict[str, dict[str, str]]) -> dict[str, StageSource]:
        out = {}
        for stage, src in self.base.items():
            extra: dict[str, str] = {}
            for name, d in sorted(values.items()):
                if stage in self.stages_of[name]:
                    extra.update(d)
            out[stage] = src.specialised(extra)
        return out


def _no_write(data: bytes) -> None:
    """The writer of a uniform the program compiled now does not use."""


@dataclass(eq=False)
class PreparedPass:
    label: str
    material: str
    state: RenderState
    cp: CachedProgram
    #: [writer, bytes, uniform name] per constant uniform; bytes replaced by set_param.
    constants: list[list] = field(default_factory=list)
    autos: list[tuple[Callable[[bytes], None], int]] = field(default_factory=list)
    #: The uniform name of each entry of ``autos``.
    auto_names: list[str] = field(default_factory=list)
    samplers: list[tuple[int, moderngl.Sampler]] = field(default_factory=list)
    #: uniform name -> index in ``constants``, for the ``param_named`` ones.
    params: dict[str, int] = field(default_factory=dict)
    uniforms: dict[str, object] = field(default_factory=dict)
    #: Image-file textures this pass holds a reference on.
    images: list = field(default_factory=list)
    #: Its specialisation constants (None: its sources declare none).
    spec: Specialisation | None = None
    #: Called after set_param swapped ``cp`` for another variant: what holds
    #: the program (a draw's vertex array, a dispatch) takes the new one.
    on_swap: list[Callable[[], None]] = field(default_factory=list)
    loc: SourceLoc | None = None

    #: Identifies the constant bytes: passes sharing a program with the same
    #: constants share a token, so switching between them writes nothing.
    token: object = None

    def write_constants(self) -> None:
        for w, data, _ in self.constants:
            w(data)
        extra = _SET_BY_CODE.get(self.cp)
        if extra:
            # GL keeps a uniform's value in the shared program: one that code
            # set for another pass must not leak into this one
            for name, (w, zero) in extra.items():
                if name not in self.params:
                    w(zero)
        self.cp.owner = self.token

    def bind(self, values: list, frame_number: int) -> None:
        """Make this pass's uniforms and samplers current: its constants if another
        pass's are in the program, its auto constants once per frame."""
        cp = self.cp
        if cp.owner is not self.token:
            self.write_constants()
        if cp.auto_pass is not self or cp.auto_frame != frame_number:
            for w, i in self.autos:
                w(values[i])
            cp.auto_pass = self
            cp.auto_frame = frame_number
        for unit, s in self.samplers:
            s.use(unit)

    def retoken(self) -> None:
        key = tuple(c[1] for c in self.constants)
        self.token = self.cp.tokens.setdefault(key, key)

    def set_param(self, name: str, value) -> None:
        i = self.params[name]
        u = self.uniforms[name]
        try:
            data = pack(u, value)
        except (PackError, ValueError, TypeError) as exc:
            raise GraphError(f"set_param {self.material}:{name}: {exc}") from None
        sp = self.spec
        if sp is not None and name in sp.live:
            d = defines_for(name, sp.types[name], value)
            if d != sp.values.get(name, {}):
                values = {k: v for k, v in sp.values.items() if k != name}
                if d:
                    values[name] = d
                # a compile error raises here and leaves the pass as it was
                sp.swap(self, values)
        self.constants[i][1] = data
        self.retoken()
        self.cp.owner = None

    def set_uniform(self, name: str, value) -> None:
        """Any value uniform of the pass's programs, as OGRE's
        ``setNamedConstant``: a ``param_named`` one, or one the script never
        sets (then it joins ``params``: a compositor logic's offsets, say)."""
        if name in self.params:
            self.set_param(name, value)
            return
        u = self.cp.uniforms.get(name)
        if u is None or is_sampler(u):
            known = sorted(n for n, x in self.cp.uniforms.items() if not is_sampler(x))
            raise GraphError(f"material '{self.material}': its programs have no uniform "
                             f"'{name}' to set (they have: {', '.join(known) or 'none'})")
        try:
            data = pack(u, value)
        except (PackError, ValueError, TypeError) as exc:
            raise GraphError(f"set {self.material}:{name}: {exc}") from None
        self.uniforms[name] = u
        w = writer(u)
        _SET_BY_CODE.setdefault(self.cp, {})[name] = (w, bytes(len(data)))
        self.constants.append([w, data, name])
        self.params[name] = len(self.constants) - 1
        self.retoken()
        self.cp.owner = None


#: Program -> uniforms that code set on some pass of it (set_uniform), with a
#: writer and their zero bytes, which passes that do not set them write.
_SET_BY_CODE: "weakref.WeakKeyDictionary[CachedProgram, dict[str, tuple]]" = \
    weakref.WeakKeyDictionary()


class Preparer:
    def __init__(self, ctx: moderngl.Context, raw: RawGL, catalog: Catalog,
                 programs: ProgramCache, tracker: ObjectTracker, autos: AutoTable) -> None:
        self.ctx = ctx
        self.raw = raw
        self.catalog = catalog
        self.programs = programs
        self.tracker = tracker
        self.autos = autos
        #: Problems OGRE lets pass but that make a black image: said, not fatal.
        self.warnings: list[GraphWarning] = []
        self._max_units = int(ctx.info.get("GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS", 80))

    def prepare(self, rp: ResolvedPass, geometry: str, target: tuple[int, int], has_depth: bool,
                units: list[UnitTexture | None], defines: dict[str, str] | None = None
                ) -> PreparedPass:
        stages = {stage: load_source(self.catalog, prog, defines)
                  for stage, prog in rp.programs.items()}
        params = self._collect(rp)
        spec = self._specialisation(stages, params, rp)
        if spec is not None:
            stages = spec.stages(spec.values)
        cp = self.programs.get(stages, material=rp.material.name, loc=rp.defn.loc,
                               family=spec.family if spec is not None else None)
        pp = PreparedPass(rp.label, rp.material.name,
                          state_for(rp.defn, has_depth, geometry.endswith("/flip")), cp,
                          spec=spec, loc=rp.defn.loc)
        try:
            self._params(pp, rp, params, geometry, target, units)
            for unit, ut in enumerate(units):
                if ut is None:
                    continue
                tu = rp.units[unit].defn if unit < len(rp.units) else None
                s = make_sampler(self.ctx, self.raw, tu, ut.texture, ut.mipmapped, ut.integer)
                pp.samplers.append((unit, self.tracker.add("sampler", s)))
        except Exception:
            self.release(pp)
            raise
        pp.retoken()
        return pp

    def release(self, pp: PreparedPass) -> None:
        for _, s in pp.samplers:
            self.tracker.release(s)
        pp.samplers = []
        self.programs.release(pp.cp)

    # ------------------------------------------------------------------
    def _collect(self, rp: ResolvedPass) -> dict[str, tuple[ParamDef, str]]:
        """The pass's parameters by uniform name (shared ones expanded; the
        last stage's wins) with the program that sets each."""
        params: dict[str, tuple[ParamDef, str]] = {}
        for stage in ("vertex", "geometry", "tessellation_hull", "tessellation_domain",
                      "fragment", "compute"):
            prog = rp.programs.get(stage)
            if prog is None:
                continue
            for p in prog.params:
                for q in self._expand_shared(p):
                    if q.kind in ("indexed", "indexed_auto"):
                        raise GraphError(f"program '{prog.defn.name}': {q.kind.replace('_', '_')} "
                                         f"parameters are for assembly programs; GLSL "
                                         f"uniforms are set by name", q.loc)
                    params[q.name] = (q, prog.defn.name)
        return params

    def _specialisation(self, stages: dict[str, StageSource],
                        params: dict[str, tuple[ParamDef, str]],
                        rp: ResolvedPass) -> Specialisation | None:
        types: dict[str, str] = {}
        stages_of: dict[str, set[str]] = {}
        frag = stages.get("fragment")
        if frag is not None:
            _check_copy(frag, rp.material.name)
        for stage, src in stages.items():
            if not src.pragmas:
                continue
            for name, t in check_pragmas(src.pragmas, src.uniform_types, src.program,
                                         rp.material.name).items():
                types.setdefault(name, t)
                stages_of.setdefault(name, set()).add(stage)
        if not types:
            return None
        values = {}
        live = set()
        for name, t in types.items():
            p = params.get(name, (None,))[0]
            if p is not None and p.kind == "named":
                live.add(name)
                d = defines_for(name, t, p.values)
                if d:
                    values[name] = d
        return Specialisation(stages, types, {n: frozenset(s) for n, s in stages_of.items()},
                              frozenset(live), values, text_key(stages), self._swap)

    def _swap(self, pp: PreparedPass, values: dict[str, dict[str, str]]) -> None:
        """Give ``pp`` the variant of its program with ``values`` compiled in."""
        sp = pp.spec
        assert sp is not None
        cp = self.programs.get(sp.stages(values), material=pp.material, loc=pp.loc,
                               family=sp.family)
        old = pp.cp
        sp.values = values
        if cp is old:
            self.programs.release(cp)
            return
        for c in pp.constants:
            u = cp.uniforms.get(c[2])
            c[0] = writer(u) if u is not None else _no_write
            if u is not None and c[2] in pp.uniforms:
                pp.uniforms[c[2]] = u
        pp.autos = [(writer(cp.uniforms[n]) if n in cp.uniforms else _no_write, i)
                    for (_, i), n in zip(pp.autos, pp.auto_names)]
        for name, (_, zero) in _SET_BY_CODE.get(old, {}).items():
            u = cp.uniforms.get(name)
            if u is not None:
                _SET_BY_CODE.setdefault(cp, {})[name] = (writer(u), zero)
        pp.cp = cp
        pp.retoken()
        cp.owner = None
        cp.auto_pass = None
        self.programs.release(old)
        for fn in pp.on_swap:
            fn()

    def _params(self, pp: PreparedPass, rp: ResolvedPass, params: dict[str, tuple[ParamDef, str]],
                geometry: str, target: tuple[int, int], units: list[UnitTexture | None]) -> None:
        sizes = [u.size if u is not None else None for u in units]
        cp = pp.cp
        spec = pp.spec
        for name, (p, program) in params.items():
            u = cp.uniforms.get(name)
            if u is None and spec is not None and p.kind == "named" and cp.declares(name):
                # not used by this variant (its value compiled in, or a path
                # the defines leave out): its bytes are kept for one that uses it
                stand_in = declared_uniform(name, next(
                    s.uniform_types[name] for s in cp.stages.values() if name in s.uniform_types))
                if stand_in is not None:
                    pp.uniforms[name] = stand_in
                    pp.constants.append([_no_write, self._pack(stand_in, p.values, p.loc, name),
                                         name])
                    pp.params[name] = len(pp.constants) - 1
                    continue
            if u is None:
                if cp.declares(name):
                    continue          # declared, optimised away by the compiler
                raise GraphError(f"{'param_named_auto' if p.kind == 'named_auto' else 'param_named'}"
                                 f" '{name}': program '{program}' declares no uniform '{name}'"
                                 f" (material '{rp.material.name}')", p.loc)
            pp.uniforms[name] = u
            if p.kind == "named_auto":
                ra = autoparams.resolve(p.auto or "", tuple(p.extra), geometry, target, rp.defn,
                                        sizes, p.loc)
                if ra.constant is not None:
                    pp.constants.append([writer(u), self._pack(u, ra.constant, p.loc, name,
                                                               truncate=True), name])
                else:
                    pp.autos.append((writer(u), self.autos.index(ra, u)))
                    pp.auto_names.append(name)
            else:
                if is_sampler(u):
                    self._check_unit(p, u, program, rp, units)
                pp.constants.append([writer(u), self._pack(u, p.values, p.loc, name), name])
                if not is_sampler(u):
                    pp.params[name] = len(pp.constants) - 1
        for name, u in cp.uniforms.items():
            if is_sampler(u):
                p = params.get(name, (None,))[0]
                unit = int(p.values[0]) if p is not None and p.kind == "named" else 0
                ut = units[unit] if 0 <= unit < len(units) else None
                integer = u.gl_type in _INTEGER_SAMPLERS
                if ut is not None and ut.integer != integer:
                    glsl = _GLSL_SAMPLER.get(u.gl_type, "sampler")
                    self._warn(f"sampler '{name}' is a {glsl} but texture unit {unit} of "
                               f"material '{rp.material.name}' holds an "
                               f"{'integer' if ut.integer else 'floating-point'} texture: GL "
                               f"leaves such reads undefined (black or garbage); sample an "
                               f"{'integer' if ut.integer else 'float'} format with "
                               f"{'isampler2D/usampler2D' if ut.integer else 'sampler2D'}",
                               rp.defn.loc)
            if is_sampler(u) and name not in params and not units:
                self._warn(f"sampler '{name}' of program(s) "
                           f"{', '.join(sorted(prog.defn.name for prog in rp.programs.values()))}"
                           f" reads texture unit 0, and material '{rp.material.name}' gives "
                           f"this pass no texture_unit: it reads black", rp.defn.loc)

    def _check_unit(self, p: ParamDef, u, program: str, rp: ResolvedPass,
                    units: list[UnitTexture | None]) -> None:
        what = f"param_named {p.name}"
        glsl = _GLSL_SAMPLER.get(u.gl_type, "sampler")
        if p.type not in ("int", "int1"):
            raise GraphError(f"{what} {p.type}: '{p.name}' is a {glsl} in program '{program}'; "
                             f"a sampler is set to its texture unit: param_named {p.name} int N",
                             p.loc)
        if len(p.values) != 1 or p.values[0] != int(p.values[0]):
            raise GraphError(f"{what}: a {glsl} takes one texture unit, got "
                             f"{' '.join(f'{v:g}' for v in p.values)}", p.loc)
        unit = int(p.values[0])
        if not 0 <= unit < self._max_units:
            raise GraphError(f"{what} int {unit}: texture unit {unit} does not exist; this GL "
                             f"has units 0..{self._max_units - 1}", p.loc)
        if unit >= len(units) or units[unit] is None:
            self._warn(f"{what} int {unit}: material '{rp.material.name}' has "
                       f"{len(rp.units)} texture_unit{'s' if len(rp.units) != 1 else ''} in this "
                       f"pass, none at unit {unit}: the {glsl} reads black", p.loc)

    def _warn(self, message: str, loc: SourceLoc | None) -> None:
        w = GraphWarning(message, loc)
        if not any(x.message == w.message and x.loc == w.loc for x in self.warnings):
            self.warnings.append(w)

    def _expand_shared(self, p: ParamDef) -> list[ParamDef]:
        if p.kind != "shared_ref":
            return [p]
        shared = self.catalog.shared_params.get(p.name)
        if shared is None:
            raise GraphError(f"shared_params_ref '{p.name}': no shared_params of that name", p.loc)
        return [q for q in shared.params if q.kind == "named"]

    @staticmethod
    def _pack(u, value, loc: SourceLoc | None, name: str, truncate: bool = False) -> bytes:
        try:
            return pack(u, value, truncate=truncate)
        except (PackError, ValueError, TypeError) as exc:
            raise GraphError(f"parameter '{name}': {exc}", loc) from None


def _check_copy(src: StageSource, material: str) -> None:
    """A ``#pragma compositor copy`` must name a sampler the source declares
    (the front end trusts the name: :mod:`compositor.frontend.copies`)."""
    pragma = find_copy(src.lines, src.program)
    if pragma is None:
        return
    t = src.uniform_types.get(pragma.sampler, "")
    if not t.startswith(("sampler", "isampler", "usampler")):
        have = ", ".join(sorted(n for n, x in src.uniform_types.items()
                                if x.startswith(("sampler", "isampler", "usampler")))) or "none"
        what = f"declares it as a {t}" if t else "declares no uniform of that name"
        raise ShaderError(f"#pragma compositor copy {pragma.sampler}: the program {what} "
                          f"(expected one of its samplers: {have})", program=src.program,
                          source_file=pragma.file, source_line=pragma.line, material=material)


#: GL sampler type -> its GLSL name, for messages.
_GLSL_SAMPLER = {
    0x8B5D: "sampler1D", 0x8B5E: "sampler2D", 0x8B5F: "sampler3D", 0x8B60: "samplerCube",
    0x8B62: "sampler2DShadow", 0x8DC1: "sampler2DArray", 0x8DCA: "isampler2D",
    0x8DD2: "usampler2D", 0x9108: "sampler2DMS",
}

#: isampler* and usampler* (their reads of a float texture, and a sampler*'s of
#: an integer one, are undefined in GL).
_INTEGER_SAMPLERS = {0x8DC9, 0x8DCA, 0x8DCB, 0x8DCC, 0x8DCD, 0x8DCE, 0x8DCF, 0x8DD1, 0x8DD2,
                     0x8DD3, 0x8DD4, 0x8DD5, 0x8DD6, 0x8DD7, 0x9109, 0x910A, 0x910C, 0x910D,
                     0x900E, 0x900F}
