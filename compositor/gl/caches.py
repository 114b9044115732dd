"""GL objects shared by every graph of one context: programs, images, pools.

One :class:`GLCaches` per :class:`~compositor.gl.context.GLContext` (the
:class:`compositor.Resources` facade makes it). Rebuilding a graph reuses
its compiled programs, uploaded images and pooled render targets; global
scope textures live here so every chain sees the same ones.
"""
from __future__ import annotations

import moderngl

from compositor.gl.context import GLContext
from compositor.gl.formats import create_texture
from compositor.gl.programs import ProgramCache
from compositor.gl.textures import ImageCache
from compositor.graph.model import TextureDesc
from compositor.graph.pool import TexturePool


class GLCaches:
    def __init__(self, glctx: GLContext) -> None:
        self.glctx = glctx
        ctx, tracker = glctx.ctx, glctx.tracker
        self.programs = ProgramCache(ctx, tracker)
        self.images = ImageCache(ctx, tracker)
        self.pool: TexturePool[moderngl.Texture] = TexturePool(
            create=lambda d: tracker.add("texture", create_texture(ctx, d, glctx.raw),
                                         d.nbytes),
            destroy=tracker.release)
        self._globals: dict[tuple, moderngl.Texture] = {}
        # moderngl 5.13 cannot delete a query object, so queries are recycled
        # between graphs instead of made per graph (they live with the context).
        self._free_queries: list[moderngl.Query] = []

    def take_query(self) -> moderngl.Query:
        if self._free_queries:
            return self._free_queries.pop()
        return self.glctx.tracker.add("query", self.glctx.ctx.query(time=True))

    def give_query(self, q: moderngl.Query) -> None:
        self._free_queries.append(q)

    def global_texture(self, key: str, index: int, desc: TextureDesc) -> moderngl.Texture:
        """The texture of a global_scope surface (made on first use, kept)."""
        k = (key, index, desc)
        tex = self._globals.get(k)
        if tex is None:
            tex = self.glctx.tracker.add("texture",
                                         create_texture(self.glctx.ctx, desc, self.glctx.raw),
                                         desc.nbytes)
            self._globals[k] = tex
        return tex

    def release(self) -> None:
        self.programs.clear()
        self.images.clear()
        self.pool.trim(everything=True)
        for tex in self._globals.values():
            self.glctx.tracker.release(tex)
        self._globals.clear()
