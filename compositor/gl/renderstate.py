"""A material pass's render state as GL state, applied by difference.

Each draw gets a :class:`RenderState` at build time; at run time only what
differs from the previous draw is set (the first draw of a frame sets it
all, since other code may have used the context in between).

OGRE's rules kept here: ``depth_check off`` with ``depth_write on`` still
writes depth (GL stops writing depth when the test is disabled, so the test
stays on with ``always_pass``); ``cull_hardware clockwise`` (the default)
culls clockwise triangles, i.e. back faces of counter-clockwise meshes;
``depth_bias C S`` is ``glPolygonOffset(-S, -C)``. A full-screen quad in a
target without a depth buffer draws with the depth test off.
"""
from __future__ import annotations

from dataclasses import dataclass

import moderngl

from compositor.defs.model import BlendDef, PassDef

_FACTOR = {
    "one": moderngl.ONE, "zero": moderngl.ZERO,
    "dest_colour": moderngl.DST_COLOR, "src_colour": moderngl.SRC_COLOR,
    "one_minus_dest_colour": moderngl.ONE_MINUS_DST_COLOR,
    "one_minus_src_colour": moderngl.ONE_MINUS_SRC_COLOR,
    "dest_alpha": moderngl.DST_ALPHA, "src_alpha": moderngl.SRC_ALPHA,
    "one_minus_dest_alpha": moderngl.ONE_MINUS_DST_ALPHA,
    "one_minus_src_alpha": moderngl.ONE_MINUS_SRC_ALPHA,
}
_EQUATION = {"add": moderngl.FUNC_ADD, "subtract": moderngl.FUNC_SUBTRACT,
             "reverse_subtract": moderngl.FUNC_REVERSE_SUBTRACT,
             "min": moderngl.MIN, "max": moderngl.MAX}
_DEPTH_FUNC = {"always_fail": "0", "always_pass": "1", "less": "<", "less_equal": "<=",
               "equal": "==", "not_equal": "!=", "greater_equal": ">=", "greater": ">"}


@dataclass(frozen=True)
class RenderState:
    flags: int
    depth_func: str
    blend_func: tuple[int, ...]
    blend_equation: tuple[int, ...]
    cull_face: str
    wireframe: bool
    polygon_offset: tuple[float, float]
    depth_mask: bool
    colour_mask: tuple[bool, bool, bool, bool]


#: What a clear or a state-less draw leaves: nothing enabled, all writes on.
NEUTRAL = RenderState(0, "<=", (moderngl.ONE, moderngl.ZERO), (moderngl.FUNC_ADD,), "back",
                      False, (0.0, 0.0), True, (True, True, True, True))


def _blend(b: BlendDef) -> tuple[tuple[int, ...], tuple[int, ...]]:
    def f(name: str) -> int:
        return _FACTOR.get(name, moderngl.ONE)
    if b.src_alpha is not None or b.dst_alpha is not None:
        func = (f(b.src), f(b.dst), f(b.src_alpha or b.src), f(b.dst_alpha or b.dst))
    else:
        func = (f(b.src), f(b.dst))
    eq = _EQUATION.get(b.op, moderngl.FUNC_ADD)
    op_alpha = getattr(b, "op_alpha", None)       # separate_scene_blend_op
    if op_alpha:
        return func, (eq, _EQUATION.get(op_alpha, moderngl.FUNC_ADD))
    return func, (eq,)


def state_for(p: PassDef, has_depth: bool, flipped: bool = False) -> RenderState:
    """``flipped``: the target is stored top row first (OGRE's convention), so
    the projection mirrors y and what was clockwise on screen is
    anticlockwise in GL: the culled winding swaps, as OGRE's GL3+ swaps it."""
    flags = 0
    depth_func = _DEPTH_FUNC.get(p.depth_func, "<=")
    depth_mask = bool(p.depth_write and has_depth)
    if has_depth and (p.depth_check or p.depth_write):
        flags |= moderngl.DEPTH_TEST
        if not p.depth_check:
            depth_func = "1"
    blend_func, blend_eq = _blend(p.scene_blend)
    if p.scene_blend.enabled:
        flags |= moderngl.BLEND
    cull = "back"
    if p.cull_hardware == "clockwise":
        flags |= moderngl.CULL_FACE
        cull = "front" if flipped else "back"
    elif p.cull_hardware == "anticlockwise":
        flags |= moderngl.CULL_FACE
        cull = "back" if flipped else "front"
    const, slope = p.depth_bias
    mask = (True, True, True, True) if p.colour_write else (False, False, False, False)
    return RenderState(flags, depth_func, blend_func, blend_eq, cull,
                       p.polygon_mode == "wireframe", (-float(slope), -float(const)),
                       depth_mask, mask)


def apply(ctx: moderngl.Context, new: RenderState, old: RenderState | None) -> None:
    """Set the context state of ``new``, skipping what ``old`` already set."""
    if old is None or new.flags != old.flags:
        ctx.enable_only(new.flags)
    if old is None or new.depth_func != old.depth_func:
        ctx.depth_func = new.depth_func
    if old is None or new.blend_func != old.blend_func:
        ctx.blend_func = new.blend_func
    if old is None or new.blend_equation != old.blend_equation:
        ctx.blend_equation = new.blend_equation
    if old is None or new.cull_face != old.cull_face:
        ctx.cull_face = new.cull_face
        ctx.front_face = "ccw"
    if old is None or new.wireframe != old.wireframe:
        ctx.wireframe = new.wireframe
    if old is None or new.polygon_offset != old.polygon_offset:
        ctx.polygon_offset = new.polygon_offset
