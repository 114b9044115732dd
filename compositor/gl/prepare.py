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
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import moderngl

from compositor.defs.model import ParamDef
from compositor.errors import GraphError, SourceLoc
from compositor.gl import autoparams
from compositor.gl.autoparams import FrameValues, ResolvedAuto
from compositor.gl.programs import CachedProgram, ProgramCache, load_source
from compositor.gl.rawgl import RawGL
from compositor.gl.renderstate import RenderState, state_for
from compositor.gl.textures import make_sampler
from compositor.gl.tracker import ObjectTracker
from compositor.gl.uniforms import PackError, is_sampler, pack, writer
from compositor.graph.catalog import Catalog
from compositor.graph.model import ResolvedPass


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
class PreparedPass:
    label: str
    material: str
    state: RenderState
    cp: CachedProgram
    #: [writer, bytes, uniform name] per constant uniform; bytes replaced by set_param.
    constants: list[list] = field(default_factory=list)
    autos: list[tuple[Callable[[bytes], None], int]] = field(default_factory=list)
    samplers: list[tuple[int, moderngl.Sampler]] = field(default_factory=list)
    #: uniform name -> index in ``constants``, for the ``param_named`` ones.
    params: dict[str, int] = field(default_factory=dict)
    uniforms: dict[str, object] = field(default_factory=dict)
    #: Image-file textures this pass holds a reference on.
    images: list = field(default_factory=list)

    #: Identifies the constant bytes: passes sharing a program with the same
    #: constants share a token, so switching between them writes nothing.
    token: object = None

    def write_constants(self) -> None:
        for w, data, _ in self.constants:
            w(data)
        self.cp.owner = self.token

    def retoken(self) -> None:
        key = tuple(c[1] for c in self.constants)
        self.token = self.cp.tokens.setdefault(key, key)

    def set_param(self, name: str, value) -> None:
        i = self.params[name]
        u = self.uniforms[name]
        try:
            self.constants[i][1] = pack(u, value)
        except (PackError, ValueError, TypeError) as exc:
            raise GraphError(f"set_param {self.material}:{name}: {exc}") from None
        self.retoken()
        self.cp.owner = None


class Preparer:
    def __init__(self, ctx: moderngl.Context, raw: RawGL, catalog: Catalog,
                 programs: ProgramCache, tracker: ObjectTracker, autos: AutoTable) -> None:
        self.ctx = ctx
        self.raw = raw
        self.catalog = catalog
        self.programs = programs
        self.tracker = tracker
        self.autos = autos

    def prepare(self, rp: ResolvedPass, geometry: str, target: tuple[int, int], has_depth: bool,
                units: list[UnitTexture | None], defines: dict[str, str] | None = None
                ) -> PreparedPass:
        stages = {stage: load_source(self.catalog, prog, defines)
                  for stage, prog in rp.programs.items()}
        cp = self.programs.get(stages, material=rp.material.name, loc=rp.defn.loc)
        pp = PreparedPass(rp.label, rp.material.name,
                          state_for(rp.defn, has_depth, geometry.endswith("/flip")), cp)
        try:
            self._params(pp, rp, geometry, target, units)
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
    def _params(self, pp: PreparedPass, rp: ResolvedPass, geometry: str,
                target: tuple[int, int], units: list[UnitTexture | None]) -> None:
        params: dict[str, tuple[ParamDef, str]] = {}
        for stage in ("vertex", "geometry", "tessellation_hull", "tessellation_domain",
                      "fragment"):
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
        sizes = [u.size if u is not None else None for u in units]
        cp = pp.cp
        for name, (p, program) in params.items():
            u = cp.uniforms.get(name)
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
            else:
                pp.constants.append([writer(u), self._pack(u, p.values, p.loc, name), name])
                if not is_sampler(u):
                    pp.params[name] = len(pp.constants) - 1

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
