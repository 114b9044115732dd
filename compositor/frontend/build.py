"""Compiling a chain into a render graph.

:func:`build_graph` is the one entry point: chain + viewport size ->
:class:`~compositor.graph.model.RenderGraph`, validated, culled and with
physical texture slots assigned. It runs in four steps, each its own module:

1. *emit* (here): walk the chain as OGRE compiles it and emit pass nodes.
   Targets of every enabled compositor run in chain order; a target with
   ``input previous`` first receives the previous compositor's output passes
   (OGRE inlines them into that target; the first compositor's previous is
   the plain scene: a clear to the background and a scene render); the last
   compositor's ``target_output`` goes to the chain's output. Every name is
   resolved and checked here, so errors name the offending declaration.
2. *wire* (:mod:`.wire`): give every read and write a surface version.
3. *cull* (:mod:`compositor.graph.cull`): from the output backwards, keep
   what is needed.
4. *lifetimes* (:mod:`compositor.graph.lifetimes`): segments, first/last
   use, slot sharing.

Steps 1 and 2 are OGRE's semantics (this package, the front end); 3 and 4
are the frame graph's own (:mod:`compositor.graph`), which knows nothing of
compositor scripts.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Sequence

from compositor.defs.model import (ClearPassDef, CompositorDef, CompositorTechniqueDef,
                                   CompositorTextureDef, ComputePassDef, RenderQuadPassDef,
                                   RenderScenePassDef, StencilPassDef, TargetDef,
                                   TextureUnitDef)
from compositor.errors import GraphError, SourceLoc
from compositor.frontend.catalog import Catalog
from compositor.frontend.chain import ChainLike, chain_spec
from compositor.frontend.deps import record_definition, record_material
from compositor.frontend.materials import resolve_material
from compositor.frontend.payloads import (SCENE_COMPOSITOR, ClearPass, ComputePass, Instance,
                                          QuadPass, ResolvedPass, ScenePass, StencilPass,
                                          UnitBinding)
from compositor.frontend.pixelformat import UnknownFormat, lookup
from compositor.frontend.scene import SceneMaterials
from compositor.frontend.textures import declare
from compositor.graph.compile import finish
from compositor.graph.lookup import suggest
from compositor.graph.model import (OUTPUT, CulledDeclaration, GraphWarning, LogicalTexture,
                                    PassNode, Persistence, RenderGraph, Surface)
from compositor.graph.textures import Limits, SurfaceFactory


@dataclass
class BuildOptions:
    #: Pixel format of the chain's output when it is an offscreen texture.
    output_format: str = "PF_FLOAT32_RGBA"
    #: Names of textures whose final content must survive the frame, for
    #: readback (``Comp:tex`` or a unique local name).
    keep: Sequence[str] = ()
    limits: Limits = field(default_factory=Limits)
    #: Render what OGRE's scripts ask for that is ignored here (compositor
    #: logic, a texture unit with no texture), with a warning each; otherwise
    #: each is a build error, since the picture would be silently wrong.
    allow_ignored: bool = False
    #: Names of the registered compositor logics (``compositor.logic``): a
    #: technique naming one of them builds; any other is unknown.
    logics: frozenset[str] = frozenset()
    #: Leave out copies into histories and swap the textures at frame end
    #: instead (:mod:`compositor.graph.elide`); off with the environment's
    #: ``COMPOSITOR_COPY_ELISION=0``, the copying path, for comparisons.
    elide_copies: bool = field(default_factory=lambda: copy_elision_default())


def copy_elision_default() -> bool:
    """Whether copy elision is on unless a caller says otherwise: the
    environment's ``COMPOSITOR_COPY_ELISION`` (``0`` turns it off)."""
    import os
    return os.environ.get("COMPOSITOR_COPY_ELISION", "1").strip() not in ("0", "off", "no")


def build_graph(catalog: Catalog, chain: ChainLike, size: tuple[int, int],
                options: BuildOptions | None = None) -> RenderGraph:
    """Compile ``chain`` for a viewport of ``size`` (width, height)."""
    from compositor.frontend.wire import wire

    options = options or BuildOptions()
    w, h = (int(size[0]), int(size[1]))
    if w <= 0 or h <= 0:
        raise GraphError(f"viewport size must be positive, got {w}x{h}")
    lim = options.limits.max_texture_size
    if w > lim or h > lim:
        raise GraphError(f"viewport {w}x{h} is larger than this GL's maximum size {lim}")
    graph = _Emitter(catalog, chain, (w, h), options).run()
    wire(graph)
    if options.elide_copies:
        from compositor.frontend.copies import mark_copies
        mark_copies(catalog, graph)
    return finish(graph, options.keep, elide=options.elide_copies)


