"""Compositors: ``compositor`` / ``technique`` / ``target`` / ``pass``.

Script form (OGRE 1.x)::

    compositor NAME {
        technique {
            scheme S   compositor_logic L
            texture NAME W H PF_FORMAT [PF_FORMAT...] [pooled] [gamma] [no_fsaa]
                    [depth_pool N] [local_scope|chain_scope|global_scope]
                // W/H: pixels, target_width/target_height, or
                //      target_width_scaled F / target_height_scaled F
            texture_ref LOCAL_NAME COMPOSITOR TEXTURE
            target NAME [SLICE] {
                input none|previous  only_initial on|off  visibility_mask N
                lod_bias F  material_scheme S  shadows on|off
                pass clear { buffers colour depth stencil  colour_value R G B [A] | auto
                             depth_value F  stencil_value N }
                pass render_scene { first_render_queue N  last_render_queue N
                                    material_scheme S  camera NAME }
                pass render_quad { material M  input UNIT TEXTURE [MRT]  identifier N
                                   quad_normals camera_far_corners_view_space|..._world_space }
                pass stencil { check on|off  comp_func F  ref_value N  mask N
                               fail_op OP  depth_fail_op OP  pass_op OP  two_sided on|off }
                pass compute { material M  thread_groups X Y Z  input UNIT TEXTURE [MRT] }
            }
            target_output { ... }          // the one target that reaches the viewport
        }
    }

A depth format in a texture's format list becomes its depth attachment
(``depth_format``); several colour formats make a multiple render target.
Within a technique the compiler also checks what OGRE only finds when it
instantiates the compositor: every target and every ``input`` must name a
texture (or ``texture_ref``) of the technique, MRT indices must exist.
"""
from __future__ import annotations

from typing import Any

from compositor.defs import pixel_formats
from compositor.defs.keywords import (BadValue, Ctx, Keyword, KeywordTable, boolean, choice,
                                      colour, index, integer, number, parse_float, parse_int)
from compositor.defs.model import (ClearPassDef, CompositorDef, CompositorTechniqueDef,
                                   CompositorTextureDef, ComputePassDef, QuadInputDef,
                                   RenderQuadPassDef, RenderScenePassDef, StencilPassDef,
                                   TargetDef, TextureRefDef)
from compositor.defs.sampler import COMPARE_FUNCTIONS
from compositor.script.nodes import Obj, Prop
from compositor.script.report import did_you_mean

PASS_TYPES = {"clear": ClearPassDef, "render_scene": RenderScenePassDef,
              "render_quad": RenderQuadPassDef, "stencil": StencilPassDef,
              "compute": ComputePassDef}

# --------------------------------------------------------------------------
# technique: texture, texture_ref
# --------------------------------------------------------------------------

_SCOPES = {"local_scope": "local", "chain_scope": "chain", "global_scope": "global"}


def _factor(p: Prop, i: int, key: str) -> float:
    if i >= len(p.values):
        raise BadValue(p.values[-1], f"'{key}' needs a scale factor after it "
                                     f"('{key} 0.5' for half size)")
    tok = p.values[i]
    got = parse_float(tok.value)
    if got is None or got[1]:
        raise BadValue(tok, f"'{key}' expects a number, got '{tok.value}'")
    if not got[0] > 0.0:
        raise BadValue(tok, f"'{key}' factor must be greater than 0, got {tok.value}")
    return got[0]


