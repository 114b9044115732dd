"""``clear``: clears the surfaces it writes that are needed (colour, depth),
to the pass's values, or to the scene's background (``colour_value auto``
and the plain scene's clear); ``buffers stencil`` clears the stencil of a
target with a depth-stencil buffer (one with stencil passes) to
``stencil_value``."""
from __future__ import annotations

from compositor.gl.passes.context import PassContext
from compositor.gl.passes.registry import Record, register
from compositor.graph.model import PassNode

_NO_COLOUR = (False, False, False, False)


def record_clear(p: PassNode, pc: PassContext) -> Record:
    f, colour, depth = pc.framebuffers.for_pass(p)
    c = p.payload
    has_colour = "colour" in c.buffers and (any(v is not None for v in colour)
                                                 or p.target_texture.is_output)
    has_depth = "depth" in c.buffers and (depth is not None
                                                or (p.target_texture.is_output
                                                    and pc.framebuffers.screen is not None))
    masks = ((True,) * 4 if has_colour else _NO_COLOUR, has_depth)
    fixed = c.colour
    d = 1.0 if c.depth is None else float(c.depth)
    fbo = f.fbo
    fs = pc.frame
    raw = pc.glctx.raw
    stencil = "stencil" in c.buffers and f.stencil
    value = int(c.stencil or 0)

    def run() -> None:
        f.set_masks(masks)
        c = fixed if fixed is not None else fs.background
        fbo.clear(c[0], c[1], c[2], c[3], depth=d)
        if stencil:
            fbo.use()
            raw.stencil_mask(0xFFFFFFFF)
            raw.clear_stencil(value)
            raw.clear(0x0400)            # GL_STENCIL_BUFFER_BIT
            fs.state = None              # the stencil write mask is not what it was
    return Record(p, run)


register("clear", record_clear)
