"""A pass without programs -> the FFP templates' defines and parameters.

:func:`generate` reads the pass's fixed-function state (and the
``rtshader_system`` block of the scheme it is drawn in) and returns the two
programs OGRE's RTSS would make of it, as program definitions whose source
is ``FFP_vp.glsl`` / ``FFP_fp.glsl`` in :data:`FFP_GROUP` and whose
``defines`` specialise the template. Supported, as OGRE 1.12's RTSS draws it:

- ``lighting on|off``; ``ambient``, ``diffuse``, ``specular``, ``emissive``
  (colours or ``vertexcolour``), per-pixel lighting of the scene's light;
- up to :data:`MAX_UNITS` 1D, 2D, 3D and cube texture units: ``colour_op``,
  ``colour_op_ex``, ``alpha_op_ex`` (every operation and source of OGRE's,
  manual colours and factors included; a unit whose operations read no texel
  samples nothing, :attr:`FfpPrograms.samples`), ``tex_coord_set``,
  ``scroll``, ``scale``, ``rotate``, ``transform``, and driven by the frame's
  ``time`` as OGRE's controllers drive them: ``scroll_anim``, ``rotate_anim``,
  ``wave_xform`` (every transform and waveform), ``anim_texture`` (both
  forms; its later frames bind units after the pass's own,
  :attr:`FfpPrograms.frames`); ``env_map spherical|planar`` (planar is
  spherical in OGRE 1.12's RTSS), ``cubic_reflection|cubic_normal``;
- fog: ``fog_override``, or the scene's fog (:class:`compositor.scene.model.Fog`),
  linear, exp and exp2, per vertex as OGRE's RTSS;
- ``alpha_rejection``; ``scene_blend``, ``depth_*``, ``cull_hardware``,
  ``colour_write`` are render state, applied as for any pass;
- ``rtshader_system { lighting_stage gbuffer ... }`` (:mod:`compositor.ffp.rtss`).

What changes the picture and is not emulated (point sprites, shadow and
vertex-stage texture units, 2D array textures, the RTSS's other stages) is
:class:`Unsupported`, naming the property at its line.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from compositor.defs.model import (GpuProgramDef, MaterialDef, ParamDef, PassDef,
                                   TextureUnitDef)
from compositor.errors import SourceLoc
from compositor.ffp import rtss
from compositor.resource_groups import ResourceGroup, data_root

#: The resource group the templates are looked up in (OGRE's own group).
FFP_GROUP = "OgreInternal/FFP"
VERTEX_SOURCE = "FFP_vp.glsl"
FRAGMENT_SOURCE = "FFP_fp.glsl"
#: Texture units a generated pass may have (the templates' unrolled stages).
MAX_UNITS = 4
#: Texture coordinate sets the vertex template reads.
MAX_UV_SETS = 4

# Codes shared with shaders/FFP/FFP_fp.glsl.
_OPS = {"source1": 0, "source2": 1, "modulate": 2, "modulate_x2": 3, "modulate_x4": 4,
        "add": 5, "add_signed": 6, "add_smooth": 7, "subtract": 8, "blend_diffuse_alpha": 9,
        "blend_texture_alpha": 10, "blend_current_alpha": 11, "blend_manual": 12,
        "dotproduct": 13, "blend_diffuse_colour": 14}
_SOURCES = {"src_current": 0, "src_texture": 1, "src_diffuse": 2, "src_specular": 3,
            "src_manual": 4}
#: ``colour_op`` as OGRE's TextureUnitState::setColourOperation spells it out
#: (the alpha operation stays modulate).
_COLOUR_OP = {"replace": "source1", "add": "add", "modulate": "modulate",
              "alpha_blend": "blend_texture_alpha"}
_COMPARE = {"always_fail": "false", "always_pass": "true", "less": "<", "less_equal": "<=",
            "equal": "==", "not_equal": "!=", "greater_equal": ">=", "greater": ">"}
#: Sampler and lookup function of each texture type (shaders/FFP/FFP_fp.glsl).
#: A 1D image is a one-row 2D texture here (the executor makes no 1D ones).
_SAMPLERS = {"1d": "sampler2D", "2d": "sampler2D", "3d": "sampler3D", "cubic": "samplerCube"}
_LOOKUPS = {"1d": "ffpLookup1D", "2d": "ffpLookup2D", "3d": "ffpLookup3D", "cubic": "texture"}
#: ``wave_xform`` codes shared with shaders/FFP/FFP_vp.glsl (ffpAnimated).
_WAVE_TARGETS = {"scroll_x": 0, "scroll_y": 1, "scale_x": 2, "scale_y": 3, "rotate": 4}
_WAVEFORMS = {"sine": 0, "triangle": 1, "square": 2, "sawtooth": 3, "inverse_sawtooth": 4}
#: One wave per transform type, as OGRE keeps them (five types; four fit a
#: mat4 of the template, and no corpus unit has more than two).
MAX_WAVES = 4
#: Frames of one ``anim_texture`` (each binds a texture unit of its own).
MAX_FRAMES = 16
#: ``fog_override`` / scene fog modes, shared with the templates (FFP_FOG_MODE).
_FOG_MODES = {"none": 0, "linear": 1, "exp": 2, "exp2": 3}


class Unsupported(Exception):
    """A fixed-function feature no generated program here draws."""

    def __init__(self, message: str, loc: SourceLoc | None) -> None:
        super().__init__(message)
        self.message = message
        self.loc = loc


@dataclass
class FfpPrograms:
    """The generated stages of one pass, as program definitions."""

    vertex: GpuProgramDef
    fragment: GpuProgramDef
    #: The texture units whose texel the fragment stage reads: a unit whose
    #: colour and alpha operations take only manual colours, the diffuse,
    #: specular or current colour samples nothing, and needs no texture.
    samples: frozenset[int] = frozenset()
    #: Frames of multi-frame ``anim_texture`` units beyond their first, as
    #: (unit, file): the front end binds them, in this order, to the texture
    #: units after the pass's own.
    frames: tuple[tuple[int, str], ...] = ()


def anim_frames(tu: TextureUnitDef) -> tuple[str, ...]:
    """The frame files of an ``anim_texture`` unit, as OGRE names them: the
    short form ``NAME.EXT N DURATION`` is ``NAME_0.EXT`` .. ``NAME_{N-1}.EXT``;
    the long form lists them. Empty for a unit without one."""
    vals = tu.attributes.get("anim_texture", ())
    if not vals:
        return ()
    if len(vals) == 3 and vals[1][:1].isdigit():
        stem, dot, ext = vals[0].rpartition(".")
        stem, ext = (stem, dot + ext) if dot else (vals[0], "")
        return tuple(f"{stem}_{i}{ext}" for i in range(max(int(float(vals[1])), 1)))
    return tuple(vals[:-1])


def _waves(tu: TextureUnitDef) -> list[tuple]:
    """The unit's ``wave_xform`` effects, one per transform type (a later
    line of a type replaces the earlier, as OGRE's setTransformAnimation)."""
    vals = tu.attributes.get("wave_xform", ())
    by_type: dict[str, tuple] = {}
    for i in range(0, len(vals) - 5, 6):
        kind, form, *numbers = vals[i:i + 6]
        by_type.pop(kind, None)
        by_type[kind] = (kind, form, *(float(v) for v in numbers))
    return list(by_type.values())


