"""The executor: a render graph made ready on a GL context, and run.

Making ready (:class:`Executor`'s constructor) does all the work that can be
done once: it leases one pooled texture per slot of the graph, makes every
framebuffer, compiles every program, resolves every uniform location and
packs every constant, makes every sampler and vertex array. A frame is then
a flat list of prebuilt closures, one per live pass, each binding its
framebuffer, applying only the render state that differs from the previous
draw, writing the per-frame uniforms and drawing. Scene draws are prepared
the first time a scene is rendered (and again when the scene changes).

Passes:

- ``clear``: clears the surfaces it writes that are needed (colour, depth),
  to the pass's values, or to the scene's background for the plain scene.
- ``render_scene``: draws every mesh (render queue 50, OGRE's main queue,
  when it lies in the pass's ``first/last_render_queue``) with its
  material's technique for the target's ``material_scheme``; a material
  without a technique of that scheme is replaced by the scheme's fallback
  material (see :meth:`compositor.frontend.catalog.Catalog.scheme_fallback`),
  else drawn with its first technique, as OGRE does.
- ``render_quad``: one full-screen triangle per pass of the material (see
  :mod:`compositor.gl.geometry` for its attributes), with the material
  pass's render state.

G-buffer specialisation: when a ``render_scene`` pass renders into an MRT
some of whose surfaces no later live pass reads, those surfaces are not
allocated (their framebuffer slots are left empty, so the fragment outputs
at those locations are discarded) and the programs of the scene's materials
are compiled with ``#define COMPOSITOR_MRT_MASK <bitmask>`` after the
``#version`` line (bit i set: surface i is used). A shader may test it to
skip work (``#if defined(COMPOSITOR_MRT_MASK) && (COMPOSITOR_MRT_MASK & 2) == 0``);
one that does not know it works unchanged.

Parameters: :meth:`Executor.set_param` rewrites a ``param_named`` uniform's
bytes for the following frames, by uniform name (every material of the
graph that sets it) or as ``material:name``.
"""
from __future__ import annotations

import re
import time
import weakref
from dataclasses import dataclass, field
from typing import Callable

import moderngl

from compositor.errors import CompositorError, GraphError
from compositor.gl import renderstate
from compositor.gl.autoparams import FrameValues
from compositor.gl.caches import GLCaches
from compositor.gl.context import GLContext
from compositor.gl.formats import create_texture, texture_args
from compositor.gl.geometry import FullScreenQuad, FullScreenTriangle, MeshBuffers
from compositor.gl.prepare import AutoTable, PreparedPass, Preparer, UnitTexture
from compositor.gl.renderstate import RenderState
from compositor.gl.textures import cube_face_files
from compositor.gl.timing import choose_mode
from compositor.frontend.catalog import Catalog
from compositor.graph.model import (DEPTH, GraphWarning, PassNode, Persistence, RenderGraph,
                                    TextureDesc, Version)
from compositor.scene.camera import Camera
from compositor.scene.model import Scene

#: OGRE's main render queue, where every mesh of a scene is.
RENDER_QUEUE_MAIN = 50
_NO_COLOUR = (False, False, False, False)


@dataclass(eq=False)
class _Fbo:
    """A framebuffer and the write masks last set on it (moderngl applies
    colour/depth masks per framebuffer)."""

    fbo: moderngl.Framebuffer
    #: None: not known (set on first use; a window's framebuffer may have
    #: been left with any masks by other code between frames).
    masks: tuple | None = None
    owned: bool = True
    attachments: int = 1

    def set_masks(self, masks: tuple) -> None:
        if self.masks != masks:
            # moderngl wants one RGBA mask per colour attachment of an MRT.
            colour = masks[0] if self.attachments <= 1 else (masks[0],) * self.attachments
            if self.attachments:
                self.fbo.color_mask = colour
            self.fbo.depth_mask = masks[1]
            self.masks = masks


@dataclass(eq=False)
class _Draw:
    pp: PreparedPass
    vao: moderngl.VertexArray
    state: RenderState
    masks: tuple
    mode: int = moderngl.TRIANGLES