def _texture(t: CompositorTechniqueDef, p: Prop, c: Ctx) -> None:
    vals = p.values
    name = vals[0].value
    tex = CompositorTextureDef(name, loc=p.loc(vals[0]))
    width_set = height_set = False
    colours: list[str] = []
    depth: str | None = None
    i = 1
    while i < len(vals):
        tok = vals[i]
        w = tok.value
        i += 1
        if w == "target_width":
            tex.width, tex.width_factor, width_set = 0, 1.0, True
        elif w == "target_height":
            tex.height, tex.height_factor, height_set = 0, 1.0, True
        elif w == "target_width_scaled":
            tex.width, tex.width_factor, width_set = 0, _factor(p, i, w), True
            i += 1
        elif w == "target_height_scaled":
            tex.height, tex.height_factor, height_set = 0, _factor(p, i, w), True
            i += 1
        elif w == "pooled":
            tex.pooled = True
        elif w in _SCOPES:
            tex.scope = _SCOPES[w]                          # type: ignore[assignment]
        elif w == "gamma":
            tex.hw_gamma = True
        elif w == "no_fsaa":
            tex.fsaa = False
        elif w == "depth_pool":
            if i >= len(vals):
                raise BadValue(tok, "'depth_pool' needs a pool number after it")
            tex.depth_pool = integer(p, i, c, "a depth pool number", unsigned=True)
            i += 1
        elif parse_float(w) is not None and not parse_float(w)[1]:
            if i - 1 == 1:
                tex.width, width_set = _size(p, i - 1, c), True
            elif i - 1 == 2:
                tex.height, height_set = _size(p, i - 1, c), True
            else:
                raise BadValue(tok, f"unexpected number '{w}' in 'texture': a fixed size comes "
                                    f"right after the name (texture NAME WIDTH HEIGHT ...)")
        elif pixel_formats.is_known(w):
            if pixel_formats.is_compressed(w):
                raise BadValue(tok, f"'{w}' is a compressed format; a render target needs an "
                                    f"uncompressed one")
            if pixel_formats.is_depth(w):
                if depth is not None:
                    raise BadValue(tok, f"texture '{name}' has two depth formats ('{depth}' "
                                        f"and '{w}')")
                depth = w
            else:
                colours.append(w)
        else:
            options = ["target_width", "target_height", "target_width_scaled",
                       "target_height_scaled", "pooled", "gamma", "no_fsaa", "depth_pool",
                       *_SCOPES]
            hint = did_you_mean(w.upper(), pixel_formats.all_names()) \
                if w.upper().startswith("PF_") else did_you_mean(w, options)
            raise BadValue(tok, f"'texture' does not take '{w}'; expected a size, a pixel "
                                f"format (PF_...) or an option (pooled, gamma, no_fsaa, "
                                f"depth_pool N, local_scope|chain_scope|global_scope){hint}")
    missing = [what for what, ok in (("a width", width_set), ("a height", height_set),
                                     ("a pixel format", bool(colours or depth))) if not ok]
    if missing:
        raise BadValue(vals[0], f"texture '{name}' needs {' and '.join(missing)}: "
                                f"'texture {name} target_width target_height PF_A8R8G8B8'")
    tex.formats = tuple(colours)
    tex.depth_format = depth
    tex.order = len(t.textures) + len(t.texture_refs)
    t.textures.append(tex)


def _size(p: Prop, i: int, c: Ctx) -> int:
    tok = p.values[i]
    got = parse_int(tok.value)
    if got is None or got[1]:
        raise BadValue(tok, f"a fixed texture size must be a whole number of pixels, "
                            f"got '{tok.value}'")
    if got[0] <= 0:
        raise BadValue(tok, f"a fixed texture size must be at least 1 pixel, got {tok.value}")
    return got[0]


def _texture_ref(t: CompositorTechniqueDef, p: Prop, c: Ctx) -> None:
    local, comp, tex = (v.value for v in p.values)
    t.texture_refs.append(TextureRefDef(local, comp, tex, len(t.textures) + len(t.texture_refs),
                                        loc=p.loc(p.values[0])))


def _scheme(t: CompositorTechniqueDef, p: Prop, c: Ctx) -> None:
    t.scheme = p.values[0].value


def _logic(t: CompositorTechniqueDef, p: Prop, c: Ctx) -> None:
    t.compositor_logic = p.values[0].value
    t.compositor_logic_loc = p.loc()