def shader_group() -> ResourceGroup:
    """Where the templates are: the package's ``shaders/FFP``."""
    group = ResourceGroup(FFP_GROUP)
    group.add_location("FileSystem", data_root() / "shaders" / "FFP")
    return group


def _auto(name: str, auto: str, loc: SourceLoc, *extra: float) -> ParamDef:
    return ParamDef("named_auto", name=name, auto=auto, extra=tuple(extra), loc=loc)


def _named(name: str, type_: str, values: tuple, loc: SourceLoc) -> ParamDef:
    return ParamDef("named", name=name, type=type_, values=tuple(values), loc=loc)


def _mat4(columns) -> str:
    """A GLSL mat4 constant from four columns."""
    return "mat4(" + ", ".join(f"{float(v):.9g}" for c in columns for v in c) + ")"


def _vec4(values) -> str:
    """A GLSL vec4 constant; the pass's constants go into the program text
    (not parameters a user could set, and equal passes still share it)."""
    return "vec4(" + ", ".join(f"{float(v):.9g}" for v in values) + ")"


def _unsupported(material: str, what: str, loc: SourceLoc | None) -> Unsupported:
    # the caller names the material ("material 'M' has no technique ...: ")
    return Unsupported(f"{what} in a pass without programs is not supported (give the pass "
                       f"GLSL programs)", loc)