@dataclass(eq=False)
class _Record:
    node: PassNode
    run: Callable[[], None]
    draws: list[_Draw] = field(default_factory=list)
    query: moderngl.Query | None = None


class Executor:
    def __init__(self, glctx: GLContext, graph: RenderGraph, catalog: Catalog,
                 caches: GLCaches, *, target: moderngl.Framebuffer | None = None,
                 timing: str = "auto", borrow_from: "Executor | None" = None) -> None:
        self.glctx = glctx
        self.ctx = glctx.ctx
        self.graph = graph
        self.catalog = catalog
        self.caches = caches
        self.tracker = glctx.tracker
        self.timing = choose_mode(timing, glctx.is_software)
        self.autos = AutoTable()
        #: Warnings of the scenes drawn so far (a material no script defines).
        self.scene_warnings: list[str] = []
        self.preparer = Preparer(self.ctx, glctx.raw, catalog, caches.programs, self.tracker,
                                 self.autos)
        self._screen = target
        if target is not None and target.glo != 0 and tuple(target.size) != tuple(graph.size):
            raise GraphError(f"the target framebuffer is {target.size[0]}x{target.size[1]} but "
                             f"the graph was compiled for {graph.size[0]}x{graph.size[1]}")
        self.frame_number = 0
        self._t0 = time.perf_counter()
        self._last_frame_t: float | None = None
        self._state: RenderState | None = None
        self._auto_values: list[bytes] = []
        self._background = (0.5, 0.5, 0.5, 1.0)
        self._fbos: dict[tuple, _Fbo] = {}
        self._quad_vaos: dict[tuple, moderngl.VertexArray] = {}
        self._prepared: list[PreparedPass] = []
        self._images: list = []
        self._overrides: dict[tuple[str, str], object] = {}
        self._scene_ref: weakref.ref | None = None
        self._scene_key: tuple | None = None
        self._meshes: list[MeshBuffers] = []
        self._scene_prepared: list[PreparedPass] = []
        self._scene_vaos: list[moderngl.VertexArray] = []
        self._released = False
        self._owned: list = []
        try:
            self._allocate(borrow_from)
            self.ogre_v = uses_ogre_convention(graph, catalog)
            self.tri = (FullScreenQuad if self.ogre_v else FullScreenTriangle)(self.ctx,
                                                                              self.tracker)
            self._null = self._own("texture", self.ctx.texture((1, 1), 4, bytes(4)), 4)
            self.records = [self._record(p) for p in graph.live_passes]
            if self.timing == "query":
                for r in self.records:
                    r.query = caches.take_query()
            self._cpu = [0.0] * len(self.records)
            self._gpu = [0.0] * len(self.records)
        except BaseException:
            self.release()
            raise
        glctx.go_home()
        glctx.check(f"making graph '{graph.chain_name}' ready")

    # ------------------------------------------------------------------
    # allocation
    # ------------------------------------------------------------------
    def _own(self, kind: str, obj, nbytes: int = 0):
        self.tracker.add(kind, obj, nbytes)
        self._owned.append(obj)
        return obj

    def _allocate(self, borrow_from: "Executor | None") -> None:
        g = self.graph
        global_slot: dict[int, tuple[str, int]] = {}
        for s in g.surfaces:
            if s.persistence is Persistence.GLOBAL_SCOPE and s.segments:
                global_slot[s.segments[0].slot] = (s.texture.key, s.index)
        pooled = [i for i in range(len(g.slots)) if i not in global_slot]
        leased = self.caches.pool.acquire(self, [g.slots[i] for i in pooled],
                                          borrow_from=borrow_from)
        self.slot_textures: list[moderngl.Texture | None] = [None] * len(g.slots)
        for i, tex in zip(pooled, leased):
            self.slot_textures[i] = tex
        for i, (key, index) in global_slot.items():
            self.slot_textures[i] = self.caches.global_texture(key, index, g.slots[i])
        out = g.output.surfaces[0]
        self.output_texture = None
        self.output_depth = None
        if self._screen is None:
            self.output_texture = self._own("texture", create_texture(self.ctx, out.desc),
                                            out.desc.nbytes)
            if g.output.depth is not None and g.output.depth.needed:
                d = g.output.depth.desc
                self.output_depth = self._own("texture", create_texture(self.ctx, d), d.nbytes)

    def _texture_of(self, v: Version) -> moderngl.Texture | None:
        s = v.surface
        if s.texture.is_output:
            return self.output_depth if s.index == DEPTH else self.output_texture
        if v.segment is None or v.segment.slot < 0:
            return None
        return self.slot_textures[v.segment.slot]

    def _framebuffer(self, colour: list[Version | None], depth: Version | None,
                     to_output: bool) -> _Fbo:
        if to_output and self._screen is not None:
            key = ("screen",)
            if key not in self._fbos:
                self._fbos[key] = _Fbo(self._screen, owned=False)
            return self._fbos[key]
        texs = [self._texture_of(v) if v is not None else None for v in colour]
        while texs and texs[-1] is None:
            texs.pop()
        dtex = self._texture_of(depth) if depth is not None else None
        key = (tuple(id(t) if t is not None else None for t in texs),
               id(dtex) if dtex is not None else None)
        got = self._fbos.get(key)
        if got is not None:
            return got
        holes = [i for i, t in enumerate(texs) if t is None]
        present = next((t for t in texs if t is not None), None)
        scratch = []
        if holes and not self.glctx.raw.available:
            # No way to empty a slot: give the holes real (counted) textures.
            for i in holes:
                desc = self._hole_desc(colour[i])
                texs[i] = self._own("texture", create_texture(self.ctx, desc), desc.nbytes)
                scratch.append(i)
        attach = [t if t is not None else present for t in texs]
        fbo = self.ctx.framebuffer(color_attachments=attach, depth_attachment=dtex)
        self.tracker.add("framebuffer", fbo)
        if holes and not scratch:
            for i in holes:
                if not self.glctx.raw.detach_colour(fbo.glo, i):
                    raise RuntimeError("framebuffer incomplete after leaving an MRT slot empty")
        entry = _Fbo(fbo, attachments=len(attach))
        self._fbos[key] = entry
        return entry

    @staticmethod
    def _hole_desc(v: Version | None) -> TextureDesc:
        assert v is not None
        return v.surface.desc

    # ------------------------------------------------------------------
    # records
    # ------------------------------------------------------------------
    def _attachments(self, p: PassNode) -> tuple[list[Version | None], Version | None]:
        tex = p.target_texture
        written = {v.surface.id: v for v in p.writes}
        colour: list[Version | None] = []
        for s in tex.surfaces:
            v = written.get(s.id)
            colour.append(v if v is not None and v.needed else None)
        depth = None
        if tex.depth is not None:
            read = next((v for v in p.reads if v.surface is tex.depth), None)
            wrote = written.get(tex.depth.id)
            if read is not None:
                depth = read
            elif wrote is not None and wrote.needed:
                depth = wrote
        return colour, depth

    def _record(self, p: PassNode) -> _Record:
        colour, depth = self._attachments(p)
        try:
            fbo = self._framebuffer(colour, depth, p.target_texture.is_output)
        except moderngl.Error as exc:
            from compositor.memory import format_bytes
            t = p.target_texture
            formats = ", ".join(s.format.name for s in t.surfaces)
            out = self.graph.output
            total = self.graph.allocated_bytes() + sum(
                s.desc.nbytes for s in out.surfaces + ([out.depth] if out.depth else []))
            raise GraphError(
                f"pass '{p.name}': GL cannot render into {t.width}x{t.height} {formats} ({exc}); "
                f"the graph's textures, the output's included, take {format_bytes(total)}: "
                f"probably more than this GL could allocate", p.loc) from None
        if p.kind == "clear":
            return _Record(p, self._clear_run(p, fbo, colour, depth))
        if p.kind == "render_quad":
            rec = _Record(p, lambda: None)
            rec.draws = self._quad_draws(p, depth is not None)
            rec.run = self._draw_run(fbo, rec)
            return rec
        rec = _Record(p, lambda: None)
        rec.run = self._draw_run(fbo, rec)     # draws filled per scene
        return rec

    def _clear_run(self, p: PassNode, f: _Fbo, colour, depth) -> Callable[[], None]:
        c = p.payload
        has_colour = "colour" in c.buffers and (any(v is not None for v in colour)
                                                or p.target_texture.is_output)
        has_depth = "depth" in c.buffers and (depth is not None
                                              or (p.target_texture.is_output
                                                  and self._screen is not None))
        masks = ((True,) * 4 if has_colour else _NO_COLOUR, has_depth)
        fixed = c.colour
        d = 1.0 if c.depth is None else float(c.depth)
        fbo = f.fbo
        ex = self

        def run() -> None:
            f.set_masks(masks)
            c = fixed if fixed is not None else ex._background
            fbo.clear(c[0], c[1], c[2], c[3], depth=d)
        return run

    def _draw_run(self, f: _Fbo, rec: _Record) -> Callable[[], None]:
        ex = self
        ctx = self.ctx
        apply = renderstate.apply
        fbo = f.fbo

        def run() -> None:
            fbo.use()
            values = ex._auto_values
            fnum = ex.frame_number
            for d in rec.draws:
                state = d.state
                if ex._state is not state:
                    apply(ctx, state, ex._state)
                    ex._state = state
                if f.masks != d.masks:
                    f.set_masks(d.masks)
                pp = d.pp
                cp = pp.cp
                if cp.owner is not pp.token:
                    pp.write_constants()
                if cp.auto_pass is not pp or cp.auto_frame != fnum:
                    for w, i in pp.autos:
                        w(values[i])
                    cp.auto_pass = pp
                    cp.auto_frame = fnum
                for unit, s in pp.samplers:
                    s.use(unit)
                d.vao.render(d.mode)
        return run

    def _unit_textures(self, rp) -> list[UnitTexture | None]:
        units: list[UnitTexture | None] = []
        for u in rp.units:
            if u.kind == "surface" and u.version is not None:
                tex = self._texture_of(u.version)
                s = u.version.surface
                integer = _is_integer(s.desc.storage)
                units.append(UnitTexture(tex, (s.desc.width, s.desc.height), False, integer)
                             if tex is not None else None)
            elif u.kind == "file":
                ttype = getattr(u.defn, "texture_type", "2d")
                faces = cube_face_files(u.defn) if ttype == "cubic" else None
                rf = ([self.catalog.find_file(n, u.group, u.loc, what="cube map face")
                       for n in faces] if faces else
                      self.catalog.find_file(u.file, u.group, u.loc, what="texture"))
                # ``texture FILE 2d 0``: no mipmaps; otherwise OGRE's full chain.
                mipmaps = getattr(u.defn, "mipmaps", None) != 0
                ci = self.caches.images.get(rf, u.loc, mipmaps=mipmaps, texture_type=ttype)
                self._images.append(ci)
                units.append(UnitTexture(ci.texture, ci.size, mipmaps, False))
            else:
                units.append(UnitTexture(self._null, (1, 1)))
        return units

    def _quad_draws(self, p: PassNode, has_depth: bool) -> list[_Draw]:
        target = (p.target_texture.width, p.target_texture.height)
        aspect = target[0] / target[1]
        draws = []
        integer = [s.format.name for s in p.target_texture.surfaces
                   if _is_integer(s.desc.storage)]
        q = p.payload
        for rp in q.passes:
            pp = self.preparer.prepare(rp, self._geometry("quad", p), target, has_depth,
                                       self._unit_textures(rp))
            self._prepared.append(pp)
            frag = pp.cp.stages.get("fragment")
            if integer and frag is not None and not _INTEGER_OUTPUT.search(frag.text):
                self.preparer.warnings.append(GraphWarning(
                    f"pass '{p.name}' renders into {', '.join(integer)} but program "
                    f"'{frag.program}' writes no integer output (out ivec4/uvec4): GL leaves "
                    f"the values undefined", p.loc))
            self._apply_overrides(pp)
            key = (id(pp.cp), q.quad_normals, aspect)
            vao = self._quad_vaos.get(key)
            if vao is None:
                vao = self.tri.vertex_array(pp.cp.program, pp.cp.attributes, q.quad_normals,
                                            aspect)
                self._quad_vaos[key] = vao
            draws.append(_Draw(pp, vao, pp.state, (pp.state.colour_mask, pp.state.depth_mask),
                               self.tri.mode))
        return draws

    # ------------------------------------------------------------------
    # scenes
    # ------------------------------------------------------------------
    def _prepare_scene(self, scene: Scene) -> None:
        # The old scene's objects go after the new ones are made, so programs
        # both use stay compiled.
        old = (self._meshes, self._scene_prepared, self._scene_vaos)
        self._meshes, self._scene_prepared, self._scene_vaos = [], [], []
        self._scene_ref = self._scene_key = None
        try:
            self._prepare_scene_draws(scene)
        except BaseException:
            # Nothing half-made may be drawn: the next render prepares again.
            self._release_scene()
            raise
        finally:
            self._release_scene_objects(*old)

    def _prepare_scene_draws(self, scene: Scene) -> None:
        self._meshes = [MeshBuffers(self.ctx, self.tracker, m) for m in scene.meshes]
        cache: dict[tuple, list[PreparedPass]] = {}
        vaos: dict[tuple, moderngl.VertexArray] = {}
        for rec in self.records:
            p = rec.node
            if p.kind != "render_scene":
                continue
            rec.draws = []
            sp = p.payload
            if not sp.visibility_mask or not (sp.first_render_queue <= RENDER_QUEUE_MAIN
                                              <= sp.last_render_queue):
                continue
            target = (p.target_texture.width, p.target_texture.height)
            has_depth = any(v.surface.is_depth for v in p.reads)
            n = len(p.target_texture.surfaces)
            full = (1 << n) - 1
            defines = ({"COMPOSITOR_MRT_MASK": str(p.mrt_mask)}
                       if n > 1 and p.mrt_mask != full else None)
            for mi, mesh in enumerate(scene.meshes):
                material = self._scene_material(scene, mesh.name, mesh.material, p)
                geometry = self._geometry("scene", p)
                key = (material, sp.scheme, p.mrt_mask if defines else -1, target, has_depth,
                       geometry)
                passes = cache.get(key)
                if passes is None:
                    passes = []
                    for rp in sp.materials.passes(material):
                        pp = self.preparer.prepare(rp, geometry, target,
                                                   has_depth,
                                                   self._unit_textures(rp), defines)
                        self._scene_prepared.append(pp)
                        self._apply_overrides(pp)
                        passes.append(pp)
                    cache[key] = passes
                for pp in passes:
                    vkey = (mi, id(pp.cp))
                    vao = vaos.get(vkey)
                    if vao is None:
                        vao = self._meshes[mi].vertex_array(pp.cp.program, pp.cp.attributes)
                        vaos[vkey] = vao
                        self._scene_vaos.append(vao)
                    rec.draws.append(_Draw(pp, vao, pp.state,
                                           (pp.state.colour_mask, pp.state.depth_mask)))
        self._scene_ref = weakref.ref(scene)
        self._scene_key = _scene_key(scene)

    def _geometry(self, kind: str, p: PassNode) -> str:
        """``scene``/``quad``, with ``/flip`` for a target stored top row first
        (OGRE's convention: every render target but the output)."""
        return f"{kind}/flip" if self.ogre_v and not p.target_texture.is_output else kind

    def _scene_material(self, scene: Scene, mesh: str, name: str, p: PassNode) -> str:
        # The front end's resolver knows the materials (frontend/scene.py).
        material, warning = p.payload.materials.for_mesh(scene.name, mesh, name)
        if warning is not None and warning not in self.scene_warnings:
            self.scene_warnings.append(warning)
        return material

    def _release_scene_objects(self, meshes, prepared, vaos) -> None:
        for vao in vaos:
            self.tracker.release(vao)
        for pp in prepared:
            self.preparer.release(pp)
        for m in meshes:
            m.release()

    def _release_scene(self) -> None:
        self._release_scene_objects(self._meshes, self._scene_prepared, self._scene_vaos)
        self._meshes, self._scene_prepared, self._scene_vaos = [], [], []
        for rec in self.records if hasattr(self, "records") else []:
            if rec.node.kind == "render_scene":
                rec.draws = []
        self._scene_ref = None
        self._scene_key = None

    # ------------------------------------------------------------------
    # parameters
    # ------------------------------------------------------------------
    def _all_prepared(self) -> list[PreparedPass]:
        return self._prepared + self._scene_prepared

    def param_names(self) -> list[str]:
        names = set()
        for pp in self._all_prepared():
            for n in pp.params:
                names.add(n)
                names.add(f"{pp.material}:{n}")
        return sorted(names)

    def set_param(self, name: str, value) -> None:
        material, _, uniform = name.rpartition(":")
        hits = [pp for pp in self._all_prepared() if uniform in pp.params
                and (not material or pp.material == material)]
        if not hits:
            from compositor.graph.lookup import suggest
            known = self.param_names()
            raise GraphError(f"unknown parameter '{name}'{suggest(name, known)}; the graph's "
                             f"materials set: {', '.join(known) or 'no parameters'}")
        for pp in hits:
            pp.set_param(uniform, value)
        self._overrides[(material, uniform)] = value

    def _apply_overrides(self, pp: PreparedPass) -> None:
        for (material, uniform), value in self._overrides.items():
            if uniform in pp.params and (not material or material == pp.material):
                pp.set_param(uniform, value)

    # ------------------------------------------------------------------
    # running
    # ------------------------------------------------------------------
    def render(self, scene: Scene | None = None, camera: Camera | None = None,
               time_s: float | None = None, finish: bool = True):
        """Run one frame; returns a :class:`~compositor.gl.frame.Frame`."""
        from compositor.gl.frame import Frame
        if self._released:
            raise GraphError("this graph was released")
        scene = scene if scene is not None else _EMPTY_SCENE
        camera = camera or scene.camera
        if self._scene_ref is None or self._scene_ref() is not scene \
                or self._scene_key != _scene_key(scene):
            self._prepare_scene(scene)
        now = time.perf_counter()
        frame_time = 0.0 if self._last_frame_t is None else now - self._last_frame_t
        self._last_frame_t = now
        fv = FrameValues(camera, time=(now - self._t0) if time_s is None else float(time_s),
                         frame_time=frame_time, light=getattr(scene, "light", None),
                         ambient=tuple(getattr(scene, "ambient", (0.2, 0.2, 0.2))))
        self._background = tuple(scene.background)
        self._auto_values = self.autos.compute(fv)
        if self.tri.ray_buffers:
            self.tri.update_rays(camera)
        self._state = None
        screen = self._fbos.get(("screen",))
        if screen is not None:
            screen.masks = None
            # A window's framebuffer is as large as the window; draw into the
            # graph's size (the caller rebuilds the graph when the window resizes).
            self._screen.viewport = (0, 0, *self.graph.size)
        first = self.frame_number == 0
        records = self.records if first else [r for r in self.records
                                              if not r.node.only_initial]
        t_start = time.perf_counter()
        self._run(records)
        if finish or self.timing != "off":
            self.ctx.finish()
        frame_ms = (time.perf_counter() - t_start) * 1e3
        self.ctx.clear_samplers(0, self.glctx.limits.max_texture_units)
        self.glctx.go_home()
        frame = Frame(self, self.frame_number, records, frame_ms)
        self.frame_number += 1
        return frame

    def _run(self, records: list[_Record]) -> None:
        perf = time.perf_counter
        cpu, gpu = self._cpu, self._gpu
        index = {id(r): i for i, r in enumerate(self.records)} if len(records) != len(
            self.records) else None
        mode = self.timing
        finish = self.ctx.finish
        if mode == "fenced":
            finish()
        for k, r in enumerate(records):
            i = k if index is None else index[id(r)]
            if mode == "query":
                q = r.query
                t0 = perf()
                with q:         # Query's own begin/end, no private mglo call
                    r.run()
                cpu[i] = perf() - t0
            elif mode == "fenced":
                t0 = perf()
                r.run()
                t1 = perf()
                finish()
                cpu[i] = t1 - t0
                gpu[i] = perf() - t0
            else:
                t0 = perf()
                r.run()
                cpu[i] = perf() - t0
        if mode == "query":
            for k, r in enumerate(records):
                i = k if index is None else index[id(r)]
                gpu[i] = r.query.elapsed / 1e9

    # ------------------------------------------------------------------
    def release(self) -> None:
        if self._released:
            return
        self._released = True
        self.glctx.go_home()
        self._release_scene()
        for vao in self._quad_vaos.values():
            self.tracker.release(vao)
        self._quad_vaos.clear()
        for pp in self._prepared:
            self.preparer.release(pp)
        self._prepared = []
        for f in self._fbos.values():
            if f.owned:
                self.tracker.release(f.fbo)
        self._fbos.clear()
        for ci in self._images:
            self.caches.images.release(ci)
        self._images = []
        if hasattr(self, "tri"):
            self.tri.release()
        for obj in self._owned:
            self.tracker.release(obj)
        self._owned = []
        for r in getattr(self, "records", []):
            if r.query is not None:
                self.caches.give_query(r.query)
                r.query = None
        self.caches.pool.release(self)
        self.records = []


