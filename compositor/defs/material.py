"""Materials: ``material`` / ``technique`` / ``pass`` / ``texture_unit``.

Script form (OGRE 1.x)::

    material NAME [: BASE] {
        receive_shadows on|off   lod_values ...
        technique [NAME] {
            scheme S   lod_index N
            pass [NAME] {
                depth_check on|off  depth_write on|off  depth_func F  depth_bias C [S]
                cull_hardware clockwise|anticlockwise|none  cull_software back|front|none
                lighting on|off  colour_write on|off  polygon_mode solid|wireframe|points
                scene_blend add|modulate|colour_blend|alpha_blend | SRC DST
                ambient/diffuse/emissive R G B [A] | vertexcolour   specular R G B A [S]
                vertex_program_ref NAME { PARAM... }      (and the other stages)
                rtshader_system [SCHEME] { lighting_stage ... }   (kept as written)
                texture_unit [NAME] {
                    texture FILE [1d|2d|3d|cubic|2darray] [N|unlimited] [PF] [gamma]
                    content_type named|shadow|compositor COMP TEX [MRT]
                    tex_address_mode ...  filtering ...  sampler_ref NAME
                    tex_coord_set N  binding_type vertex|fragment
                    colour_op ... env_map ... scroll_anim ...   (kept verbatim)
                }
            }
        }
    }

Fixed-function properties (``colour_op_ex``, ``fog_override``, ``shading``,
...) are checked and kept in the definitions' ``attributes``, where
:mod:`compositor.ffp` reads the ones it emulates for a pass without
programs. A program declared inside a pass is
defined and used by that pass, as OGRE does.
"""
from __future__ import annotations

from compositor.defs.keywords import (BadValue, Ctx, Keyword, KeywordTable, boolean,
                                      check_choice, check_numbers, choice, colour, enum, flag,
                                      index, integer, keep, number, string)
from compositor.defs import pixel_formats
from compositor.defs.model import (CompositorTextureRef, MaterialDef, PassDef, RtssDef,
                                   RtssPropDef, TechniqueDef, TextureUnitDef)
from compositor.defs.program import (PROGRAM_CLASSES, PROGRAM_REF_CLASSES, translate_program,
                                     translate_program_ref)
from compositor.defs.sampler import COMPARE_FUNCTIONS, SAMPLER_KEYWORDS
from compositor.script.nodes import Obj, Prop
from compositor.script.report import did_you_mean

# --------------------------------------------------------------------------
# texture_unit
# --------------------------------------------------------------------------

TEXTURE_TYPES = {"1d": "1d", "2d": "2d", "3d": "3d", "cubic": "cubic", "2darray": "2darray"}


def _texture(t: TextureUnitDef, p: Prop, c: Ctx) -> None:
    t.texture = p.values[0].value
    t.texture_loc = p.loc(p.values[0])
    for v in p.values[1:]:
        word = v.value
        if word in TEXTURE_TYPES:
            t.texture_type = TEXTURE_TYPES[word]          # type: ignore[assignment]
        elif word == "unlimited":
            t.mipmaps = -1
        elif word == "gamma":
            t.hw_gamma = True
        elif word == "alpha":
            c.warning(p, "'alpha' is deprecated; use the PF_A8 format", v)
            t.attributes["alpha"] = ("on",)
        elif word[:1].isdigit() or word[:1] in "+-":
            t.mipmaps = integer(p, p.values.index(v), c, "a mipmap count", unsigned=True)
        elif pixel_formats.is_known(word):
            if pixel_formats.is_compressed(word):
                raise BadValue(v, f"'{word}' is a compressed format; a texture's desired "
                                  f"format must be an uncompressed one")
            t.pixel_format = word
        else:
            hint = (did_you_mean(word.upper(), pixel_formats.all_names())
                    if word.upper().startswith("PF_")
                    else did_you_mean(word, list(TEXTURE_TYPES) + ["gamma", "unlimited"]))
            raise BadValue(v, f"'texture' does not take '{word}'; expected a texture type "
                              f"(1d|2d|3d|cubic|2darray), a mipmap count, 'unlimited', "
                              f"'gamma' or a pixel format{hint}")


