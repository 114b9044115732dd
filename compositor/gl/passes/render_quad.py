"""``render_quad``: one full-screen draw per pass of the material (OGRE's
quad or one triangle, see :mod:`compositor.gl.geometry`), with the
material pass's render state."""
from __future__ import annotations

import re

import moderngl

from compositor.gl import renderstate
from compositor.gl.formats import is_integer_storage
from compositor.gl.passes.context import PassContext
from compositor.gl.passes.draw import draw_run
from compositor.gl.passes.registry import Draw, Record, register
from compositor.gl.prepare import PreparedPass
from compositor.graph.model import GraphWarning, PassNode

#: A fragment output of integer type, which an integer target needs.
_INTEGER_OUTPUT = re.compile(r"\bout\s+(?:(?:highp|mediump|lowp|flat)\s+)*"
                             r"(?:[iu]vec[234]|u?int)\b")


def record_render_quad(p: PassNode, pc: PassContext) -> Record:
    f, _, depth = pc.framebuffers.for_pass(p)
    rec = Record(p, lambda: None)
    rec.draws = _quad_draws(p, pc, depth is not None)
    rec.run = draw_run(f, rec, pc)
    return rec


def _quad_draws(p: PassNode, pc: PassContext, has_depth: bool) -> list[Draw]:
    target = (p.target_texture.width, p.target_texture.height)
    aspect = target[0] / target[1]
    draws = []
    integer = [s.format.name for s in p.target_texture.surfaces
               if is_integer_storage(s.desc.storage)]
    q = p.payload
    stencil = renderstate.stencil_state(q.stencil) if q.stencil is not None else None
    for rp in q.passes:
        pp = pc.preparer.prepare(rp, pc.geometry("quad", p), target, has_depth,
                                 pc.unit_textures(rp))
        pc.keep(pp)
        frag = pp.cp.stages.get("fragment")
        if integer and frag is not None and not _INTEGER_OUTPUT.search(frag.text):
            pc.preparer.warnings.append(GraphWarning(
                f"pass '{p.name}' renders into {', '.join(integer)} but program "
                f"'{frag.program}' writes no integer output (out ivec4/uvec4): GL leaves "
                f"the values undefined", p.loc))
        state = renderstate.with_stencil(pp.state, stencil)
        d = Draw(pp, _quad_vao(pc, pp, q.quad_normals, aspect), state,
                 (state.colour_mask, state.depth_mask), pc.quad.mode)
        # a vertex array names its program: a specialised program's new
        # variant (set_param) needs its own
        pp.on_swap.append(lambda d=d, pp=pp: setattr(
            d, "vao", _quad_vao(pc, pp, q.quad_normals, aspect)))
        draws.append(d)
    return draws


def _quad_vao(pc: PassContext, pp: PreparedPass, normals: str,
              aspect: float) -> moderngl.VertexArray:
    # keyed by the program object, not its id: a variant given back to the
    # cache may be freed, and a new one must not find its vertex array
    key = (pp.cp, normals, aspect)
    vao = pc.quad_vaos.get(key)
    if vao is None:
        vao = pc.quad.vertex_array(pp.cp.program, pp.cp.attributes, normals, aspect)
        pc.quad_vaos[key] = vao
    return vao


register("render_quad", record_render_quad)
