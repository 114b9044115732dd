"""``stencil``: the stencil test of the passes after it in its target.

OGRE's form: ``pass stencil { check on|off  comp_func F  ref_value N
mask N  fail_op OP  depth_fail_op OP  pass_op OP  two_sided on|off }``. As
OGRE's RSStencilOperation it sets state, not pixels: the draws of the later
passes of the target (up to the next ``pass stencil``) are tested against,
and update, the target's stencil buffer with it. The front end gives those
passes the state (their payload's ``stencil``) and a depth-stencil buffer to their
target, and declares the stencil buffer's reads and writes, so a marking
pass is kept and ordered before the pass its marks limit; the draw
recorders carry the state in each draw's render state
(:func:`compositor.gl.renderstate.with_stencil`), which is applied by
difference. This pass's own record therefore issues no GL call; it stays in
the frame (and its stats) where OGRE's operation is.
"""
from __future__ import annotations

from compositor.errors import GraphError
from compositor.gl.passes.context import PassContext
from compositor.gl.passes.registry import Record, register
from compositor.graph.model import PassNode


def record_stencil(p: PassNode, pc: PassContext) -> Record:
    if p.payload.stencil.check and not pc.glctx.raw.stencil:
        raise GraphError(f"pass '{p.name}': this GL context gives no raw GL stencil entry "
                         f"points, so stencil passes cannot run", p.loc)
    return Record(p, _nothing)


def _nothing() -> None:
    pass


register("stencil", record_stencil)