def _anim_texture(t: TextureUnitDef, p: Prop, c: Ctx) -> None:
    vals = p.values
    if len(vals) == 3 and vals[1].value[:1].isdigit():       # NAME FRAMES DURATION
        integer(p, 1, c, "a frame count", unsigned=True)
        number(p, 2, c, "a duration in seconds")
    else:                                                    # NAME... DURATION
        number(p, len(vals) - 1, c, "a duration in seconds")
    t.texture = vals[0].value
    t.texture_loc = p.loc(vals[0])
    t.attributes["anim_texture"] = tuple(v.value for v in vals)


def _cubic_texture(t: TextureUnitDef, p: Prop, c: Ctx) -> None:
    vals = p.values
    if len(vals) not in (2, 7):
        raise BadValue(vals[-1], f"'cubic_texture' expects 2 arguments (FILE combinedUVW) or 7 "
                                 f"(6 FILES combinedUVW|separateUV), got {len(vals)}")
    mode = vals[-1].value
    if mode not in ("combinedUVW", "separateUV"):
        raise BadValue(vals[-1], f"'cubic_texture' expects combinedUVW or separateUV last, "
                                 f"got '{mode}'")
    if mode == "separateUV":
        c.warning(p, "separateUV is no longer supported by OGRE; the faces form one cube map",
                  vals[-1])
    t.texture = vals[0].value
    t.texture_loc = p.loc(vals[0])
    t.texture_type = "cubic"
    t.attributes["cubic_texture"] = tuple(v.value for v in vals)


def _content_type(t: TextureUnitDef, p: Prop, c: Ctx) -> None:
    kind = choice(p, 0, {"named": "named", "shadow": "shadow", "compositor": "compositor"})
    t.content_type = kind
    if kind == "compositor":
        if len(p.values) < 3:
            raise BadValue(p.values[0], "'content_type compositor' expects a compositor and a "
                                        "texture: 'content_type compositor COMPOSITOR TEXTURE "
                                        "[MRT_INDEX]'")
        mrt = index(p, 3, c, "an MRT index") if len(p.values) > 3 else 0
        t.compositor_ref = CompositorTextureRef(p.values[1].value, p.values[2].value, mrt,
                                                loc=p.loc())
    elif len(p.values) > 1:
        raise BadValue(p.values[1], f"'content_type {kind}' takes no further arguments, got "
                                    f"{len(p.values) - 1}")


def _binding(t: TextureUnitDef, p: Prop, c: Ctx) -> None:
    t.binding_type = choice(p, 0, {"fragment": "fragment", "vertex": "vertex"})


def _tex_coord_set(t: TextureUnitDef, p: Prop, c: Ctx) -> None:
    t.tex_coord_set = integer(p, 0, c, "a non-negative integer", unsigned=True)


def _unordered_access_mip(t: TextureUnitDef, p: Prop, c: Ctx) -> None:
    # The unit is bound as an image (load/store) of this mip level, at the
    # image unit of the same index, as OGRE's GL3+ binds it.
    t.unordered_access_mip = integer(p, 0, c, "a mip level", unsigned=True)


def _sampler_ref(t: TextureUnitDef, p: Prop, c: Ctx) -> None:
    t.sampler_ref = p.values[0].value


_BLEND_OPS = ("replace", "add", "modulate", "alpha_blend")
_OPS_EX = ("source1", "source2", "modulate", "modulate_x2", "modulate_x4", "add", "add_signed",
           "add_smooth", "subtract", "blend_diffuse_alpha", "blend_texture_alpha",
           "blend_current_alpha", "blend_manual", "dotproduct", "blend_diffuse_colour")
_SOURCES = ("src_current", "src_texture", "src_diffuse", "src_specular", "src_manual")
_ENV_MAPS = ("off", "spherical", "planar", "cubic_reflection", "cubic_normal")
_FALLBACK = ("add", "modulate", "colour_blend", "alpha_blend", "replace")
BLEND_FACTORS = ("one", "zero", "dest_colour", "src_colour", "one_minus_dest_colour",
                 "one_minus_src_colour", "dest_alpha", "src_alpha", "one_minus_dest_alpha",
                 "one_minus_src_alpha")


def _check_op_ex(p: Prop, c: Ctx) -> None:
    check_choice(0, _OPS_EX)(p, c)
    check_choice(1, _SOURCES)(p, c)
    check_choice(2, _SOURCES)(p, c)
    for k in range(3, len(p.values)):
        number(p, k, c)