def generate(material: MaterialDef, p: PassDef, scheme: str = "") -> FfpPrograms:
    """The programs OGRE's RTSS makes of pass ``p`` of ``material`` when it is
    drawn in material scheme ``scheme``. Raises :class:`Unsupported`."""
    name = material.name
    try:
        state = rtss.read(rtss.block_for(p, scheme))
    except rtss.RtssError as exc:
        raise Unsupported(exc.message, exc.loc) from None
    _check_pass_state(p, name)
    vdefs: dict[str, str] = {}
    fdefs: dict[str, str] = {}
    vparams = [_auto("ffpWorldViewProj", "worldviewproj_matrix", p.loc)]
    fparams: list[ParamDef] = []

    gbuffer = state.gbuffer
    # OGRE's GBuffer sub-render state takes the lighting stage's place.
    lighting = p.lighting and not gbuffer
    view_space = lighting or any(g in rtss.VIEW_SPACE_LAYOUTS for g in gbuffer)
    if view_space:
        for d in (vdefs, fdefs):
            d["FFP_VIEW_SPACE"] = ""
        vparams += [_auto("ffpWorldView", "worldview_matrix", p.loc),
                    _auto("ffpNormalMatrix", "inverse_transpose_worldview_matrix", p.loc)]
    tracked = [c for c in ("ambient", "diffuse", "specular", "emissive")
               if p.attributes.get(c) == ("vertexcolour",)]
    if tracked:
        for d in (vdefs, fdefs):
            d["FFP_VERTEX_COLOUR"] = ""
        for c in tracked:
            fdefs[f"FFP_TRACK_{c.upper()}"] = ""
    if lighting:
        fdefs["FFP_LIGHTING"] = ""
        fparams += [_auto("ffpAmbientLight", "ambient_light_colour", p.loc),
                    _auto("ffpSurfaceAmbient", "surface_ambient_colour", p.loc),
                    _auto("ffpSurfaceDiffuse", "surface_diffuse_colour", p.loc),
                    _auto("ffpSurfaceEmissive", "surface_emissive_colour", p.loc),
                    _auto("ffpLightDiffuse", "light_diffuse_colour", p.loc, 0),
                    _auto("ffpLightPosition", "light_position_view_space", p.loc, 0),
                    _auto("ffpLightAttenuation", "light_attenuation", p.loc, 0)]
        # As OGRE's RTSS: specular only for a non-black colour and a shininess.
        if "specular" in tracked or (any(p.specular[:3]) and p.specular[4] > 0):
            fdefs["FFP_SPECULAR"] = ""
            fparams += [_auto("ffpSurfaceSpecular", "surface_specular_colour", p.loc),
                        _auto("ffpShininess", "surface_shininess", p.loc),
                        _auto("ffpLightSpecular", "light_specular_colour", p.loc, 0)]

    codes = [rtss.GBUFFER_LAYOUTS[g] for g in gbuffer] + [0, 0]
    fdefs.update(FFP_GBUFFER=str(len(gbuffer)), FFP_GBUFFER_0=str(codes[0]),
                 FFP_GBUFFER_1=str(codes[1]))
    if "normal_viewdepth" in gbuffer:
        fparams.append(_auto("ffpFarClip", "far_clip_distance", state.loc or p.loc))
    if "diffuse_specular" in gbuffer:
        fparams += [_auto("ffpGBufferDiffuse", "surface_diffuse_colour", p.loc),
                    _auto("ffpGBufferShininess", "surface_shininess", p.loc)]

    units = p.texture_units
    if len(units) > MAX_UNITS:
        raise _unsupported(name, f"{len(units)} texture units (at most {MAX_UNITS})",
                           units[MAX_UNITS].loc)
    uv_sets = 0
    samples = set()
    frames: list[tuple[int, int, str]] = []
    for k, tu in enumerate(units):
        uv_sets = max(uv_sets, _unit(name, k, tu, vdefs, fdefs, vparams, fparams,
                                     frames) + 1)
        if f"FFP_SAMPLER{k}" in fdefs:
            samples.add(k)
    # the frames of animated textures after the pass's own units, in order
    for extra, (k, i, _) in enumerate(frames):
        fparams.append(_named(f"ffpTex{k}_{i}", "int", (len(units) + extra,), units[k].loc))
        samples.add(len(units) + extra)
    for d in (vdefs, fdefs):
        d["FFP_UNITS"] = str(len(units))
    vdefs["FFP_UV_SETS"] = str(uv_sets)

    if not gbuffer:
        _fog(p, vdefs, fdefs, vparams, fparams)

    func, value = p.alpha_rejection
    if func != "always_pass":
        cmp = _COMPARE[func]
        fdefs["FFP_ALPHA_PASSES(a)"] = (f"({cmp})" if cmp in ("true", "false") else
                                        f"((a) {cmp} {value / 255.0:.9g})")

    origin = material.origin
    tag = f"{name}#ffp"
    return FfpPrograms(
        GpuProgramDef(f"{tag}_vp", "vertex", ("glsl",), source=VERTEX_SOURCE,
                      default_params=vparams, defines=vdefs, origin=origin, loc=p.loc),
        GpuProgramDef(f"{tag}_fp", "fragment", ("glsl",), source=FRAGMENT_SOURCE,
                      default_params=fparams, defines=fdefs, origin=origin, loc=p.loc),
        frozenset(samples), tuple((k, f) for k, _, f in frames))


