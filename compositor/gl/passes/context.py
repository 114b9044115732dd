"""What a pass recorder is given: the graph's GL services and the frame state.

A :class:`PassContext` is made once per made-ready graph; recorders take
from it what they need (framebuffers, the preparer, the full-screen quad,
image textures for texture units) and give it what must be released with
the graph (:meth:`PassContext.keep` for prepared material passes,
:meth:`PassContext.on_release` for anything else). :class:`FrameState` is
what the records' closures read each frame, set by the executor before the
frame runs.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable

import moderngl

from compositor.gl.caches import GLCaches
from compositor.gl.context import GLContext
from compositor.errors import GraphError
from compositor.gl.formats import DEPTH_STENCIL, is_integer_storage
from compositor.gl.framebuffers import Framebuffers
from compositor.gl.geometry import FullScreenQuad, FullScreenTriangle
from compositor.gl.overrides import ParamOverrides
from compositor.gl.prepare import PreparedPass, Preparer, UnitTexture
from compositor.gl.renderstate import RenderState
from compositor.gl.textures import cube_face_files
from compositor.frontend.catalog import Catalog
from compositor.frontend.payloads import ResolvedPass
from compositor.graph.model import PassNode, RenderGraph

if TYPE_CHECKING:
    from compositor.gl.scenedraws import SceneDraws


@dataclass(eq=False)
class FrameState:
    """Per-frame values the records' closures read (one object, so a closure
    reads one attribute instead of reaching into the executor)."""

    frame_number: int = 0
    #: Bytes of each per-frame auto constant (see prepare.AutoTable).
    auto_values: list[bytes] = field(default_factory=list)
    #: The scene's background colour (clears with ``colour_value auto``).
    background: tuple = (0.5, 0.5, 0.5, 1.0)
    #: The render state GL holds now (None: unknown, set all at the next draw).
    state: RenderState | None = None


class PassContext:
    def __init__(self, glctx: GLContext, graph: RenderGraph, catalog: Catalog,
                 caches: GLCaches, preparer: Preparer, framebuffers: Framebuffers,
                 overrides: ParamOverrides, frame: FrameState,
                 quad: FullScreenQuad | FullScreenTriangle, ogre_v: bool,
                 scene: "SceneDraws") -> None:
        self.glctx = glctx
        self.ctx: moderngl.Context = glctx.ctx
        self.graph = graph
        self.catalog = catalog
        self.caches = caches
        self.tracker = glctx.tracker
        self.preparer = preparer
        self.framebuffers = framebuffers
        self.overrides = overrides
        self.frame = frame
        #: The full-screen geometry of render_quad passes (OGRE's quad in
        #: OGRE's v convention, else one triangle).
        self.quad = quad
        #: Whether render targets are stored top row first (OGRE's convention).
        self.ogre_v = ogre_v
        #: The scene draws of render_scene passes (prepared per scene).
        self.scene = scene
        #: Material passes prepared for the graph's records (not the scene's).
        self.prepared: list[PreparedPass] = []
        #: Vertex arrays of the full-screen geometry, by (program, normals, aspect).
        self.quad_vaos: dict[tuple, moderngl.VertexArray] = {}
        self._images: list = []
        self._on_release: list[Callable[[], None]] = []
        self.null_texture = framebuffers.own("texture", self.ctx.texture((1, 1), 4, bytes(4)), 4)

    def geometry(self, kind: str, p: PassNode) -> str:
        """``scene``/``quad``, with ``/flip`` for a target stored top row first
        (OGRE's convention: every render target but the output)."""
        return f"{kind}/flip" if self.ogre_v and not p.target_texture.is_output else kind

    def keep(self, pp: PreparedPass) -> PreparedPass:
        """A prepared pass of a record: released with the graph, and given the
        parameter overrides set so far."""
        self.prepared.append(pp)
        self.overrides.apply(pp)
        return pp

    def on_release(self, fn: Callable[[], None]) -> None:
        self._on_release.append(fn)

    def unit_textures(self, rp: ResolvedPass) -> list[UnitTexture | None]:
        """What each texture unit of a material pass binds: a graph surface's
        texture (None when it was never allocated), an image file's, or a 1x1
        black texture for a unit with nothing to sample."""
        units: list[UnitTexture | None] = []
        for u in rp.units:
            if u.kind == "surface" and u.version is not None:
                tex = self.framebuffers.texture_of(u.version)
                s = u.version.surface
                if s.desc.storage == DEPTH_STENCIL:
                    raise GraphError(f"texture unit {u.unit} of material '{rp.material.name}' "
                                     f"samples '{s.name}', a depth-stencil buffer (its target "
                                     f"has stencil passes), which is not sampled here", u.loc)
                integer = is_integer_storage(s.desc.storage)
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
                units.append(UnitTexture(self.null_texture, (1, 1)))
        return units

    def release(self) -> None:
        for fn in reversed(self._on_release):
            fn()
        self._on_release = []
        for vao in self.quad_vaos.values():
            self.tracker.release(vao)
        self.quad_vaos.clear()
        for pp in self.prepared:
            self.preparer.release(pp)
        self.prepared = []
        for ci in self._images:
            self.caches.images.release(ci)
        self._images = []