def _check_fallback(p: Prop, c: Ctx) -> None:
    if len(p.values) == 1:
        check_choice(0, _FALLBACK)(p, c)
    else:
        check_choice(0, BLEND_FACTORS)(p, c)
        check_choice(1, BLEND_FACTORS)(p, c)


def _check_wave(p: Prop, c: Ctx) -> None:
    check_choice(0, ("scroll_x", "scroll_y", "scale_x", "scale_y", "rotate"))(p, c)
    check_choice(1, ("sine", "triangle", "square", "sawtooth", "inverse_sawtooth"))(p, c)
    check_numbers(2)(p, c)


def _wave_xform(t: TextureUnitDef, p: Prop, c: Ctx) -> None:
    # OGRE adds one effect per line (a later line of the same transform type
    # replaces the earlier): all are kept, six values each, in script order
    _check_wave(p, c)
    t.attributes["wave_xform"] = (t.attributes.get("wave_xform", ())
                                  + tuple(v.value for v in p.values))


TEXTURE_UNIT = KeywordTable("texture_unit", {
    **SAMPLER_KEYWORDS,
    "texture": Keyword(_texture, 1, 5, "FILE [TYPE] [MIPMAPS] [PIXEL_FORMAT] [gamma]"),
    "anim_texture": Keyword(_anim_texture, 2, None, "FILE FRAMES DURATION, or FILES... DURATION"),
    "cubic_texture": Keyword(_cubic_texture, 2, 7, "FILE combinedUVW",
                             deprecated="'texture FILE cubic'"),
    "content_type": Keyword(_content_type, 1, 4, "named|shadow|compositor COMP TEX [MRT]"),
    "binding_type": Keyword(_binding, 1, 1, "fragment|vertex"),
    "tex_coord_set": Keyword(_tex_coord_set, 1, 1, "N"),
    "sampler_ref": Keyword(_sampler_ref, 1, 1, "SAMPLER"),
    "texture_alias": keep(1, 1, "ALIAS", deprecated="'texture $variable'"),
    "unit_name": keep(1, 1, "NAME"),
    "colour_op": keep(1, 1, "|".join(_BLEND_OPS), check_choice(0, _BLEND_OPS)),
    "colour_op_ex": keep(3, 10, "OP SOURCE1 SOURCE2 [MANUAL...]", _check_op_ex),
    "colour_op_multipass_fallback": keep(1, 2, "BLEND_TYPE | SRC DST", _check_fallback),
    "alpha_op_ex": keep(3, 6, "OP SOURCE1 SOURCE2 [MANUAL...]", _check_op_ex),
    "env_map": keep(1, 1, "|".join(_ENV_MAPS), check_choice(0, _ENV_MAPS)),
    "scroll": keep(2, 2, "U V", check_numbers()),
    "scroll_anim": keep(2, 2, "U_SPEED V_SPEED", check_numbers()),
    "rotate": keep(1, 1, "DEGREES", check_numbers()),
    "rotate_anim": keep(1, 1, "TURNS_PER_SECOND", check_numbers()),
    "scale": keep(2, 2, "U V", check_numbers()),
    "wave_xform": Keyword(_wave_xform, 6, 6, "TYPE WAVE BASE FREQUENCY PHASE AMPLITUDE"),
    "transform": keep(16, 16, "16 numbers", check_numbers()),
    "unordered_access_mip": Keyword(_unordered_access_mip, 1, 1, "MIP"),
}, objects=("texture_source",))


def translate_texture_unit(obj: Obj, ctx: Ctx, where: str) -> TextureUnitDef:
    tu = TextureUnitDef(name=obj.name, loc=obj.loc(obj.name_tok))
    for c in obj.children:
        if isinstance(c, Prop):
            TEXTURE_UNIT.apply(tu, c, ctx)
        else:
            ctx.unknown_object(c, f"texture_unit of {where}", TEXTURE_UNIT.objects)
    if tu.content_type == "compositor" and tu.texture is not None:
        ctx.warning(obj, "this texture unit reads a compositor texture; its 'texture' line is "
                         "not used", obj.name_tok)
    return tu