def _fog(p: PassDef, vdefs: dict, fdefs: dict, vparams: list, fparams: list) -> None:
    """Fog as OGRE 1.12's RTSS computes it: per vertex from the clip-space w
    (the view depth), clamped, then the colour blends towards the fog colour.
    ``fog_override true MODE R G B DENSITY START END`` fixes it for the pass
    (``fog_override true`` alone: no fog); otherwise the scene's fog applies,
    its mode given by the scene draw (COMPOSITOR_FOG_MODE)."""
    fog = p.attributes.get("fog_override", ("false",))
    if fog[0] in ("on", "true", "yes"):
        mode = fog[1] if len(fog) > 1 else "none"
        if mode == "none":
            return
        r, g, b, density, start, end = (list(float(v) for v in fog[2:8])
                                        + [1.0, 1.0, 1.0, 0.001, 0.0, 1.0][len(fog) - 2:])
        span = end - start
        for d in (vdefs, fdefs):
            d["FFP_FOG_MODE"] = str(_FOG_MODES[mode])
        vdefs["FFP_FOG_PARAMS"] = _vec4((density, start, end, 1.0 / span if span else 0.0))
        fdefs["FFP_FOG_COLOUR"] = _vec4((r, g, b, 1.0))
        return
    for d in (vdefs, fdefs):
        d["FFP_FOG_SCENE"] = ""
    vparams.append(_auto("ffpFogParams", "fog_params", p.loc))
    fparams.append(_auto("ffpFogColour", "fog_colour", p.loc))


def _check_pass_state(p: PassDef, material: str) -> None:
    for key in ("point_sprites",):
        v = p.attributes.get(key)
        if v and v[0] in ("on", "true", "yes"):
            raise _unsupported(material, f"'{key} on'", p.loc)