TECHNIQUE = KeywordTable("compositor technique", {
    "texture": Keyword(_texture, 2, None, "NAME WIDTH HEIGHT PF_FORMAT... [OPTIONS]"),
    "texture_ref": Keyword(_texture_ref, 3, 3, "LOCAL_NAME COMPOSITOR TEXTURE"),
    "scheme": Keyword(_scheme, 1, 1, "SCHEME"),
    "compositor_logic": Keyword(_logic, 1, 1, "NAME"),
}, objects=("target", "target_output"))

# --------------------------------------------------------------------------
# target
# --------------------------------------------------------------------------


def _input_mode(t: TargetDef, p: Prop, c: Ctx) -> None:
    t.input = choice(p, 0, {"none": "none", "previous": "previous"})


def _only_initial(t: TargetDef, p: Prop, c: Ctx) -> None:
    t.only_initial = boolean(p)


def _visibility(t: TargetDef, p: Prop, c: Ctx) -> None:
    t.visibility_mask = integer(p, 0, c, "a 32-bit mask", unsigned=True) & 0xFFFFFFFF


def _lod_bias(t: TargetDef, p: Prop, c: Ctx) -> None:
    t.lod_bias = number(p, 0, c)


def _material_scheme(t: Any, p: Prop, c: Ctx) -> None:
    t.material_scheme = p.values[0].value


def _shadows(t: TargetDef, p: Prop, c: Ctx) -> None:
    t.shadows = boolean(p)


TARGET = KeywordTable("target", {
    "input": Keyword(_input_mode, 1, 1, "none|previous"),
    "only_initial": Keyword(_only_initial, 1, 1, "on|off"),
    "visibility_mask": Keyword(_visibility, 1, 1, "MASK"),
    "lod_bias": Keyword(_lod_bias, 1, 1, "number"),
    "material_scheme": Keyword(_material_scheme, 1, 1, "SCHEME"),
    "shadows": Keyword(_shadows, 1, 1, "on|off"),
}, objects=("pass",))

# --------------------------------------------------------------------------
# passes
# --------------------------------------------------------------------------

_STENCIL_OPS = {k: k for k in ("keep", "zero", "replace", "increment", "decrement",
                               "increment_wrap", "decrement_wrap", "invert")}


def _for(*types: str):
    """Decorate a pass handler with the pass types it applies to."""
    def wrap(fn):
        fn.types = types
        return fn
    return wrap


@_for("clear")
def _buffers(t: ClearPassDef, p: Prop, c: Ctx) -> None:
    t.buffers = frozenset(choice(p, k, {"colour": "colour", "depth": "depth",
                                        "stencil": "stencil"})
                          for k in range(len(p.values)))


@_for("clear")
def _colour_value(t: ClearPassDef, p: Prop, c: Ctx) -> None:
    if p.values[0].value == "auto":
        t.automatic_colour = True
        return
    t.colour = colour(p, c)


@_for("clear")
def _depth_value(t: ClearPassDef, p: Prop, c: Ctx) -> None:
    t.depth = number(p, 0, c)


@_for("clear")
def _stencil_value(t: ClearPassDef, p: Prop, c: Ctx) -> None:
    t.stencil = integer(p, 0, c, "a stencil value", unsigned=True)


@_for("stencil")
def _check(t: StencilPassDef, p: Prop, c: Ctx) -> None:
    t.check = boolean(p)


@_for("stencil")
def _comp_func(t: StencilPassDef, p: Prop, c: Ctx) -> None:
    t.comp_func = choice(p, 0, COMPARE_FUNCTIONS)


@_for("stencil")
def _ref_value(t: StencilPassDef, p: Prop, c: Ctx) -> None:
    t.ref_value = integer(p, 0, c, "a stencil reference value", unsigned=True)


@_for("stencil")
def _mask(t: StencilPassDef, p: Prop, c: Ctx) -> None:
    t.mask = integer(p, 0, c, "a 32-bit mask", unsigned=True) & 0xFFFFFFFF