# --------------------------------------------------------------------------
# pass
# --------------------------------------------------------------------------

_SCENE_BLEND_TYPES = {
    "add": ("one", "one"), "modulate": ("dest_colour", "zero"),
    "colour_blend": ("src_colour", "one_minus_src_colour"),
    "alpha_blend": ("src_alpha", "one_minus_src_alpha"),
}
_FACTORS = {f: f for f in BLEND_FACTORS}
_BLEND_OPERATIONS = {k: k for k in ("add", "subtract", "reverse_subtract", "min", "max")}


def _scene_blend(t: PassDef, p: Prop, c: Ctx) -> None:
    b = t.scene_blend
    if len(p.values) == 1:
        b.src, b.dst = choice(p, 0, _SCENE_BLEND_TYPES,
                              "add|modulate|colour_blend|alpha_blend (or two blend factors)")
    else:
        b.src, b.dst = choice(p, 0, _FACTORS), choice(p, 1, _FACTORS)


def _separate_scene_blend(t: PassDef, p: Prop, c: Ctx) -> None:
    b = t.scene_blend
    if len(p.values) == 2:
        b.src, b.dst = choice(p, 0, _SCENE_BLEND_TYPES)
        b.src_alpha, b.dst_alpha = choice(p, 1, _SCENE_BLEND_TYPES)
    elif len(p.values) == 4:
        b.src, b.dst = choice(p, 0, _FACTORS), choice(p, 1, _FACTORS)
        b.src_alpha, b.dst_alpha = choice(p, 2, _FACTORS), choice(p, 3, _FACTORS)
    else:
        raise BadValue(p.values[-1], f"'separate_scene_blend' expects 2 blend types or 4 blend "
                                     f"factors, got {len(p.values)} arguments")


def _scene_blend_op(t: PassDef, p: Prop, c: Ctx) -> None:
    t.scene_blend.op = choice(p, 0, _BLEND_OPERATIONS)


def _separate_scene_blend_op(t: PassDef, p: Prop, c: Ctx) -> None:
    t.scene_blend.op = choice(p, 0, _BLEND_OPERATIONS)
    t.scene_blend.op_alpha = choice(p, 1, _BLEND_OPERATIONS)


def _colour_prop(field: str, default_alpha: float) -> Keyword:
    def h(t: PassDef, p: Prop, c: Ctx) -> None:
        if p.values[0].value == "vertexcolour":
            if len(p.values) > 1:
                raise BadValue(p.values[1], f"'{field} vertexcolour' takes no further arguments")
            t.attributes[field] = ("vertexcolour",)
            return
        setattr(t, field, colour(p, c, default_alpha))
    return Keyword(h, 1, 4, "R G B [A] | vertexcolour")


def _specular(t: PassDef, p: Prop, c: Ctx) -> None:
    vals = p.values
    if vals[0].value == "vertexcolour":
        shininess = number(p, 1, c) if len(vals) > 1 else t.specular[4]
        t.attributes["specular"] = ("vertexcolour",)
        t.specular = t.specular[:4] + (shininess,)
        return
    if len(vals) < 4:
        raise BadValue(vals[-1], f"'specular' expects R G B A [SHININESS] (or R G B SHININESS), "
                                 f"got {len(vals)} values")
    nums = [number(p, k, c) for k in range(len(vals))]
    if len(nums) == 4:                 # R G B SHININESS
        t.specular = (nums[0], nums[1], nums[2], 1.0, nums[3])
    else:
        t.specular = (nums[0], nums[1], nums[2], nums[3], nums[4])


def _depth_bias(t: PassDef, p: Prop, c: Ctx) -> None:
    constant = number(p, 0, c)
    slope = number(p, 1, c) if len(p.values) > 1 else 0.0
    t.depth_bias = (constant, slope)


def _alpha_rejection(t: PassDef, p: Prop, c: Ctx) -> None:
    func = choice(p, 0, COMPARE_FUNCTIONS)
    value = integer(p, 1, c, "a value 0..255", unsigned=True) if len(p.values) > 1 else \
        t.alpha_rejection[1]
    if value > 255:
        raise BadValue(p.values[1], f"'alpha_rejection' value must be 0..255, got {value}")
    t.alpha_rejection = (func, float(value))