def _unit(material: str, k: int, tu: TextureUnitDef, vdefs: dict, fdefs: dict,
          vparams: list, fparams: list, frames: list) -> int:
    """Defines and parameters of texture unit ``k``; returns its uv set.
    ``frames`` gets the frame files of a multi-frame ``anim_texture`` beyond
    its first, each bound to a texture unit after the pass's own."""
    loc = tu.loc
    if tu.unordered_access_mip is not None:
        raise _unsupported(material, "'unordered_access_mip' (unordered access)", loc)
    if tu.binding_type == "vertex":
        raise _unsupported(material, "a vertex-stage texture unit (binding_type vertex)", loc)
    if tu.content_type == "shadow":
        raise _unsupported(material, "a shadow texture unit", loc)
    ttype = tu.texture_type if tu.content_type != "compositor" else "2d"
    if tu.texture and ttype not in _SAMPLERS:
        raise _unsupported(material, f"a {ttype} texture", tu.texture_loc or loc)
    env = tu.attributes.get("env_map", ("off",))[0]
    if not tu.texture and tu.content_type == "named" and env.startswith("cubic"):
        ttype = "cubic"        # a cube map assigned by code (OGRE's Examples/DynamicCubeMap)
    cube = ttype == "cubic"
    if env != "off" and (env.startswith("cubic")) != cube:
        raise _unsupported(material, f"'env_map {env}' on a {'cubic' if cube else ttype} "
                                     f"texture", loc)
    if env in ("spherical", "planar") and ttype != "2d":
        raise _unsupported(material, f"'env_map {env}' on a {ttype} texture", loc)
    if tu.tex_coord_set >= MAX_UV_SETS:
        raise _unsupported(material, f"tex_coord_set {tu.tex_coord_set} (sets 0.."
                                     f"{MAX_UV_SETS - 1} are)", loc)
    uv = f"uv{tu.tex_coord_set}"
    fdefs[f"FFP_SAMPLER{k}"] = _SAMPLERS[ttype]
    fdefs[f"FFP_LOOKUP{k}"] = _LOOKUPS[ttype]
    if cube:
        vdefs[f"FFP_CUBE{k}"] = ""
        if env in ("cubic_reflection", "cubic_normal"):
            vdefs[f"FFP_UV{k}"] = ("ffpCubeReflect()" if env == "cubic_reflection"
                                   else "ffpCubeNormal()")
            flag = "FFP_ENV_CUBE" if env == "cubic_reflection" else "FFP_ENV_NORMAL"
            if flag not in vdefs:
                vdefs[flag] = ""
                vparams += ([_auto("ffpWorldCube", "world_matrix", loc),
                             _auto("ffpViewCube", "view_matrix", loc),
                             _auto("ffpWorldITCube", "inverse_transpose_world_matrix", loc)]
                            if env == "cubic_reflection" else
                            [_auto("ffpViewNormalEnv", "view_matrix", loc),
                             _auto("ffpWorldViewITNormalEnv",
                                   "inverse_transpose_worldview_matrix", loc)])
        else:
            # a sky box's three-component coordinates
            vdefs[f"FFP_UV{k}"] = f"{uv}.xyz"
    elif env in ("spherical", "planar"):
        # OGRE 1.12's RTSS generates a planar map as a spherical one
        vdefs[f"FFP_UV{k}"] = "vec3(ffpSphereMap(), 0.0)"
        if "FFP_ENV_SPHERE" not in vdefs:
            vdefs["FFP_ENV_SPHERE"] = ""
            vparams += [_auto("ffpWorld", "world_matrix", loc),
                        _auto("ffpView", "view_matrix", loc),
                        _auto("ffpWorldViewIT", "inverse_transpose_worldview_matrix", loc)]
    else:
        vdefs[f"FFP_UV{k}"] = f"{uv}.xyz" if ttype == "3d" else f"vec3({uv}.xy, 0.0)"
    row_u, row_v = _texture_matrix(tu)
    vdefs[f"FFP_TEXMAT_U{k}"] = _vec4(row_u)
    vdefs[f"FFP_TEXMAT_V{k}"] = _vec4(row_v)
    waves = _waves(tu)
    if {"scroll_anim", "rotate_anim"} & set(tu.attributes) or waves:
        if "transform" in tu.attributes:
            raise _unsupported(material, "'transform' with scroll_anim, rotate_anim or "
                                         "wave_xform", loc)
        if len(waves) > MAX_WAVES:      # the translator allows one per transform type
            raise _unsupported(material, f"{len(waves)} wave_xform", loc)
        vdefs[f"FFP_TEXANIM{k}"] = ""
        if "FFP_TEXANIM" not in vdefs:
            vdefs["FFP_TEXANIM"] = ""
            vparams.append(_auto("ffpTime", "time", loc))
        su, sv = (float(v) for v in tu.attributes.get("scale", ("1", "1")))
        du, dv = (float(v) for v in tu.attributes.get("scroll", ("0", "0")))
        speed_u, speed_v = (float(v) for v in tu.attributes.get("scroll_anim", ("0", "0")))
        turns = float(tu.attributes.get("rotate_anim", ("0",))[0])
        angle = math.radians(float(tu.attributes.get("rotate", ("0",))[0]))
        vdefs[f"FFP_TEXSTATIC{k}"] = _vec4((su, sv, du, dv))
        vdefs[f"FFP_TEXSPEED{k}"] = _vec4((speed_u, speed_v, turns, angle))
        cols_a: list[tuple[float, ...]] = [
            (_WAVE_TARGETS[w[0]], _WAVEFORMS[w[1]], w[2], w[3]) for w in waves]
        cols_b: list[tuple[float, ...]] = [(w[4], w[5], 0.0, 0.0) for w in waves]
        cols_a += [(-1.0, 0.0, 0.0, 0.0)] * (MAX_WAVES - len(waves))
        cols_b += [(0.0, 0.0, 0.0, 0.0)] * (MAX_WAVES - len(waves))
        vdefs[f"FFP_TEXWAVE_A{k}"] = _mat4(cols_a)
        vdefs[f"FFP_TEXWAVE_B{k}"] = _mat4(cols_b)
    names = anim_frames(tu)
    seconds = float(tu.attributes["anim_texture"][-1]) if names else 0.0
    if len(names) > 1 and seconds != 0.0:
        # OGRE's texture animator: frame int(n * (t mod duration) / duration)
        if len(names) > MAX_FRAMES:
            raise _unsupported(material, f"'anim_texture' of {len(names)} frames (at most "
                                         f"{MAX_FRAMES})", tu.texture_loc or loc)
        if ttype != "2d":
            raise _unsupported(material, f"'anim_texture' of {ttype} textures",
                               tu.texture_loc or loc)
        fdefs[f"FFP_FRAMES{k}"] = str(len(names))
        fdefs[f"FFP_FRAMETIME{k}"] = f"{seconds:.9g}"
        fdefs[f"FFP_FRAME_SAMPLERS{k}"] = " ".join(f"FFP_FRAME_SAMPLER({k}, {i})"
                                                  for i in range(1, len(names)))
        fdefs[f"FFP_FRAME_CASES{k}"] = " ".join(f"FFP_FRAME_CASE({k}, {i})"
                                               for i in range(1, len(names)))
        fdefs[f"FFP_LOOKUP{k}"] = f"ffpLookupFrames{k}"
        if "FFP_FRAME_TIME" not in fdefs:
            fdefs["FFP_FRAME_TIME"] = ""
            fparams.append(_auto("ffpFrameTime", "time", loc))
        for i, name in enumerate(names[1:], start=1):
            frames.append((k, i, name))

    cop, c1, c2 = "modulate", "src_texture", "src_current"
    manual1, manual2 = [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]
    factor = [0.0, 0.0, 0.0, 0.0]
    if "colour_op" in tu.attributes:
        cop = _COLOUR_OP[tu.attributes["colour_op"][0]]
    if "colour_op_ex" in tu.attributes:
        cop, c1, c2, rest = _op_ex(tu.attributes["colour_op_ex"])
        rest = list(rest)
        if cop == "blend_manual" and rest:
            factor[0] = rest.pop(0)
        for src, manual in ((c1, manual1), (c2, manual2)):
            if src == "src_manual":
                rgb, rest = rest[:3], rest[3:]
                manual[:len(rgb)] = rgb
    aop, a1, a2 = "modulate", "src_texture", "src_current"
    if "alpha_op_ex" in tu.attributes:
        aop, a1, a2, rest = _op_ex(tu.attributes["alpha_op_ex"])
        rest = list(rest)
        if aop == "blend_manual" and rest:
            factor[1] = rest.pop(0)
        for src, manual in ((a1, manual1), (a2, manual2)):
            if src == "src_manual" and rest:
                manual[3] = rest.pop(0)
    fdefs[f"FFP_OP{k}"] = ", ".join(str(c) for c in (
        _OPS[cop], _SOURCES[c1], _SOURCES[c2], _OPS[aop], _SOURCES[a1], _SOURCES[a2]))
    fdefs[f"FFP_MANUAL1_{k}"] = _vec4(manual1)
    fdefs[f"FFP_MANUAL2_{k}"] = _vec4(manual2)
    fdefs[f"FFP_FACTOR{k}"] = _vec4(factor)
    if _reads_texel(cop, c1, c2) or _reads_texel(aop, a1, a2):
        fparams.append(_named(f"ffpTex{k}", "int", (k,), loc))
    else:
        # nothing of the texel is used: no sampler, so a unit without a
        # texture (manual colours only) is no missing texture
        del fdefs[f"FFP_SAMPLER{k}"]
        fdefs[f"FFP_LOOKUP{k}"] = "ffpNoTexel"
        for key in ("FFP_FRAMES", "FFP_FRAMETIME", "FFP_FRAME_SAMPLERS", "FFP_FRAME_CASES"):
            fdefs.pop(f"{key}{k}", None)
        frames[:] = [f for f in frames if f[0] != k]
    return tu.tex_coord_set