def _stencil_op(field: str):
    @_for("stencil")
    def h(t: StencilPassDef, p: Prop, c: Ctx) -> None:
        setattr(t, field, choice(p, 0, _STENCIL_OPS))
    return h


@_for("stencil")
def _two_sided(t: StencilPassDef, p: Prop, c: Ctx) -> None:
    t.two_sided = boolean(p)


@_for("stencil")
def _read_back(t: StencilPassDef, p: Prop, c: Ctx) -> None:
    boolean(p)


def _queue(field: str):
    @_for("render_scene")
    def h(t: RenderScenePassDef, p: Prop, c: Ctx) -> None:
        q = integer(p, 0, c, "a render queue 0..255", unsigned=True)
        if q > 255:
            raise BadValue(p.values[0], f"'{p.key.value}' must be 0..255, got {q}")
        setattr(t, field, q)
    return h


@_for("render_scene")
def _pass_scheme(t: RenderScenePassDef, p: Prop, c: Ctx) -> None:
    t.material_scheme = p.values[0].value


@_for("render_scene")
def _camera(t: RenderScenePassDef, p: Prop, c: Ctx) -> None:
    t.camera = p.values[0].value
    if len(p.values) > 1 and p.values[1].value != "align_to_face":
        raise BadValue(p.values[1], f"'camera' takes a name and optionally 'align_to_face', got "
                                    f"'{p.values[1].value}'")


@_for("render_quad", "compute")
def _material(t: Any, p: Prop, c: Ctx) -> None:
    t.material = p.values[0].value


@_for("render_quad", "compute")
def _input(t: Any, p: Prop, c: Ctx) -> None:
    unit = index(p, 0, c, "a texture unit number")
    mrt = index(p, 2, c, "an MRT index") if len(p.values) > 2 else 0
    new = QuadInputDef(unit, p.values[1].value, mrt, loc=p.loc(p.values[1]))
    for k, old in enumerate(t.inputs):
        if old.index == unit:
            c.warning(p, f"texture unit {unit} is already bound to '{old.name}' in this pass; "
                         f"'{new.name}' replaces it", p.values[0])
            t.inputs[k] = new
            return
    t.inputs.append(new)


@_for("render_quad")
def _quad_normals(t: RenderQuadPassDef, p: Prop, c: Ctx) -> None:
    t.quad_normals = choice(p, 0, {"camera_far_corners_view_space":
                                   "camera_far_corners_view_space",
                                   "camera_far_corners_world_space":
                                   "camera_far_corners_world_space"})


@_for("compute")
def _thread_groups(t: ComputePassDef, p: Prop, c: Ctx) -> None:
    vals = tuple(integer(p, k, c, "a thread group count", unsigned=True) for k in range(3))
    if min(vals) == 0:
        raise BadValue(p.values[vals.index(0)], "thread group counts must be at least 1")
    t.thread_groups = vals
    t.thread_groups_loc = p.loc(p.values[0])


@_for("clear", "render_scene", "render_quad", "stencil", "compute")
def _identifier(t: Any, p: Prop, c: Ctx) -> None:
    t.identifier = integer(p, 0, c, "an identifier", unsigned=True)


