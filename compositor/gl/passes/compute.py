"""``compute``: dispatches of the material's compute programs (GL 4.3).

OGRE 1.12's form: ``pass compute { material M  thread_groups X Y Z
input N TEXTURE [MRT] }`` in a compositor target, the material's pass
holding a ``compute_program_ref`` (a ``compute_program`` of GLSL). Each pass
of the material is one ``glDispatchCompute(X, Y, Z)``, with its uniforms set
as a draw's are (``param_named``, ``param_named_auto``). Texture units are
sampled, except those with ``unordered_access_mip N``, which are bound as
images of mip N at the image unit of the same index (OGRE's GL3+ binding),
read and write. A memory barrier follows each dispatch, so later passes
(sampling, framebuffer reads, other dispatches) see its stores.

The target of a compute pass is not rendered into; what it writes is the
images, which the front end declares to the frame graph
(:mod:`compositor.frontend.wire`).
OGRE 1.12's script language has no buffer (SSBO) bindings for compute
programs (its sample makes them in C++), so none are read here.
"""
from __future__ import annotations

from dataclasses import dataclass

import moderngl

from compositor.errors import GraphError
from compositor.gl.passes.context import PassContext
from compositor.gl.passes.registry import Record, register
from compositor.gl.prepare import PreparedPass, UnitTexture
from compositor.frontend.payloads import ComputePass
from compositor.graph.model import PassNode


@dataclass(eq=False)
class _Dispatch:
    pp: PreparedPass
    shader: moderngl.ComputeShader
    #: (image unit, texture, mip level)
    images: list[tuple[int, moderngl.Texture, int]]


def record_compute(p: PassNode, pc: PassContext) -> Record:
    c: ComputePass = p.payload
    groups = check_thread_groups(pc, p, c)
    target = (p.target_texture.width, p.target_texture.height)
    dispatches = []
    for rp in c.passes:
        units = pc.unit_textures(rp)
        images = []
        sampled: list[UnitTexture | None] = []
        for u, ut in zip(rp.units, units):
            if ComputePass.is_image(u):
                if ut is not None and ut.texture is not pc.null_texture:
                    images.append((u.unit, ut.texture, u.defn.unordered_access_mip))
                sampled.append(None)            # an image is not sampled
            else:
                sampled.append(ut)
        pp = pc.keep(pc.preparer.prepare(rp, "quad", target, False, sampled))
        d = _Dispatch(pp, pp.cp.program, images)
        pp.on_swap.append(lambda d=d: setattr(d, "shader", d.pp.cp.program))
        dispatches.append(d)
    fs = pc.frame
    barrier = pc.ctx.memory_barrier
    x, y, z = groups

    def run() -> None:
        values = fs.auto_values
        fnum = fs.frame_number
        for d in dispatches:
            d.pp.bind(values, fnum)
            for unit, tex, level in d.images:
                tex.bind_to_image(unit, read=True, write=True, level=level)
            d.shader.run(x, y, z)
            barrier()
    return Record(p, run)


def check_thread_groups(pc: PassContext, p: PassNode, c: ComputePass) -> tuple[int, int, int]:
    """``thread_groups`` within this GL's GL_MAX_COMPUTE_WORK_GROUP_COUNT."""
    limits = pc.ctx.info.get("GL_MAX_COMPUTE_WORK_GROUP_COUNT") or (65535, 65535, 65535)
    for axis, n, most in zip("XYZ", c.thread_groups, limits):
        if n > most:
            raise GraphError(f"thread_groups {' '.join(map(str, c.thread_groups))}: {axis} is "
                             f"{n}, and this GL dispatches at most {most} groups on {axis} "
                             f"(GL_MAX_COMPUTE_WORK_GROUP_COUNT "
                             f"{' '.join(map(str, limits))})", c.thread_groups_loc or p.loc)
    return tuple(c.thread_groups)


register("compute", record_compute)
