"""The executor: a render graph made ready on a GL context, and run.

Making ready (:class:`Executor`'s constructor) does all the work that can be
done once, each job in its own module:

- :mod:`~compositor.gl.framebuffers`: one pooled texture leased per slot of
  the graph, the output texture, every framebuffer;
- :mod:`~compositor.gl.passes`: one record per live pass, made by the
  recorder registered for the pass's kind (``clear``, ``render_scene``,
  ``render_quad``, ``compute``, ``stencil``, or any a module registers),
  which compiles programs, resolves uniforms, packs constants, makes
  samplers and vertex arrays;
- :mod:`~compositor.gl.scenedraws`: the draws of ``render_scene`` passes,
  made the first time a scene is rendered and again when it changes (with
  the G-buffer's ``COMPOSITOR_MRT_MASK`` specialisation);
- :mod:`~compositor.gl.timing`: the three timing modes around each record;
- :mod:`~compositor.gl.overrides`: ``set_param`` values.

A frame is then a flat list of prebuilt closures, one per live pass; the
executor sets the frame's values (auto constants, background), runs them
in order and hands back a :class:`~compositor.gl.frame.Frame`.
"""
from __future__ import annotations

import time
from typing import Callable

import moderngl
import numpy as np

from compositor.errors import GraphError
from compositor.gl import renderstate
from compositor.gl.autoparams import FrameValues
from compositor.gl.caches import GLCaches
from compositor.gl.context import GLContext
from compositor.gl.convention import uses_ogre_convention
from compositor.gl.frame import Frame
from compositor.gl.framebuffers import Framebuffers
from compositor.gl.geometry import FullScreenQuad, FullScreenTriangle
from compositor.gl.overrides import ParamOverrides
from compositor.gl.passes import Record, recorder_for
from compositor.gl.passes.context import FrameState, PassContext
from compositor.gl.prepare import AutoTable, PreparedPass, Preparer
from compositor.gl.readback import read_framebuffer, read_texture
from compositor.gl.scenedraws import SceneDraws
from compositor.gl.timing import PassTimer, choose_mode
from compositor.frontend.catalog import Catalog
from compositor.graph.model import PassNode, RenderGraph, Segment
from compositor.scene.camera import Camera
from compositor.scene.model import Scene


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
        self.preparer = Preparer(self.ctx, glctx.raw, catalog, caches.programs, self.tracker,
                                 self.autos)
        if target is not None and target.glo != 0 and tuple(target.size) != tuple(graph.size):
            raise GraphError(f"the target framebuffer is {target.size[0]}x{target.size[1]} but "
                             f"the graph was compiled for {graph.size[0]}x{graph.size[1]}")
        self._t0 = time.perf_counter()
        self._last_frame_t: float | None = None
        self._frame = FrameState()
        self._camera: Camera | None = None
        self._released = False
        self.scene = SceneDraws()
        self.records: list[Record] = []
        self._timer: PassTimer | None = None
        self._pc: PassContext | None = None
        self.framebuffers: Framebuffers | None = None
        self.overrides = ParamOverrides(self._all_prepared)
        self.tri: FullScreenQuad | FullScreenTriangle | None = None
        #: Called before each live pass runs (outside its timing), with the
        #: pass and the prepared passes of its draws (a render_quad's material
        #: passes; empty for passes that draw nothing): compositor logic sets
        #: their uniforms there (``PreparedPass.set_uniform``,
        #: :mod:`compositor.logic.attach`).
        self.before_pass: Callable[[PassNode, list[PreparedPass]], None] | None = None
        try:
            self.ogre_v = uses_ogre_convention(graph, catalog)
            # OGRE's output is a window, which Mesa stores and rasterises top
            # row first: the output framebuffer here is made so too
            self.framebuffers = Framebuffers(glctx, graph, caches, target, owner=self,
                                             borrow_from=borrow_from,
                                             flip_output=self.ogre_v)
            self.tri = (FullScreenQuad if self.ogre_v else FullScreenTriangle)(self.ctx,
                                                                              self.tracker)
            self._pc = PassContext(glctx, graph, catalog, caches, self.preparer,
                                   self.framebuffers, self.overrides, self._frame, self.tri,
                                   self.ogre_v, self.scene)
            self.scene.bind(self._pc)
            self.records = [recorder_for(p)(p, self._pc) for p in graph.live_passes]
            #: The records of each parity of a graph with swaps (even frames,
            #: odd frames): a pass touching a swapped surface has a record of
            #: each, made against each assignment of textures to its slots.
            self._parities = (self.records, self._swapped_records())
            everything = self.records + [r for r in self._parities[1] if r not in self.records]
            self._timer = PassTimer(self.timing, self.ctx, everything, caches.take_query)
        except BaseException:
            self.release()
            raise
        glctx.go_home()
        glctx.check(f"making graph '{graph.chain_name}' ready")

    def _swapped_records(self) -> list[Record]:
        """The records of odd frames: where the graph elided a copy into a
        history (:mod:`compositor.graph.elide`), the history and the surface
        copied into it trade textures at every frame's end, so the passes that
        touch either are recorded a second time with the textures traded; the
        others are the same records. Two sets made once, rather than new
        framebuffers and samplers each frame: a frame then only picks its set."""
        fb = self.framebuffers
        if not self.graph.swaps:
            return self.records
        fb.swapped = True
        try:
            return [recorder_for(r.node)(r.node, self._pc) if self._touches_swap(r.node) else r
                    for r in self.records]
        finally:
            fb.swapped = False

    def _touches_swap(self, p: PassNode) -> bool:
        fb = self.framebuffers
        return any(fb.swaps_slot(v) for v in p.reads + p.writes)

    # ------------------------------------------------------------------
    # what a Frame reads (compositor.gl.frame.FrameSource)
    # ------------------------------------------------------------------
    @property
    def frame_number(self) -> int:
        """The number of the next frame (frames rendered so far)."""
        return self._frame.frame_number

    @property
    def camera(self) -> Camera:
        """The camera of the frame being rendered (after it, the last frame's;
        before the first, the default camera)."""
        return self._camera if self._camera is not None else Camera()

    @property
    def released(self) -> bool:
        return self._released

    @property
    def renderer(self) -> str:
        return self.glctx.renderer

    @property
    def output_top_first(self) -> bool:
        """The output texture is stored top row first (OGRE's output, made
        with GL_MESA_framebuffer_flip_y: :mod:`compositor.gl.framebuffers`);
        :meth:`read_output` gives it upright all the same."""
        return self.framebuffers.output_top_first if self.framebuffers else False

    @property
    def slot_textures(self) -> list:
        return self.framebuffers.slot_textures if self.framebuffers else []

    @property
    def scene_warnings(self) -> list[str]:
        """Warnings of the scenes drawn so far (a material no script defines)."""
        return self.scene.warnings

    def read_output(self) -> np.ndarray:
        """The output as it is now, H x W x C float32, top row first."""
        fb = self.framebuffers
        out = self.graph.output.surfaces[0]
        if fb.output_texture is None:
            return read_framebuffer(fb.screen, 4, self.graph.size, self.glctx.raw)
        img = read_texture(fb.output_texture, out.desc.storage, out.format.channels)
        if fb.output_top_first:
            img = np.ascontiguousarray(img[::-1])
        return img

    def segment_texture(self, seg: Segment) -> moderngl.Texture | None:
        """The physical texture a segment of a surface lives in."""
        return self.framebuffers.segment_texture(seg)

    # ------------------------------------------------------------------
    # parameters
    # ------------------------------------------------------------------
    def _all_prepared(self):
        quads = self._pc.prepared if self._pc is not None else []
        return quads + self.scene.prepared

    def param_names(self) -> list[str]:
        return self.overrides.names()

    def set_param(self, name: str, value) -> None:
        self.overrides.set(name, value)

    # ------------------------------------------------------------------
    # running
    # ------------------------------------------------------------------
    def render(self, scene: Scene | None = None, camera: Camera | None = None,
               time_s: float | None = None, finish: bool = True) -> Frame:
        """Run one frame; returns a :class:`~compositor.gl.frame.Frame`."""
        if self._released:
            raise GraphError("this graph was released")
        scene = scene if scene is not None else _EMPTY_SCENE
        camera = camera or scene.camera
        self._camera = camera
        if not self.scene.current(scene):
            self.scene.prepare(scene)
        now = time.perf_counter()
        frame_time = 0.0 if self._last_frame_t is None else now - self._last_frame_t
        self._last_frame_t = now
        fv = FrameValues(camera, time=(now - self._t0) if time_s is None else float(time_s),
                         frame_time=frame_time, light=getattr(scene, "light", None),
                         ambient=tuple(getattr(scene, "ambient", (0.2, 0.2, 0.2))),
                         fog=getattr(scene, "fog", None))
        fs = self._frame
        fs.background = tuple(scene.background)
        fs.auto_values = self.autos.compute(fv)
        if self.tri.ray_buffers:
            self.tri.update_rays(camera)
        fs.state = None
        self.framebuffers.begin_frame()
        number = fs.frame_number
        fbs = self.framebuffers
        mine = self._parities[1 if fbs.swapped else 0]
        records = mine if number == 0 else [r for r in mine if not r.node.only_initial]
        t_start = time.perf_counter()
        hook = self.before_pass
        self._timer.run(records, None if hook is None else
                        (lambda r: hook(r.node, [d.pp for d in r.draws])))
        renderstate.leave(self.ctx, fs.state, self.glctx.raw)
        if finish or self.timing != "off":
            self.ctx.finish()
        frame_ms = (time.perf_counter() - t_start) * 1e3
        self.ctx.clear_samplers(0, self.glctx.limits.max_texture_units)
        self.glctx.go_home()
        if self.graph.swaps:
            # the copies elided: what each source holds is its history's next frame
            fbs.swapped = not fbs.swapped
        frame = Frame(self, number, self._timer.times(records), frame_ms)
        fs.frame_number = number + 1
        return frame

    # ------------------------------------------------------------------
    def release(self) -> None:
        if self._released:
            return
        self._released = True
        self.glctx.go_home()
        self.scene.release()
        if self._pc is not None:
            self._pc.release()
        if self.framebuffers is not None:
            self.framebuffers.release()
        else:
            self.caches.pool.release(self)
        if self.tri is not None:
            self.tri.release()
        if self._timer is not None:
            self._timer.release(self.caches.give_query)
        self.records = []


_EMPTY_SCENE = Scene("empty")