def _colour_write(t: PassDef, p: Prop, c: Ctx) -> None:
    if len(p.values) == 1:
        t.colour_write = boolean(p)
    elif len(p.values) == 4:
        mask = [boolean(p, k) for k in range(4)]
        t.colour_write = any(mask)
        t.attributes["colour_write"] = tuple(v.value for v in p.values)
    else:
        raise BadValue(p.values[1], f"'colour_write' expects 1 argument (on|off) or 4 (R G B A "
                                    f"on|off), got {len(p.values)}")


_LIGHT_TYPES = ("point", "directional", "spot")


def _iteration(t: PassDef, p: Prop, c: Ctx) -> None:
    v = [x.value for x in p.values]
    first = v[0]
    if first == "once":
        if len(v) > 1:
            raise BadValue(p.values[1], "'iteration once' takes no further arguments")
    elif first == "once_per_light":
        if len(v) > 2:
            raise BadValue(p.values[2], "'iteration once_per_light' takes at most a light type")
        if len(v) == 2:
            choice(p, 1, {k: k for k in _LIGHT_TYPES})
    elif first[:1].isdigit():
        integer(p, 0, c, "an iteration count", unsigned=True)
        if len(v) > 1:
            mode = choice(p, 1, {"per_light": "per_light", "per_n_lights": "per_n_lights"})
            k = 2
            if mode == "per_n_lights":
                integer(p, 2, c, "a light count", unsigned=True)
                k = 3
            if len(v) > k:
                choice(p, k, {x: x for x in _LIGHT_TYPES})
            if len(v) > k + 1:
                raise BadValue(p.values[k + 1], "too many arguments for 'iteration'")
    else:
        raise BadValue(p.values[0], f"'iteration' expects once, once_per_light or a number, "
                                    f"got '{first}'")
    t.iteration = tuple(v)


def _check_fog(p: Prop, c: Ctx) -> None:
    boolean(p, 0)
    if len(p.values) > 1:
        check_choice(1, ("none", "linear", "exp", "exp2"))(p, c)
    check_numbers(2)(p, c)


def _check_point_attenuation(p: Prop, c: Ctx) -> None:
    boolean(p, 0)
    check_numbers(1)(p, c)


def _check_transparent_sorting(p: Prop, c: Ctx) -> None:
    if p.values[0].value != "force":
        boolean(p, 0)


def _check_vendor_rule(p: Prop, c: Ctx) -> None:
    check_choice(0, ("include", "exclude"))(p, c)
    if len(p.values) > 2:
        boolean(p, 2)