PASS = KeywordTable("compositor pass", {
    "buffers": Keyword(_buffers, 1, 3, "colour depth stencil"),
    "colour_value": Keyword(_colour_value, 1, 4, "R G B [A] | auto"),
    "depth_value": Keyword(_depth_value, 1, 1, "number"),
    "stencil_value": Keyword(_stencil_value, 1, 1, "N"),
    "check": Keyword(_check, 1, 1, "on|off"),
    "comp_func": Keyword(_comp_func, 1, 1, "|".join(COMPARE_FUNCTIONS)),
    "ref_value": Keyword(_ref_value, 1, 1, "N"),
    "mask": Keyword(_mask, 1, 1, "MASK"),
    "fail_op": Keyword(_stencil_op("fail_op"), 1, 1, "|".join(_STENCIL_OPS)),
    "depth_fail_op": Keyword(_stencil_op("depth_fail_op"), 1, 1, "|".join(_STENCIL_OPS)),
    "pass_op": Keyword(_stencil_op("pass_op"), 1, 1, "|".join(_STENCIL_OPS)),
    "two_sided": Keyword(_two_sided, 1, 1, "on|off"),
    "read_back_as_texture": Keyword(_read_back, 1, 1, "on|off"),
    "first_render_queue": Keyword(_queue("first_render_queue"), 1, 1, "0..255"),
    "last_render_queue": Keyword(_queue("last_render_queue"), 1, 1, "0..255"),
    "material_scheme": Keyword(_pass_scheme, 1, 1, "SCHEME"),
    "camera": Keyword(_camera, 1, 2, "NAME [align_to_face]"),
    "material": Keyword(_material, 1, 1, "MATERIAL"),
    "input": Keyword(_input, 2, 3, "UNIT TEXTURE [MRT_INDEX]"),
    "quad_normals": Keyword(_quad_normals, 1, 1,
                            "camera_far_corners_view_space|camera_far_corners_world_space"),
    "thread_groups": Keyword(_thread_groups, 3, 3, "X Y Z"),
    "identifier": Keyword(_identifier, 1, 1, "N"),
})


def translate_pass(obj: Obj, ctx: Ctx, where: str) -> Any:
    if not obj.values:
        ctx.error(obj, f"pass needs a type: {', '.join(PASS_TYPES)}")
        return None
    ptype = obj.values[0].value
    cls = PASS_TYPES.get(ptype)
    if cls is None:
        if ptype == "render_custom":
            ctx.warning(obj, "render_custom passes (OGRE's custom pass plugins) are not "
                             "supported; this pass is skipped", obj.values[0])
            return None
        ctx.error(obj, f"unknown pass type '{ptype}'; expected {'|'.join(PASS_TYPES)}"
                       + did_you_mean(ptype, PASS_TYPES), obj.values[0])
        return None
    if len(obj.values) > 1:
        ctx.warning(obj, f"pass {ptype} takes no further header words; "
                         f"'{obj.values[1].value}' is ignored", obj.values[1])
    ps = cls(loc=obj.loc(obj.values[0]))
    for c in obj.children:
        if not isinstance(c, Prop):
            ctx.error(c, f"unexpected object '{c.cls}' in a {ptype} pass of {where}")
            continue
        kw = PASS.keywords.get(c.key.value)
        if kw is not None and ptype not in kw.handler.types:
            # OGRE accepts any pass property on any pass and ignores it
            users = " or ".join(kw.handler.types)
            ctx.warning(c, f"'{c.key.value}' has no effect on a {ptype} pass (it is for "
                           f"{users} passes); ignored")
            continue
        PASS.apply(ps, c, ctx)
    return ps


def translate_target(obj: Obj, ctx: Ctx, where: str) -> TargetDef | None:
    if obj.cls == "target":
        if not obj.name:
            ctx.error(obj, "target needs the name of the texture it renders to: "
                           "'target NAME { ... }'")
            return None
        tgt = TargetDef(obj.name, loc=obj.loc(obj.name_tok))
        if obj.values:
            tok = obj.values[0]
            got = parse_int(tok.value)
            if got is None or got[1] or got[0] < 0:
                ctx.error(obj, f"target slice must be a non-negative integer, got "
                               f"'{tok.value}'", tok)
            else:
                tgt.slice = got[0]
            if len(obj.values) > 1:
                ctx.warning(obj, f"target takes a name and a slice; '{obj.values[1].value}' is "
                                 f"ignored", obj.values[1])
    else:
        tgt = TargetDef(None, loc=obj.loc())
        if obj.name or obj.values:
            tok = obj.name_tok or obj.values[0]
            ctx.warning(obj, f"target_output takes no name; '{tok.value}' is ignored", tok)
    for c in obj.children:
        if isinstance(c, Prop):
            TARGET.apply(tgt, c, ctx)
        elif c.cls == "pass":
            ps = translate_pass(c, ctx, where)
            if ps is not None:
                tgt.passes.append(ps)
        else:
            ctx.unknown_object(c, f"target of {where}", TARGET.objects, plugins=False)
    return tgt


