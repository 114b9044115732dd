"""The textures and framebuffers one made-ready graph renders into.

:class:`Framebuffers` leases one pooled texture per slot of the graph (a
global_scope surface gets the context's shared texture instead), makes the
output texture when the chain renders offscreen, and makes each framebuffer
once: passes that render into the same textures share one. Which versions a
pass attaches is :meth:`Framebuffers.attachments`: the needed surfaces it
writes, and the depth surface it tests against or writes.

An MRT surface that no later pass reads is not allocated; its framebuffer
slot is left empty (the fragment output at that location is discarded), or,
on a GL without the raw entry point to detach it, given a counted texture of
its own.

In OGRE's convention (``flip_output``) the output texture's framebuffers are
made with GL_MESA_framebuffer_flip_y: OGRE draws its output into a window,
which Mesa stores and rasterises from the top row, so the output here is too,
or ties such as ASCII's ``mod(uv, tile)`` at texel boundaries round the other
way. :attr:`Framebuffers.output_top_first` says whether it is (False on a GL
without the extension); GL's coordinates are unchanged.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Hashable

import moderngl

from compositor.errors import GraphError
from compositor.gl.caches import GLCaches
from compositor.gl.context import GLContext
from compositor.gl.formats import DepthStencilTexture, create_texture
from compositor.graph.model import (DEPTH, PassNode, Persistence, RenderGraph, Segment,
                                    TextureDesc, Version)


@dataclass(eq=False)
class Fbo:
    """A framebuffer and the write masks last set on it (moderngl applies
    colour/depth masks per framebuffer)."""

    fbo: moderngl.Framebuffer
    #: None: not known (set on first use; a window's framebuffer may have
    #: been left with any masks by other code between frames).
    masks: tuple | None = None
    owned: bool = True
    attachments: int = 1
    #: It has a depth-stencil attachment (stencil passes, ``clear`` of stencil).
    stencil: bool = False

    def set_masks(self, masks: tuple) -> None:
        if self.masks != masks:
            # moderngl wants one RGBA mask per colour attachment of an MRT.
            colour = masks[0] if self.attachments <= 1 else (masks[0],) * self.attachments
            if self.attachments:
                self.fbo.color_mask = colour
            self.fbo.depth_mask = masks[1]
            self.masks = masks


Attachments = tuple[list["Version | None"], "Version | None"]


class Framebuffers:
    """Slot textures, the output texture and the framebuffer cache of one graph.

    ``owner`` holds the pool lease (the executor, which the API commits after
    a rebuild); ``borrow_from`` is the owner being replaced, whose textures are
    taken first."""

    def __init__(self, glctx: GLContext, graph: RenderGraph, caches: GLCaches,
                 screen: moderngl.Framebuffer | None, owner: Hashable,
                 borrow_from: Hashable | None = None, flip_output: bool = False) -> None:
        self.glctx = glctx
        self.ctx = glctx.ctx
        self.graph = graph
        self.caches = caches
        self.tracker = glctx.tracker
        #: The window's (or caller's) framebuffer the output goes to, if any.
        self.screen = screen
        self._owner = owner
        self._fbos: dict[tuple, Fbo] = {}
        self._owned: list = []
        self.slot_textures: list[moderngl.Texture | None] = [None] * len(graph.slots)
        self.output_texture: moderngl.Texture | None = None
        self.output_depth: moderngl.Texture | None = None
        #: Store the output texture top row first, as a window (OGRE's convention).
        self.flip_output = flip_output
        #: The output texture is stored top row first (its framebuffers flip y).
        self.output_top_first = False
        #: Slot -> the slot whose texture it has while :attr:`swapped` (the
        #: graph's swaps, both ways: a history and the surface copied into it
        #: trade textures every frame).
        self._partner: dict[int, int] = {}
        #: Source slot -> its history's: between frames (read back) a source's
        #: content is in the texture its history has taken at frame end.
        self._handed: dict[int, int] = {}
        for w in graph.swaps:
            a, b = w.slots
            self._partner[a], self._partner[b] = b, a
            self._handed[a] = b
        #: Odd frames of a graph with swaps: each swapped slot has its partner's texture.
        self.swapped = False
        try:
            self._lease(borrow_from)
        except BaseException:
            self.release()
            raise

    def own(self, kind: str, obj, nbytes: int = 0):
        """Count ``obj`` and release it with the graph."""
        self.tracker.add(kind, obj, nbytes)
        self._owned.append(obj)
        return obj

    def _lease(self, borrow_from: Hashable | None) -> None:
        g = self.graph
        global_slot: dict[int, tuple[str, int]] = {}
        for s in g.surfaces:
            if s.persistence is Persistence.GLOBAL_SCOPE and s.segments:
                global_slot[s.segments[0].slot] = (s.texture.key, s.index)
        pooled = [i for i in range(len(g.slots)) if i not in global_slot]
        leased = self.caches.pool.acquire(self._owner, [g.slots[i] for i in pooled],
                                          borrow_from=borrow_from)
        for i, tex in zip(pooled, leased):
            self.slot_textures[i] = tex
        for i, (key, index) in global_slot.items():
            self.slot_textures[i] = self.caches.global_texture(key, index, g.slots[i])
        out = g.output.surfaces[0]
        if self.screen is None:
            self.output_texture = self.own("texture", create_texture(self.ctx, out.desc),
                                           out.desc.nbytes)
            if g.output.depth is not None and g.output.depth.needed:
                d = g.output.depth.desc
                self.output_depth = self.own("texture", create_texture(self.ctx, d, self.glctx.raw),
                                             d.nbytes)

    # ------------------------------------------------------------------
    def texture_of(self, v: Version) -> moderngl.Texture | None:
        """The physical texture a version lives in (None: not allocated)."""
        s = v.surface
        if s.texture.is_output:
            return self.output_depth if s.index == DEPTH else self.output_texture
        if v.segment is None or v.segment.slot < 0:
            return None
        return self.slot_textures[self._physical(v.segment.slot)]

    def segment_texture(self, seg: Segment) -> moderngl.Texture | None:
        """The physical texture of a segment as the last frame left it (the
        output's own for the output)."""
        if seg.surface.texture.is_output:
            return self.output_depth if seg.surface.is_depth else self.output_texture
        if seg.slot < 0:
            return None
        return self.slot_textures[self._physical(self._handed.get(seg.slot, seg.slot))]

    def _physical(self, slot: int) -> int:
        return self._partner.get(slot, slot) if self.swapped else slot

    def swaps_slot(self, v: Version) -> bool:
        """Whether ``v`` lives in a slot whose texture changes with :attr:`swapped`."""
        return v.segment is not None and v.segment.slot in self._partner

    @staticmethod
    def attachments(p: PassNode) -> Attachments:
        """The colour versions a pass renders into (None: slot left empty)
        and the depth version it tests against or writes."""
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

    def for_pass(self, p: PassNode) -> tuple[Fbo, list[Version | None], Version | None]:
        """The framebuffer ``p`` renders into, with its attachments; a GL that
        cannot make it is a GraphError naming the pass and the memory used."""
        colour, depth = self.attachments(p)
        try:
            fbo = self.framebuffer(colour, depth, p.target_texture.is_output)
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
        return fbo, colour, depth

    def framebuffer(self, colour: list[Version | None], depth: Version | None,
                    to_output: bool) -> Fbo:
        if to_output and self.screen is not None:
            key = ("screen",)
            if key not in self._fbos:
                self._fbos[key] = Fbo(self.screen, owned=False)
            return self._fbos[key]
        texs = [self.texture_of(v) if v is not None else None for v in colour]
        while texs and texs[-1] is None:
            texs.pop()
        dtex = self.texture_of(depth) if depth is not None else None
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
                desc = _hole_desc(colour[i])
                texs[i] = self.own("texture", create_texture(self.ctx, desc), desc.nbytes)
                scratch.append(i)
        attach = [t if t is not None else present for t in texs]
        stencil = isinstance(dtex, DepthStencilTexture)
        fbo = self.ctx.framebuffer(color_attachments=attach,
                                   depth_attachment=None if stencil else dtex)
        self.tracker.add("framebuffer", fbo)
        if stencil and not self.glctx.raw.attach_depth_stencil(fbo.glo, dtex.glo):
            raise RuntimeError("framebuffer incomplete with a depth-stencil attachment")
        if holes and not scratch:
            for i in holes:
                if not self.glctx.raw.detach_colour(fbo.glo, i):
                    raise RuntimeError("framebuffer incomplete after leaving an MRT slot empty")
        if to_output and self.flip_output:
            self.output_top_first = self.glctx.raw.flip_y(fbo.glo)
        entry = Fbo(fbo, attachments=len(attach), stencil=stencil)
        self._fbos[key] = entry
        return entry

    def begin_frame(self) -> None:
        """A window's framebuffer may have been used by other code since the
        last frame: its masks are unknown, and it is as large as the window
        (the caller rebuilds the graph when the window resizes)."""
        screen = self._fbos.get(("screen",))
        if screen is not None:
            screen.masks = None
            self.screen.viewport = (0, 0, *self.graph.size)

    def release(self) -> None:
        for f in self._fbos.values():
            if f.owned:
                self.tracker.release(f.fbo)
        self._fbos.clear()
        for obj in self._owned:
            self.tracker.release(obj)
        self._owned = []
        self.caches.pool.release(self._owner)


def _hole_desc(v: Version | None) -> TextureDesc:
    assert v is not None
    return v.surface.desc