PASS = KeywordTable("pass", {
    "depth_check": flag("depth_check"),
    "depth_write": flag("depth_write"),
    "depth_func": enum("depth_func", COMPARE_FUNCTIONS),
    "depth_bias": Keyword(_depth_bias, 1, 2, "CONSTANT [SLOPE]"),
    "iteration_depth_bias": keep(1, 1, "number", check_numbers()),
    "cull_hardware": enum("cull_hardware", {"clockwise": "clockwise",
                                            "anticlockwise": "anticlockwise", "none": "none"}),
    "cull_software": enum("cull_software", {"back": "back", "front": "front", "none": "none"}),
    "lighting": flag("lighting"),
    "colour_write": Keyword(_colour_write, 1, 4, "on|off, or R G B A"),
    "polygon_mode": enum("polygon_mode", {"solid": "solid", "wireframe": "wireframe",
                                          "points": "points"}),
    "polygon_mode_overrideable": keep(1, 1, "on|off", lambda p, c: boolean(p)),
    "scene_blend": Keyword(_scene_blend, 1, 2, "add|modulate|colour_blend|alpha_blend, or "
                                               "SRC_FACTOR DST_FACTOR"),
    "separate_scene_blend": Keyword(_separate_scene_blend, 2, 4, "TYPE ALPHA_TYPE, or 4 factors"),
    "scene_blend_op": Keyword(_scene_blend_op, 1, 1, "|".join(_BLEND_OPERATIONS)),
    "separate_scene_blend_op": Keyword(_separate_scene_blend_op, 2, 2, "OP ALPHA_OP"),
    "alpha_rejection": Keyword(_alpha_rejection, 1, 2, "FUNCTION [VALUE]"),
    "alpha_to_coverage": keep(1, 1, "on|off", lambda p, c: boolean(p)),
    "ambient": _colour_prop("ambient", 1.0),
    "diffuse": _colour_prop("diffuse", 1.0),
    "emissive": _colour_prop("emissive", 1.0),
    "specular": Keyword(_specular, 1, 5, "R G B A [SHININESS] | vertexcolour [SHININESS]"),
    "iteration": Keyword(_iteration, 1, 4, "once | once_per_light [TYPE] | N [per_light ...]"),
    "shading": keep(1, 1, "flat|gouraud|phong", check_choice(0, ("flat", "gouraud", "phong"))),
    "illumination_stage": keep(1, 1, "ambient|per_light|decal",
                               check_choice(0, ("ambient", "per_light", "decal"))),
    "normalise_normals": keep(1, 1, "on|off", lambda p, c: boolean(p)),
    "transparent_sorting": keep(1, 1, "on|off|force", _check_transparent_sorting),
    "light_scissor": keep(1, 1, "on|off", lambda p, c: boolean(p)),
    "light_clip_planes": keep(1, 1, "on|off", lambda p, c: boolean(p)),
    "max_lights": keep(1, 1, "N", lambda p, c: integer(p, 0, c, unsigned=True)),
    "start_light": keep(1, 1, "N", lambda p, c: integer(p, 0, c, unsigned=True)),
    "light_mask": keep(1, 1, "MASK", lambda p, c: integer(p, 0, c, unsigned=True)),
    "fog_override": keep(1, 8, "on|off [TYPE R G B DENSITY START END]", _check_fog),
    "line_width": keep(1, 1, "number", check_numbers()),
    "point_size": keep(1, 1, "number", check_numbers()),
    "point_sprites": keep(1, 1, "on|off", lambda p, c: boolean(p)),
    "point_size_attenuation": keep(1, 4, "on|off [CONSTANT LINEAR QUADRATIC]",
                                   _check_point_attenuation),
    "point_size_min": keep(1, 1, "number", check_numbers()),
    "point_size_max": keep(1, 1, "number", check_numbers()),
}, objects=("texture_unit", "rtshader_system", *PROGRAM_REF_CLASSES, *PROGRAM_CLASSES,
            "shadow_caster_vertex_program_ref", "shadow_caster_fragment_program_ref",
            "shadow_receiver_vertex_program_ref", "shadow_receiver_fragment_program_ref"))

_SHADOW_REFS = ("shadow_caster_vertex_program_ref", "shadow_caster_fragment_program_ref",
                "shadow_receiver_vertex_program_ref", "shadow_receiver_fragment_program_ref")


def translate_rtshader(obj: Obj, ctx: Ctx, ps: PassDef) -> None:
    """``rtshader_system [SCHEME] { PROPERTY VALUE... }``: kept as written, one
    block per scheme (a later block of the same scheme adds to it, as OGRE's
    RTSS adds sub-render states to one render state per scheme). Which
    properties are supported is decided where the programs are generated,
    so that ``check`` of OGRE's corpus accepts every block OGRE accepts."""
    block = next((b for b in ps.rtshader if b.scheme == obj.name), None)
    if block is None:
        block = RtssDef(obj.name, loc=obj.loc(obj.name_tok))
        ps.rtshader.append(block)
    for c in obj.children:
        if isinstance(c, Prop):
            block.properties.append(RtssPropDef(c.key.value, tuple(v.value for v in c.values),
                                                c.loc()))
        else:
            ctx.error(c, f"'rtshader_system' takes properties, not a '{c.cls}' object")