def _reads_texel(op: str, src1: str, src2: str) -> bool:
    """Whether a colour or alpha operation of a unit uses its texel."""
    used = {"source1": (src1,), "source2": (src2,)}.get(op, (src1, src2))
    return "src_texture" in used or op == "blend_texture_alpha"


def _op_ex(values: tuple[str, ...]) -> tuple[str, str, str, tuple[float, ...]]:
    # the translator checked the words and that the rest are numbers
    return values[0], values[1], values[2], tuple(float(v) for v in values[3:])


def _texture_matrix(tu: TextureUnitDef) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The first two rows of the unit's texture matrix, composed as OGRE's
    TextureUnitState does: scale about the centre (by 1/scale), then
    scroll, then rotation about the centre; or ``transform`` as given."""
    if "transform" in tu.attributes:
        m = [float(v) for v in tu.attributes["transform"]]
        return tuple(m[0:4]), tuple(m[4:8])
    su, sv = (float(v) for v in tu.attributes.get("scale", ("1", "1")))
    du, dv = (float(v) for v in tu.attributes.get("scroll", ("0", "0")))
    angle = math.radians(float(tu.attributes.get("rotate", ("0",))[0]))
    # 3x3 affine in (u, v, 1)
    m = [[1.0 / su if su else 1.0, 0.0, 0.0], [0.0, 1.0 / sv if sv else 1.0, 0.0],
         [0.0, 0.0, 1.0]]
    m[0][2] = 0.5 - 0.5 * m[0][0]
    m[1][2] = 0.5 - 0.5 * m[1][1]
    m[0][2] += du
    m[1][2] += dv
    if angle:
        c, s = math.cos(angle), math.sin(angle)
        rot = [[c, -s, 0.5 - 0.5 * c + 0.5 * s], [s, c, 0.5 - 0.5 * s - 0.5 * c],
               [0.0, 0.0, 1.0]]
        m = [[sum(rot[i][k] * m[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return (m[0][0], m[0][1], 0.0, m[0][2]), (m[1][0], m[1][1], 0.0, m[1][2])