class _Emitter:
    def __init__(self, catalog: Catalog, chain: ChainLike, size: tuple[int, int],
                 options: BuildOptions) -> None:
        self.catalog = catalog
        self.spec = chain_spec(chain, catalog)
        self.size = size
        self.options = options
        self.limits = options.limits
        self.factory = SurfaceFactory()
        self.textures: list[LogicalTexture] = []
        self.passes: list[PassNode] = []
        self.warnings: list[GraphWarning] = []
        self.instances: list[Instance] = []
        self.globals: dict[tuple[str, str], LogicalTexture] = {}
        self._names: Counter[str] = Counter()
        self._emitted_outputs: set[int] = set()
        self._stencil: StencilPassDef | None = None

    # ------------------------------------------------------------------
    def run(self) -> RenderGraph:
        scene = Instance(-1, SCENE_COMPOSITOR, None, None)
        prev = scene
        seen: Counter[str] = Counter()
        enabled = [e for e in self.spec.entries if e.enabled]
        for pos, entry in enumerate(enabled):
            cdef = self.catalog.compositors[entry.compositor]
            seen[cdef.name] += 1
            display = cdef.name if seen[cdef.name] == 1 else f"{cdef.name}#{seen[cdef.name]}"
            tech = self._technique(cdef)
            inst = Instance(pos, display, cdef, tech, previous=prev,
                            loc=entry.loc if entry.loc.line else cdef.loc)
            self.instances.append(inst)
            prev = inst
        self.output = self._make_output()
        for inst in self.instances:
            self._declare_textures(inst)
        for inst in self.instances:
            self._resolve_texture_refs(inst)
        for inst in self.instances:
            for t in inst.technique.targets:
                if not t.is_output:
                    self._emit_texture_target(inst, t)
            name = inst.technique.compositor_logic
            if name and name not in self.options.logics:
                known = ", ".join(sorted(self.options.logics)) or "none"
                self._ignored(
                    f"compositor '{inst.name}': unknown compositor_logic '{name}'"
                    f"{suggest(name, self.options.logics)} (registered: {known}; register it "
                    f"with compositor.logic.register or --logic FILE.py)",
                    getattr(inst.technique, "compositor_logic_loc", None) or inst.technique.loc)
        last = self.instances[-1] if self.instances else scene
        self._emit_output_of(last, self.output, scheme="", mask=0xFFFFFFFF, only_initial=False)
        graph = RenderGraph(chain=[i.name for i in self.instances], chain_name=self.spec.name,
                            size=self.size, instances=self.instances, textures=self.textures,
                            surfaces=self.factory.surfaces, passes=self.passes,
                            output=self.output, warnings=self.warnings)
        graph.never_emitted = self._never_emitted()
        chain = self.catalog.chains.get(self.spec.name)
        if chain is not None:
            record_definition(graph.deps, "chain", chain.name, chain)
        for inst in self.instances:
            record_definition(graph.deps, "compositor", inst.defn.name, inst.defn)
        return graph

    # ------------------------------------------------------------------
    def _technique(self, cdef: CompositorDef) -> CompositorTechniqueDef:
        """OGRE's choice: the first technique (of the default scheme) whose
        texture formats this renderer supports."""
        if not cdef.techniques:
            raise GraphError(f"compositor '{cdef.name}' has no technique", cdef.loc)
        candidates = [t for t in cdef.techniques if not t.scheme] or cdef.techniques
        first_problem: GraphError | None = None
        for tech in candidates:
            problem = self._format_problem(tech)
            if problem is None:
                return tech
            first_problem = first_problem or problem
        assert first_problem is not None
        raise first_problem

    @staticmethod
    def _format_problem(tech: CompositorTechniqueDef) -> GraphError | None:
        for tdef in tech.textures:
            for name in list(tdef.formats) + ([tdef.depth_format] if tdef.depth_format else []):
                try:
                    lookup(name)
                except UnknownFormat as exc:
                    return GraphError(f"texture '{tdef.name}': {exc}", tdef.loc)
        return None

    def _make_output(self) -> LogicalTexture:
        try:
            fmt = lookup(self.options.output_format)
        except UnknownFormat as exc:
            raise GraphError(f"output format: {exc}") from None
        if fmt.depth:
            raise GraphError(f"output format {fmt.name} is a depth format: the output is a colour "
                             f"surface; give a colour format such as PF_FLOAT32_RGBA or "
                             f"PF_BYTE_RGBA")
        if fmt.dtype[0] in "iu":
            raise GraphError(f"output format {fmt.name} is an integer format: the output is "
                             f"read and written as colour, which GL leaves undefined for "
                             f"integer targets; give a float or normalised format")
        w, h = self.size
        tex = LogicalTexture(OUTPUT, "output", "", "output", w, h)
        tex.surfaces.append(self.factory.make(tex, 0, fmt))
        self.textures.append(tex)
        return tex

    # -- textures --------------------------------------------------------
    def _declare_textures(self, inst: Instance) -> None:
        for tdef in inst.technique.textures:
            if tdef.name in inst.textures:
                first = inst.textures[tdef.name]
                raise GraphError(f"compositor '{inst.name}' declares texture '{tdef.name}' twice "
                                 f"(first at {first.loc})", tdef.loc)
            if tdef.scope == "global":
                tex = self._global_texture(inst.defn.name, tdef)
            else:
                tex = declare(tdef, f"{inst.name}:{tdef.name}", inst.name, self.size,
                              self.limits, self.factory)
                self.textures.append(tex)
            inst.textures[tdef.name] = tex

    def _global_texture(self, compositor: str, tdef: CompositorTextureDef) -> LogicalTexture:
        key = (compositor, tdef.name)
        tex = self.globals.get(key)
        if tex is None:
            tex = declare(tdef, f"{compositor}:{tdef.name}", compositor, self.size, self.limits,
                          self.factory)
            for s in tex.all_surfaces():
                s.persist(Persistence.GLOBAL_SCOPE)
            self.globals[key] = tex
            self.textures.append(tex)
        return tex

    def _resolve_texture_refs(self, inst: Instance) -> None:
        for ref in inst.technique.texture_refs:
            if ref.name in inst.textures:
                raise GraphError(f"texture_ref '{ref.name}' clashes with a texture of the same "
                                 f"name in compositor '{inst.name}'", ref.loc)
            inst.textures[ref.name] = self._referenced(inst, ref.compositor, ref.texture, ref.loc,
                                                       what="texture_ref", allow_local=False)

    def _referenced(self, inst: Instance, compositor: str, texture: str, loc: SourceLoc | None,
                    what: str, allow_local: bool) -> LogicalTexture:
        """A texture of another compositor, by OGRE's rules: chain_scope ones
        of a compositor earlier in this chain; global_scope ones of any
        compositor; local ones only for ``content_type compositor``."""
        cdef = self.catalog.compositors.get(compositor)
        if cdef is None:
            raise GraphError(f"{what} to unknown compositor '{compositor}'"
                             f"{suggest(compositor, self.catalog.compositors)}", loc)
        earlier = [i for i in self.instances
                   if i.defn.name == compositor and i.position <= inst.position
                   and (i.position < inst.position or allow_local)]
        if earlier:
            src = earlier[-1]
            tex = src.textures.get(texture)
            if tex is None:
                raise GraphError(f"{what}: compositor '{compositor}' has no texture '{texture}'"
                                 f"{suggest(texture, src.textures)}", loc)
            if tex.scope == "local" and not allow_local and src is not inst:
                raise GraphError(f"{what}: texture '{texture}' of compositor '{compositor}' is "
                                 f"local_scope; only chain_scope or global_scope textures can be "
                                 f"referenced (declare it with chain_scope)", loc)
            return tex
        tdef = self._declared_in(cdef, texture)
        if tdef is not None and tdef.scope == "global":
            return self._global_texture(compositor, tdef)
        chain = ", ".join(i.name for i in self.instances)
        if tdef is None:
            raise GraphError(f"{what}: compositor '{compositor}' has no texture '{texture}'", loc)
        later = any(i.defn.name == compositor for i in self.instances)
        why = "comes later in the chain" if later else "is not in the chain"
        raise GraphError(f"{what} to '{compositor}' {texture}: the compositor {why} "
                         f"({chain}); a texture_ref can only reach compositors before it",
                         loc)

    def _declared_in(self, cdef: CompositorDef, name: str) -> CompositorTextureDef | None:
        try:
            tech = self._technique(cdef)
        except GraphError:
            return None
        return next((t for t in tech.textures if t.name == name), None)

    def _texture(self, inst: Instance, name: str, loc: SourceLoc | None,
                 what: str) -> LogicalTexture:
        tex = inst.textures.get(name)
        if tex is None:
            known = ", ".join(sorted(inst.textures)) or "none"
            raise GraphError(f"{what} '{name}' is not a texture of compositor '{inst.name}'"
                             f"{suggest(name, inst.textures)}; its textures: {known}", loc)
        return tex

    # -- targets ---------------------------------------------------------
    def _emit_texture_target(self, inst: Instance, t: TargetDef) -> None:
        tex = self._texture(inst, t.output or "", t.loc, "target")
        self._emit_target(inst, t, tex, scheme="", mask=0xFFFFFFFF, only_initial=False)

    def _emit_target(self, inst: Instance, t: TargetDef, into: LogicalTexture, scheme: str,
                     mask: int, only_initial: bool) -> None:
        scheme = t.material_scheme or scheme
        mask &= t.visibility_mask
        only_initial = only_initial or t.only_initial
        if t.input == "previous":
            self._emit_output_of(inst.previous, into, scheme, mask, only_initial)
        label = t.output if t.output is not None else "output"
        natural = inst.textures[t.output].key if t.output is not None else OUTPUT
        # A target's passes start with the stencil test off (OGRE's state is
        # set by a stencil pass for the passes after it).
        self._stencil = None
        for i, p in enumerate(t.passes):
            name = f"{inst.name}:{label}#{i}:{p.type}"
            if into.key != natural:
                name += f"->{into.key}"
            self._emit_pass(inst, t, p, into, scheme, mask, only_initial, self._unique(name))

    def _emit_output_of(self, inst: Instance | None, into: LogicalTexture, scheme: str,
                        mask: int, only_initial: bool) -> None:
        if inst is None or inst.position < 0:
            self._emit_scene(into, scheme, mask, only_initial)
            return
        self._emitted_outputs.add(inst.position)
        out = inst.technique.output_target
        if out is None:
            # OGRE's default output target: input none, no passes. OGRE
            # accepts it and the viewport shows its background colour (its
            # render of SSAO/GBuffer is flat grey), so clear to it, and say so.
            self.warnings.append(GraphWarning(
                f"compositor '{inst.name}' has no target_output: nothing renders its output, "
                f"which shows the background colour (add 'target_output {{ input previous }}' "
                f"or passes)", inst.technique.loc or inst.loc))
            suffix = "" if into.key == OUTPUT else f"->{into.key}"
            self.passes.append(PassNode(
                len(self.passes), self._unique(f"{inst.name}:output#0:clear{suffix}"), "clear",
                inst.name, into.key, into,
                ClearPass(None, None, buffers=frozenset({"colour", "depth"}), colour=None,
                          depth=1.0),
                only_initial=only_initial))
            return
        self._emit_target(inst, out, into, scheme, mask, only_initial)

    def _emit_scene(self, into: LogicalTexture, scheme: str, mask: int, only_initial: bool
                    ) -> None:
        suffix = "" if into.key == OUTPUT else f"->{into.key}"
        clear = PassNode(len(self.passes), self._unique(f"{SCENE_COMPOSITOR}:output#0:clear{suffix}"),
                         "clear", SCENE_COMPOSITOR, into.key, into,
                         ClearPass(None, None, buffers=frozenset({"colour", "depth"}),
                                   colour=None, depth=1.0),
                         only_initial=only_initial)
        self.passes.append(clear)
        payload = ScenePass(None, None, scheme=scheme, visibility_mask=mask)
        scene = PassNode(len(self.passes),
                         self._unique(f"{SCENE_COMPOSITOR}:output#1:render_scene{suffix}"),
                         "render_scene", SCENE_COMPOSITOR, into.key, into, payload,
                         only_initial=only_initial)
        self._scene_materials(scene, payload, None)
        self.passes.append(scene)

    def _unique(self, name: str) -> str:
        self._names[name] += 1
        n = self._names[name]
        return name if n == 1 else f"{name}~{n}"

    # -- passes ----------------------------------------------------------
    def _emit_pass(self, inst: Instance, t: TargetDef, p, into: LogicalTexture, scheme: str,
                   mask: int, only_initial: bool, name: str) -> None:
        node = PassNode(len(self.passes), name, p.type, inst.name, into.key, into,
                        loc=p.loc, only_initial=only_initial)
        record_definition(node.deps, "compositor", inst.defn.name, inst.defn)
        if isinstance(p, ClearPassDef):
            # ``colour_value auto``: the viewport's (scene's) background.
            colour = None if getattr(p, "automatic_colour", False) else tuple(p.colour)
            node.payload = ClearPass(p, t, buffers=frozenset(p.buffers), colour=colour,
                                     depth=p.depth, stencil=p.stencil)
        elif isinstance(p, RenderScenePassDef):
            if p.camera:
                raise GraphError(f"render_scene camera '{p.camera}': named cameras are not "
                                 f"supported (a scene has one camera)", p.loc)
            payload = ScenePass(p, t, scheme=p.material_scheme or scheme, visibility_mask=mask,
                                first_render_queue=p.first_render_queue,
                                last_render_queue=p.last_render_queue, stencil=self._stencil)
            node.payload = payload
            self._scene_materials(node, payload, p.loc)
        elif isinstance(p, RenderQuadPassDef):
            node.payload = self._quad(inst, p, t, scheme)
            node.payload.stencil = self._stencil
            node.label = p.material
            for rp in node.payload.passes:
                record_material(node.deps, self.catalog, rp)
        elif isinstance(p, ComputePassDef):
            node.payload = self._compute(inst, p, t, scheme)
            node.label = p.material
            for rp in node.payload.passes:
                record_material(node.deps, self.catalog, rp)
        elif isinstance(p, StencilPassDef):
            if not into.depth_allowed:
                raise GraphError(f"stencil pass: target '{into.name}' is declared with "
                                 f"depth_pool 0, so it has no depth-stencil buffer", p.loc)
            self._stencil = p if p.check else None
            node.payload = StencilPass(p)
        else:
            raise GraphError(f"pass {p.type} is not supported by this renderer (supported: "
                             f"clear, render_scene, render_quad, compute, stencil)", p.loc)
        self.passes.append(node)

    def _scene_materials(self, node: PassNode, payload: ScenePass, loc: SourceLoc | None
                         ) -> None:
        fallback = self.catalog.scheme_fallback(payload.scheme)
        if fallback is not None:
            # Validate now, so a broken G-buffer material is a build error.
            for rp in resolve_material(self.catalog, fallback, payload.scheme, loc,
                                       what=f"material for scheme '{payload.scheme}'"):
                record_material(node.deps, self.catalog, rp)
            payload.scheme_fallback = fallback
        payload.materials = SceneMaterials(self.catalog, payload.scheme, fallback, loc)

    def _quad(self, inst: Instance, p: RenderQuadPassDef, t: TargetDef, scheme: str
              ) -> QuadPass:
        if not p.material:
            raise GraphError("render_quad pass has no material", p.loc)
        if p.quad_normals not in ("", "camera_far_corners_view_space",
                                  "camera_far_corners_world_space"):
            raise GraphError(f"unknown quad_normals '{p.quad_normals}'", p.loc)
        passes = resolve_material(self.catalog, p.material, scheme, p.loc,
                                  resolve_ref=self._ref_resolver(inst))
        self._bind_inputs(inst, p, passes)
        self._check_units(p.material, passes)
        return QuadPass(p, t, material=p.material, passes=passes, quad_normals=p.quad_normals,
                        identifier=p.identifier)

    def _compute(self, inst: Instance, p: ComputePassDef, t: TargetDef, scheme: str
                 ) -> ComputePass:
        if not p.material:
            raise GraphError("compute pass has no material", p.loc)
        passes = resolve_material(self.catalog, p.material, scheme, p.loc,
                                  resolve_ref=self._ref_resolver(inst), compute=True)
        self._bind_inputs(inst, p, passes)
        self._check_units(p.material, passes)
        for rp in passes:
            for u in rp.units:
                if ComputePass.is_image(u) and u.kind == "file":
                    raise GraphError(f"material '{p.material}': texture unit {u.unit} is an "
                                     f"image (unordered_access_mip) of the file '{u.file}'; a "
                                     f"compute pass stores only into compositor textures "
                                     f"(bind one with 'input {u.unit} TEXTURE')", u.loc)
                if ComputePass.is_image(u) and u.defn.unordered_access_mip != 0:
                    raise GraphError(f"material '{p.material}': unordered_access_mip "
                                     f"{u.defn.unordered_access_mip}: compositor textures have "
                                     f"one mip level here (0)", u.loc)
        if not any(ComputePass.is_image(u) and u.kind == "surface"
                   for rp in passes for u in rp.units):
            # OGRE's Compute sample binds its image in C++: in the compositor
            # alone, the dispatch stores into nothing.
            self.warnings.append(GraphWarning(
                f"compute pass of material '{p.material}' binds no image (a texture_unit with "
                f"unordered_access_mip and an 'input' texture): it writes nothing, so it is "
                f"culled", p.loc))
        return ComputePass(p, t, material=p.material, passes=passes,
                           thread_groups=tuple(p.thread_groups),
                           thread_groups_loc=p.thread_groups_loc or p.loc)

    def _ref_resolver(self, inst: Instance):
        def resolve_ref(tu: TextureUnitDef) -> Surface | None:
            ref = tu.compositor_ref
            if ref is None:
                raise GraphError("content_type compositor without a compositor and texture",
                                 tu.loc)
            tex = self._referenced(inst, ref.compositor, ref.texture, ref.loc if ref.loc.line
                                   else tu.loc, what="content_type compositor",
                                   allow_local=True)
            return self._surface(tex, ref.mrt, ref.loc if ref.loc.line else tu.loc)
        return resolve_ref

    def _bind_inputs(self, inst: Instance, p: RenderQuadPassDef | ComputePassDef,
                     passes: list[ResolvedPass]) -> None:
        """``input N TEXTURE [MRT]``: the surface texture unit N reads."""
        for inp in p.inputs:
            tex = self._texture(inst, inp.name, inp.loc, f"input {inp.index}")
            surface = self._surface(tex, inp.mrt, inp.loc)
            used = False
            for rp in passes:
                if inp.index < len(rp.units):
                    rp.units[inp.index] = UnitBinding(inp.index, rp.units[inp.index].defn,
                                                      "surface", surface=surface, loc=inp.loc)
                    used = True
            if not used:
                counts = ", ".join(str(len(rp.units)) for rp in passes)
                raise GraphError(f"input {inp.index} '{inp.name}': material '{p.material}' has no "
                                 f"texture unit {inp.index} (its pass has {counts} texture "
                                 f"unit{'s' if counts != '1' else ''})", inp.loc)

    def _check_units(self, material: str, passes: list[ResolvedPass]) -> None:
        for rp in passes:
            if len(rp.units) > self.limits.max_texture_units:
                raise GraphError(f"material '{material}' uses {len(rp.units)} texture units; "
                                 f"this GL has {self.limits.max_texture_units}", rp.defn.loc)
            fragment = rp.programs.get("fragment")
            sampled = fragment.samples if fragment is not None else None
            for u in rp.units:
                if u.kind == "none" and (sampled is None or u.unit in sampled):
                    what = ("is an image with no texture (stores into it are lost)"
                            if ComputePass.is_image(u) else "has no texture (it samples black)")
                    self._ignored(f"material '{material}': texture unit {u.unit} {what}", u.loc)

    def _ignored(self, message: str, loc: SourceLoc | None) -> None:
        """Something the script asks for that is left out: an error unless the
        caller asked to go on (``allow_ignored``), then a warning."""
        if not self.options.allow_ignored:
            raise GraphError(f"{message}; the output would be wrong: pass allow_ignored=True "
                             f"(compositor render --allow-ignored) to render without it", loc)
        self.warnings.append(GraphWarning(message, loc))

    def _surface(self, tex: LogicalTexture, mrt: int, loc: SourceLoc | None) -> Surface:
        if not tex.surfaces and tex.depth is not None and mrt == 0:
            return tex.depth
        if not 0 <= mrt < len(tex.surfaces):
            n = len(tex.surfaces)
            raise GraphError(f"texture '{tex.name}' has {n} surface{'s' if n != 1 else ''}; MRT "
                             f"index {mrt} is out of range (0..{n - 1})", loc)
        return tex.surfaces[mrt]

    # -- what never ran ----------------------------------------------------
    def _never_emitted(self) -> list[CulledDeclaration]:
        out = []
        for inst in self.instances[:-1]:
            if inst.position in self._emitted_outputs:
                continue
            t = inst.technique.output_target
            if t is None:
                continue
            nxt = self.instances[inst.position + 1]
            for i, p in enumerate(t.passes):
                out.append(CulledDeclaration(
                    f"{inst.name}:output#{i}:{p.type}", p.type, inst.name, OUTPUT,
                    f"the output of '{inst.name}' is not used: no target of '{nxt.name}' has "
                    f"'input previous'", p.loc))
        return out