def translate_pass(obj: Obj, ctx: Ctx, material: str) -> PassDef:
    ps = PassDef(name=obj.name, loc=obj.loc(obj.name_tok))
    where = f"pass of material '{material}'"
    for c in obj.children:
        if isinstance(c, Prop):
            PASS.apply(ps, c, ctx)
            continue
        cls = c.cls
        if cls == "texture_unit":
            ps.texture_units.append(translate_texture_unit(c, ctx, f"material '{material}'"))
        elif cls == "rtshader_system":
            translate_rtshader(c, ctx, ps)
        elif cls in PROGRAM_REF_CLASSES:
            ref = translate_program_ref(c, ctx)
            if ref is not None:
                # a later reference replaces an earlier one (that is how a
                # derived material swaps its base's program)
                ps.programs[ref.stage] = ref
        elif cls in PROGRAM_CLASSES:
            # a program declared inside a pass is also used by it (OGRE 1.12)
            prog = translate_program(c, ctx)
            if prog is not None:
                if ctx.out is not None:
                    ctx.out.programs.append(prog)
                from compositor.defs.model import ProgramRefDef
                ps.programs[prog.stage] = ProgramRefDef(prog.stage, prog.name, [], loc=prog.loc)
        elif cls in _SHADOW_REFS:
            ctx.warning(c, f"'{cls}' is deprecated; use the technique's shadow_caster_material "
                           f"or shadow_receiver_material")
            if c.name:
                ps.attributes[cls] = (c.name,)
        else:
            ctx.unknown_object(c, where, PASS.objects)
    return ps


# --------------------------------------------------------------------------
# technique, material
# --------------------------------------------------------------------------

def _lod_index(t: TechniqueDef, p: Prop, c: Ctx) -> None:
    value = integer(p, 0, c, "a LOD index 0..65535", unsigned=True)
    if value > 0xFFFF:
        raise BadValue(p.values[0], f"'lod_index' must be 0..65535, got {value}")
    t.lod_index = value


TECHNIQUE = KeywordTable("technique", {
    "scheme": string("scheme", "SCHEME"),
    "lod_index": Keyword(_lod_index, 1, 1, "N"),
    "shadow_caster_material": keep(1, 1, "MATERIAL"),
    "shadow_receiver_material": keep(1, 1, "MATERIAL"),
    "gpu_vendor_rule": keep(2, 2, "include|exclude VENDOR", _check_vendor_rule),
    "gpu_device_rule": keep(2, 3, "include|exclude PATTERN [CASE_SENSITIVE]", _check_vendor_rule),
}, objects=("pass",))


def translate_technique(obj: Obj, ctx: Ctx, material: str) -> TechniqueDef:
    tech = TechniqueDef(name=obj.name, loc=obj.loc(obj.name_tok))
    for c in obj.children:
        if isinstance(c, Prop):
            TECHNIQUE.apply(tech, c, ctx)
        elif c.cls == "pass":
            tech.passes.append(translate_pass(c, ctx, material))
        else:
            ctx.unknown_object(c, f"technique of material '{material}'", TECHNIQUE.objects)
    return tech


def _receive_shadows(t: MaterialDef, p: Prop, c: Ctx) -> None:
    t.receive_shadows = boolean(p)


MATERIAL = KeywordTable("material", {
    "receive_shadows": Keyword(_receive_shadows, 1, 1, "on|off"),
    "transparency_casts_shadows": keep(1, 1, "on|off", lambda p, c: boolean(p)),
    "lod_values": keep(1, None, "VALUE...", check_numbers()),
    "lod_distances": keep(1, None, "DISTANCE...", check_numbers(), deprecated="'lod_values'"),
    "lod_strategy": keep(1, 1, "distance_box|distance_sphere|pixel_count|screen_ratio_pixel_count",
                         check_choice(0, ("distance", "distance_box", "distance_sphere",
                                          "pixel_count", "screen_ratio_pixel_count"))),
    "set_texture_alias": keep(2, 2, "ALIAS TEXTURE", deprecated="'set $variable value'"),
}, objects=("technique",))


def translate_material(obj: Obj, ctx: Ctx) -> MaterialDef | None:
    if not obj.name:
        ctx.error(obj, "material needs a name: 'material NAME { ... }'")
        return None
    if obj.values:
        ctx.error(obj, f"material '{obj.name}' takes only a name (and ': BASE'); unexpected "
                       f"'{obj.values[0].value}'", obj.values[0])
    mat = MaterialDef(obj.name, group=ctx.group, origin=ctx.origin, loc=obj.loc(obj.name_tok))
    for c in obj.children:
        if isinstance(c, Prop):
            MATERIAL.apply(mat, c, ctx)
        elif c.cls == "technique":
            mat.techniques.append(translate_technique(c, ctx, obj.name))
        else:
            ctx.unknown_object(c, f"material '{obj.name}'", MATERIAL.objects)
    return mat
