"""The closure that issues a render pass's draws, shared by the draw passes.

Per draw it applies only the render state that differs from the previous
draw, sets write masks when they change, writes the pass's constant uniforms
only when another pass last wrote its program's, the per-frame auto
constants once a frame per program and pass, binds the samplers and draws.
"""
from __future__ import annotations

from typing import Callable

from compositor.gl import renderstate
from compositor.gl.framebuffers import Fbo
from compositor.gl.passes.context import PassContext
from compositor.gl.passes.registry import Record


def draw_run(f: Fbo, rec: Record, pc: PassContext) -> Callable[[], None]:
    fs = pc.frame
    ctx = pc.ctx
    apply = renderstate.apply
    raw = pc.glctx.raw
    fbo = f.fbo

    def run() -> None:
        fbo.use()
        values = fs.auto_values
        fnum = fs.frame_number
        for d in rec.draws:
            state = d.state
            if fs.state is not state:
                apply(ctx, state, fs.state, raw)
                fs.state = state
            if f.masks != d.masks:
                f.set_masks(d.masks)
                # moderngl (5.13) applies a colour mask set on the bound
                # framebuffer only at its next use()
                fbo.use()
            d.pp.bind(values, fnum)
            d.vao.render(d.mode)
    return run