def uses_ogre_convention(graph: RenderGraph, catalog: Catalog) -> bool:
    """Whether the graph runs in OGRE's v convention, where v = 0 is the top
    row of images and of render targets (OGRE's GL render systems render into
    textures upside down): true when some full-screen pass's vertex program
    reads the quad's ``vertex``, is not one of the project's own shaders
    (``shaders/`` of the package) and does not declare
    ``#pragma compositor_convention(gl)`` (the project's quad programs declare
    it, so copies of them elsewhere keep GL's convention too). OGRE's own quad
    programs, and any written for OGRE, run unchanged and see what OGRE gives
    them.

    In OGRE's convention every render target except the output is stored top
    row first: passes into them get a projection with y negated and their
    culling swapped, as OGRE's GL3+ does, and quads are OGRE's (corners at
    +-1, ``uv0`` with v = 0 at the top). In GL's convention (v = 0 at the
    bottom row) the quad is one full-screen triangle, which measures faster."""
    from compositor.resource_groups import data_root
    own = (data_root() / "shaders").resolve()
    for p in graph.live_passes:
        if p.kind != "render_quad":
            continue
        for rp in p.payload.passes:
            prog = rp.programs.get("vertex")
            if prog is None:
                continue
            try:
                rf = catalog.find_file(prog.source, prog.group, prog.defn.loc,
                                       what="program source")
                text = rf.read_text()
            except (CompositorError, OSError, UnicodeDecodeError):
                continue
            if rf.path is not None and own in rf.path.resolve().parents:
                continue                 # the project's own shaders: GL's convention
            code = _COMMENTS.sub(" ", text)
            if _DECLARES_VERTEX.search(code) and not _GL_PRAGMA.search(code):
                return True
    return False


_COMMENTS = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
_DECLARES_VERTEX = re.compile(r"\b(?:in|attribute)\s+(?:(?:highp|mediump|lowp)\s+)?"
                              r"vec[234]\s+vertex\b")
_GL_PRAGMA = re.compile(r"^[ \t]*#[ \t]*pragma[ \t]+compositor_convention[ \t]*\([ \t]*gl"
                        r"[ \t]*\)", re.M)


def _scene_key(scene: Scene) -> tuple:
    """Changes when meshes are added, removed, replaced or re-materialed."""
    return tuple((id(m), id(m.vertices), m.material) for m in scene.meshes)


_EMPTY_SCENE = Scene("empty")


#: A fragment output of integer type, which an integer target needs.
_INTEGER_OUTPUT = re.compile(r"\bout\s+(?:(?:highp|mediump|lowp|flat)\s+)*"
                             r"(?:[iu]vec[234]|u?int)\b")


def _is_integer(storage: str) -> bool:
    """Integer textures must be sampled with nearest filtering."""
    if storage.startswith("depth"):
        return False
    _, dtype, _ = texture_args(storage)
    return dtype[0] in "ui"
