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

Stencil: a compositor's ``pass stencil`` sets the stencil state of the draws
after it in its target (OGRE's RSStencilOperation sets render-system state
the later passes run under); here each such draw carries it in
:attr:`RenderState.stencil`, so it is applied by difference like the rest
and no draw outside those passes can inherit it. moderngl has no stencil
calls: they go through raw GL.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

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


_STENCIL_FUNC = {"always_fail": 0x0200, "less": 0x0201, "equal": 0x0202, "less_equal": 0x0203,
                 "greater": 0x0204, "not_equal": 0x0205, "greater_equal": 0x0206,
                 "always_pass": 0x0207}
_STENCIL_OP = {"keep": 0x1E00, "zero": 0, "replace": 0x1E01, "increment": 0x1E02,
               "decrement": 0x1E03, "invert": 0x150A, "increment_wrap": 0x8507,
               "decrement_wrap": 0x8508}
#: ``two_sided``: back faces get the inverse operation (OGRE's rule).
_INVERSE_OP = {"increment": "decrement", "decrement": "increment",
               "increment_wrap": "decrement_wrap", "decrement_wrap": "increment_wrap"}


@dataclass(frozen=True)
class StencilState:
    """GL stencil state: glStencilFuncSeparate / glStencilOpSeparate values."""

    func: int
    ref: int
    mask: int                            # compare mask (OGRE's ``mask``)
    front_ops: tuple[int, int, int]      # stencil fail, depth fail, pass
    back_ops: tuple[int, int, int]
    write_mask: int = 0xFFFFFFFF


def stencil_state(p) -> StencilState | None:
    """The state of a ``pass stencil`` definition; None for ``check off``
    (the test is off and no stencil value changes)."""
    if not p.check:
        return None
    ops = (p.fail_op, p.depth_fail_op, p.pass_op)
    back = tuple(_INVERSE_OP.get(o, o) for o in ops) if p.two_sided else ops
    return StencilState(_STENCIL_FUNC[p.comp_func], int(p.ref_value), int(p.mask) & 0xFFFFFFFF,
                        tuple(_STENCIL_OP[o] for o in ops), tuple(_STENCIL_OP[o] for o in back))


_WITH_STENCIL: dict[tuple, "RenderState"] = {}


def with_stencil(state: "RenderState", stencil: StencilState | None) -> "RenderState":
    """``state`` under ``stencil``; one object per pair, so draws sharing both
    share one state (the draw loop compares states by identity first)."""
    if stencil is None or state.stencil == stencil:
        return state
    key = (state, stencil)
    got = _WITH_STENCIL.get(key)
    if got is None:
        got = _WITH_STENCIL[key] = replace(state, stencil=stencil)
    return got


_WITHOUT_CULLING: dict["RenderState", "RenderState"] = {}


def without_culling(state: "RenderState") -> "RenderState":
    """``state`` drawing both faces; one object per state, as :func:`with_stencil`."""
    if not state.flags & moderngl.CULL_FACE:
        return state
    got = _WITHOUT_CULLING.get(state)
    if got is None:
        got = _WITHOUT_CULLING[state] = replace(state, flags=state.flags & ~moderngl.CULL_FACE)
    return got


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
    #: The stencil test of a draw after a ``pass stencil`` (None: off).
    stencil: StencilState | None = None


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


def apply(ctx: moderngl.Context, new: RenderState, old: RenderState | None, raw=None) -> None:
    """Set the context state of ``new``, skipping what ``old`` already set
    (``raw``: the context's RawGL, for the stencil state)."""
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
    if old is None or new.stencil != old.stencil:
        _apply_stencil(new.stencil, raw)


def _apply_stencil(st: StencilState | None, raw) -> None:
    if raw is None or not getattr(raw, "stencil", False):
        if st is not None:
            raise RuntimeError("stencil state needs the raw GL entry points")
        return
    if st is None:
        raw.disable(0x0B90)              # GL_STENCIL_TEST
        return
    raw.enable(0x0B90)
    raw.stencil_func_separate(0x0408, st.func, st.ref, st.mask)      # GL_FRONT_AND_BACK
    raw.stencil_op_separate(0x0404, *st.front_ops)                    # GL_FRONT
    raw.stencil_op_separate(0x0405, *st.back_ops)                     # GL_BACK
    raw.stencil_mask(st.write_mask)


def leave(ctx: moderngl.Context, state: RenderState | None, raw=None) -> None:
    """At the end of a frame: turn off what moderngl does not know of (the
    stencil test), so code drawing after the graph (a window's overlay) does
    not inherit it."""
    if state is not None and state.stencil is not None:
        _apply_stencil(None, raw)