def translate_technique(obj: Obj, ctx: Ctx, compositor: str) -> CompositorTechniqueDef:
    where = f"compositor '{compositor}'"
    tech = CompositorTechniqueDef(loc=obj.loc())
    output: TargetDef | None = None
    for c in obj.children:
        if isinstance(c, Prop):
            TECHNIQUE.apply(tech, c, ctx)
        elif c.cls in ("target", "target_output"):
            tgt = translate_target(c, ctx, where)
            if tgt is None:
                continue
            if tgt.is_output:
                if output is not None:
                    # OGRE has one output target per technique and adds to it
                    ctx.warning(c, f"second target_output in this technique of {where}; OGRE "
                                   f"merges it into the first (at {output.loc})")
                    output.passes.extend(tgt.passes)
                    continue
                output = tgt
            else:
                tech.targets.append(tgt)
        else:
            ctx.unknown_object(c, f"technique of {where}", TECHNIQUE.objects, plugins=False)
    if output is not None:
        tech.targets.append(output)
    _check_names(tech, ctx)
    return tech


def _check_names(tech: CompositorTechniqueDef, ctx: Ctx) -> None:
    """Targets and inputs must name textures of the technique."""
    declared: dict[str, Any] = {}
    for d in sorted([*tech.textures, *tech.texture_refs], key=lambda d: d.order):
        first = declared.get(d.name)
        if first is not None:
            ctx.rep.error(d.loc, f"texture '{d.name}' is already declared in this technique at "
                                 f"{first.loc}")
            continue
        declared[d.name] = d
    names = list(declared)
    for tgt in tech.targets:
        if tgt.output is not None and tgt.output not in declared:
            ctx.rep.error(tgt.loc, f"target '{tgt.output}' does not name a texture of this "
                                   f"technique" + did_you_mean(tgt.output, names),
                          (f"textures: {', '.join(names) or '(none)'}",))
        for ps in tgt.passes:
            for inp in getattr(ps, "inputs", ()):
                d = declared.get(inp.name)
                if d is None:
                    ctx.rep.error(inp.loc, f"input '{inp.name}' does not name a texture of this "
                                           f"technique" + did_you_mean(inp.name, names),
                                  (f"textures: {', '.join(names) or '(none)'}",))
                elif isinstance(d, CompositorTextureDef) and inp.mrt >= max(1, len(d.formats)):
                    ctx.rep.error(inp.loc, f"texture '{inp.name}' has {max(1, len(d.formats))} "
                                           f"surface(s); MRT index {inp.mrt} does not exist")


def translate_compositor(obj: Obj, ctx: Ctx) -> CompositorDef | None:
    if not obj.name:
        ctx.error(obj, "compositor needs a name: 'compositor NAME { technique { ... } }'")
        return None
    comp = CompositorDef(obj.name, group=ctx.group, origin=ctx.origin, loc=obj.loc(obj.name_tok))
    for c in obj.children:
        if isinstance(c, Prop):
            ctx.error(c, f"unexpected property '{c.key.value}' in compositor '{obj.name}'; a "
                         f"compositor contains techniques" + did_you_mean(c.key.value,
                                                                          ["technique"]))
        elif c.cls == "technique":
            comp.techniques.append(translate_technique(c, ctx, obj.name))
        else:
            ctx.unknown_object(c, f"compositor '{obj.name}'", ("technique",))
    if not comp.techniques:
        ctx.warning(obj, f"compositor '{obj.name}' has no technique", obj.name_tok)
    return comp
