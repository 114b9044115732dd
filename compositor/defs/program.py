"""GPU programs, their parameters, and shared parameter sets.

Script forms::

    vertex_program NAME LANG [LANG...] {         // fragment_, geometry_, compute_,
        source FILE                               // tessellation_hull_/domain_, ...
        entry_point main
        preprocessor_defines A=1,B
        default_params { PARAM... }
    }
    fragment_program NAME unified { delegate A  delegate B }

    PARAM:  param_named NAME TYPE V...        (TYPE: float, float2..4, int, int2..4,
            param_indexed INDEX TYPE V...      uint.., double.., bool.., matrix4x4,
            param_named_auto NAME AUTO [X]     float16, float4[2], ...)
            param_indexed_auto INDEX AUTO [X]
            shared_params_ref NAME

    shared_params NAME { shared_param_named NAME TYPE [[N]] [V...] }

A parameter's values are stored as many as its type holds (``float3``: 3),
ints as ints; OGRE pads missing values with 0 (we warn) and ignores extra
ones (we warn). Other program properties (``profiles``, ``target``,
``syntax``, ``compile_arguments``, ...) are kept verbatim in ``attributes``.
"""
from __future__ import annotations

import re
from typing import Callable

from compositor.defs import auto_constants as ac
from compositor.defs import slider
from compositor.defs.keywords import (BadValue, Ctx, Keyword, KeywordTable, arg, boolean,
                                      integer, keep, number)
from compositor.defs.model import GpuProgramDef, ParamDef, ProgramRefDef, SharedParamsDef, Stage
from compositor.script.nodes import Obj, Prop
from compositor.script.report import did_you_mean

#: Object class -> stage.
PROGRAM_CLASSES: dict[str, Stage] = {
    "vertex_program": "vertex", "fragment_program": "fragment",
    "geometry_program": "geometry", "tessellation_hull_program": "tessellation_hull",
    "tessellation_domain_program": "tessellation_domain", "compute_program": "compute",
    "mesh_program": "mesh", "task_program": "task",
}
#: ``*_program_ref`` object class -> stage.
PROGRAM_REF_CLASSES: dict[str, Stage] = {f"{k}_ref": v for k, v in PROGRAM_CLASSES.items()}

LANGUAGES = frozenset({"glsl", "glsles", "glslvk", "hlsl", "cg", "asm", "unified", "spirv",
                       "metal", "gles"})
#: Languages whose program properties OGRE checks on a GL render system.
_CHECKED_LANGUAGES = frozenset({"glsl", "glsles", "glslvk", "unified"})


# --------------------------------------------------------------------------
# parameters
# --------------------------------------------------------------------------

# OGRE reads the count with strtol, which stops at the first non-digit: a
# ``float4x4`` (HardwareSkinningShadow.material) is a float4 to OGRE.
_TYPE = re.compile(r"(float|double|uint|int|bool)(\d*)((?:\[\d+\])*)(?:x\d+)?\Z")
_MATRIX = re.compile(r"matrix([234])x([234])\Z")


def param_count(type_name: str) -> int | None:
    """How many values a ``param_named`` type holds (OGRE's rules), or None."""
    if type_name == "matrix4x4":
        return 16
    m = _TYPE.match(type_name)
    if m is None:
        return None
    n = int(m.group(2)) if m.group(2) else 1
    if n == 0:
        return None
    for dim in re.findall(r"\[(\d+)\]", m.group(3)):
        n *= int(dim)
    return n if n > 0 else None


def _values(prop: Prop, start: int, count: int, base: str, ctx: Ctx) -> tuple:
    given = prop.values[start:]
    out: list = []
    for k in range(start, min(len(prop.values), start + count)):
        if base == "float" or base == "double" or base == "matrix":
            out.append(number(prop, k, ctx))
        elif base == "bool":
            out.append(1 if boolean(prop, k) else 0)
        else:
            out.append(integer(prop, k, ctx, unsigned=base == "uint"))
    if len(given) < count:
        ctx.warning(prop, f"'{prop.key.value}' {prop.values[start - 1].value} expects {count} "
                          f"value{'s' if count != 1 else ''}, got {len(given)}; OGRE sets the "
                          f"rest to 0")
        out.extend([0.0 if base in ("float", "double", "matrix") else 0] * (count - len(given)))
    elif len(given) > count:
        ctx.warning(prop, f"'{prop.key.value}' {prop.values[start - 1].value} takes {count} "
                          f"value{'s' if count != 1 else ''}, got {len(given)}; the rest are "
                          f"ignored", prop.values[start + count])
    return tuple(out)


def _param_plain(named: bool) -> Callable[[list, Prop, Ctx], None]:
    def h(out: list, p: Prop, c: Ctx) -> None:
        key = arg(p, 0)
        type_tok = arg(p, 1)
        index = None
        if not named:
            index = integer(p, 0, c, "a parameter index", unsigned=True)
        tname = type_tok.value
        if tname == "subroutine":
            c.warning(p, "subroutine parameters are not supported here; ignored", type_tok)
            return
        count = param_count(tname)
        if count is None:
            raise BadValue(type_tok, f"unknown parameter type '{tname}'; expected float, "
                                     f"float2..4, int, int2..4, uint.., double.., bool.. or "
                                     f"matrix4x4 (arrays as float4[N])"
                           + did_you_mean(tname, ["float", "float2", "float3", "float4", "int",
                                                  "int2", "int3", "int4", "matrix4x4", "uint",
                                                  "double", "bool"]))
        base = "matrix" if tname == "matrix4x4" else _TYPE.match(tname).group(1)
        values = _values(p, 2, count, base, c)
        out.append(ParamDef("named" if named else "indexed",
                            name=key.value if named else "", index=index, type=tname,
                            values=values, loc=p.loc(), slider=_slider(p, c) if named else None))
    return h


def _slider(p: Prop, c: Ctx) -> slider.SliderDef | None:
    """The ``//!`` declaration of a ``param_named`` line (see
    :mod:`compositor.defs.slider`). A bad one is a warning, as OGRE, which
    never sees the comment, would load the line."""
    line = p.key.line
    if line is None:
        return None
    fields: dict = {}
    first = None
    for text, at, col in slider.find(p.src.lines, line):
        try:
            fields.update(slider.parse_fields(text, col))
        except slider.SliderSyntaxError as exc:
            c.rep.warning(p.src.loc(at, exc.column), f"{exc}; the slider is guessed")
            return None
        if first is None:
            first = p.src.loc(at, col)
    if first is None:
        return None
    return slider.SliderDef(loc=first, **fields)


def _param_auto(named: bool) -> Callable[[list, Prop, Ctx], None]:
    def h(out: list, p: Prop, c: Ctx) -> None:
        key = arg(p, 0)
        index = None if named else integer(p, 0, c, "a parameter index", unsigned=True)
        auto_tok = arg(p, 1)
        auto = auto_tok.value.lower()
        kind = ac.AUTO_CONSTANTS.get(auto)
        if kind is None:
            raise BadValue(auto_tok, f"unknown auto constant '{auto_tok.value}'"
                           + did_you_mean(auto, ac.AUTO_CONSTANTS),
                           ("see OGRE's manual, 'param_named_auto', for the list",))
        extras = p.values[2:]
        extra: tuple = ()
        if kind == "none":
            if extras:
                c.warning(p, f"auto constant '{auto}' takes no extra value; "
                             f"'{extras[0].value}' is ignored", extras[0])
        elif kind == "int":
            if auto in ac.INT_AUTOMATIC:
                pass
            elif not extras:
                if auto not in ac.INT_DEFAULT_ZERO:
                    raise BadValue(auto_tok, f"auto constant '{auto}' needs an extra value "
                                             f"(an index): 'param_named_auto {key.value} "
                                             f"{auto} 0'")
                extra = (0,)
            elif len(extras) > 2:
                raise BadValue(extras[2], f"auto constant '{auto}' takes one or two extra "
                                          f"integers, got {len(extras)}")
            else:
                extra = tuple(integer(p, k, c, "an integer", unsigned=True)
                              for k in range(2, 2 + len(extras)))
        else:  # real
            if not extras:
                if auto not in ac.REAL_DEFAULT_ONE:
                    raise BadValue(auto_tok, f"auto constant '{auto}' needs an extra number")
                extra = (1.0,)
            else:
                if len(extras) > 1:
                    c.warning(p, f"auto constant '{auto}' takes one extra number; the rest "
                                 f"are ignored", extras[1])
                extra = (number(p, 2, c),)
        out.append(ParamDef("named_auto" if named else "indexed_auto",
                            name=key.value if named else "", index=index, auto=auto,
                            extra=extra, loc=p.loc()))
    return h


def _shared_ref(out: list, p: Prop, c: Ctx) -> None:
    out.append(ParamDef("shared_ref", name=p.values[0].value, loc=p.loc()))


PARAMS = KeywordTable("program parameters", {
    "param_named": Keyword(_param_plain(True), 3, None, "NAME TYPE VALUE..."),
    "param_indexed": Keyword(_param_plain(False), 3, None, "INDEX TYPE VALUE..."),
    "param_named_auto": Keyword(_param_auto(True), 2, 4, "NAME AUTO_CONSTANT [EXTRA]"),
    "param_indexed_auto": Keyword(_param_auto(False), 2, 4, "INDEX AUTO_CONSTANT [EXTRA]"),
    "shared_params_ref": Keyword(_shared_ref, 1, 1, "NAME"),
})


def translate_params(obj: Obj, ctx: Ctx, where: str) -> list[ParamDef]:
    """The parameter lines of a ``default_params`` or ``*_program_ref`` block."""
    out: list[ParamDef] = []
    for c in obj.children:
        if isinstance(c, Prop):
            if c.key.value not in PARAMS.keywords:
                hint = did_you_mean(c.key.value, PARAMS.keywords)
                ctx.error(c, f"unknown keyword '{c.key.value}' in {where}{hint}")
                continue
            PARAMS.apply(out, c, ctx)
        else:
            ctx.error(c, f"unexpected object '{c.cls}' in {where}; only parameter lines "
                         f"(param_named, param_named_auto, ...) belong here")
    return out


# --------------------------------------------------------------------------
# programs
# --------------------------------------------------------------------------

def _source(t: GpuProgramDef, p: Prop, c: Ctx) -> None:
    t.source = p.values[0].value
    t.source_loc = p.loc(p.values[0])


def _entry_point(t: GpuProgramDef, p: Prop, c: Ctx) -> None:
    t.entry_point = p.values[0].value


def _delegate(t: GpuProgramDef, p: Prop, c: Ctx) -> None:
    if not t.is_unified:
        c.warning(p, "'delegate' only has a meaning in a 'unified' program")
    t.delegates = t.delegates + (p.values[0].value,)


def parse_defines(text: str) -> dict[str, str]:
    """``A=1,B;C`` -> {"A": "1", "B": "", "C": ""} (OGRE splits on ',' and ';')."""
    out: dict[str, str] = {}
    for item in re.split(r"[,;]", text):
        item = item.strip()
        if not item:
            continue
        name, _, value = item.partition("=")
        out[name.strip()] = value.strip()
    return out


def _defines(t: GpuProgramDef, p: Prop, c: Ctx) -> None:
    text = " ".join(v.value for v in p.values)
    for name in parse_defines(text):
        if not re.fullmatch(r"[A-Za-z_]\w*", name):
            raise BadValue(p.values[0], f"'{name}' is not a valid preprocessor symbol "
                                        f"(expected NAME or NAME=VALUE, separated by ',')")
    t.defines.update(parse_defines(text))


_OPERATIONS = ("point_list", "line_list", "line_strip", "triangle_list", "triangle_strip",
               "triangle_fan", "line_list_adj", "line_strip_adj", "triangle_list_adj",
               "triangle_strip_adj")


def _flag_attr(t: GpuProgramDef, p: Prop, c: Ctx) -> None:
    boolean(p)
    t.attributes[p.key.value] = (p.values[0].value,)


def _uint_attr(t: GpuProgramDef, p: Prop, c: Ctx) -> None:
    integer(p, 0, c, "a non-negative integer", unsigned=True)
    t.attributes[p.key.value] = (p.values[0].value,)


def _op_attr(t: GpuProgramDef, p: Prop, c: Ctx) -> None:
    if p.values[0].value not in _OPERATIONS:
        raise BadValue(p.values[0], f"'{p.key.value}' expects one of {', '.join(_OPERATIONS)}, "
                                    f"got '{p.values[0].value}'"
                       + did_you_mean(p.values[0].value, _OPERATIONS))
    t.attributes[p.key.value] = (p.values[0].value,)


PROGRAM = KeywordTable("program", {
    "source": Keyword(_source, 1, 1, "FILE"),
    "entry_point": Keyword(_entry_point, 1, 1, "NAME"),
    "delegate": Keyword(_delegate, 1, 1, "PROGRAM"),
    "preprocessor_defines": Keyword(_defines, 1, None, "NAME[=VALUE],..."),
    "syntax": keep(1, 1, "SYNTAX"),
    "profiles": keep(1, None, "PROFILE..."),
    "target": keep(1, None, "TARGET"),
    "compile_arguments": keep(1, None, "ARGUMENTS..."),
    "column_major_matrices": Keyword(_flag_attr, 1, 1, "on|off"),
    "includes_skeletal_animation": Keyword(_flag_attr, 1, 1, "on|off"),
    "includes_morph_animation": Keyword(_flag_attr, 1, 1, "on|off"),
    "includes_pose_animation": Keyword(_uint_attr, 1, 1, "COUNT"),
    "uses_vertex_texture_fetch": Keyword(_flag_attr, 1, 1, "on|off"),
    "uses_adjacency_information": Keyword(_flag_attr, 1, 1, "on|off"),
    "enable_backwards_compatibility": Keyword(_flag_attr, 1, 1, "on|off"),
    "use_optimiser": Keyword(_flag_attr, 1, 1, "on|off"),
    "optimisation_level": keep(1, 1, "LEVEL"),
    "input_operation_type": Keyword(_op_attr, 1, 1, "|".join(_OPERATIONS[:5])),
    "output_operation_type": Keyword(_op_attr, 1, 1, "|".join(_OPERATIONS[:5])),
    "max_output_vertices": Keyword(_uint_attr, 1, 1, "COUNT"),
    "manual_named_constants": keep(1, 1, "FILE"),
    "attach": keep(1, None, "PROGRAM...", deprecated="#include in the shader"),
    "has_sampler_binding": Keyword(_flag_attr, 1, 1, "on|off"),
}, objects=("default_params",))


def translate_program(obj: Obj, ctx: Ctx) -> GpuProgramDef | None:
    stage = PROGRAM_CLASSES[obj.cls]
    if not obj.name:
        ctx.error(obj, f"{obj.cls} needs a name: '{obj.cls} NAME LANGUAGE {{ ... }}'")
        return None
    if not obj.values:
        ctx.error(obj, f"{obj.title()} needs a language after its name (glsl, glsles, hlsl, "
                       f"cg, unified, ...)", obj.name_tok)
        return None
    languages = tuple(v.value for v in obj.values)
    for v in obj.values:
        if v.value not in LANGUAGES:
            ctx.warning(obj, f"unknown program language '{v.value}'"
                             + did_you_mean(v.value, LANGUAGES), v)
    prog = GpuProgramDef(obj.name, stage, languages, origin=ctx.origin, loc=obj.loc(obj.name_tok))
    checked = languages[0] in _CHECKED_LANGUAGES
    for c in obj.children:
        if isinstance(c, Prop):
            if c.key.value not in PROGRAM.keywords:
                hint = did_you_mean(c.key.value, list(PROGRAM.keywords) + ["default_params"])
                msg = f"unknown keyword '{c.key.value}' in {obj.cls}{hint}"
                if checked:
                    ctx.error(c, msg)
                else:
                    # OGRE only checks the properties of languages the render
                    # system supports; for others it keeps them for later.
                    ctx.warning(c, msg + f" (kept: '{languages[0]}' programs are not compiled "
                                         f"here)")
                    prog.attributes[c.key.value] = tuple(v.value for v in c.values)
                continue
            PROGRAM.apply(prog, c, ctx)
        elif c.cls == "default_params":
            prog.default_params.extend(translate_params(c, ctx, "default_params"))
        else:
            ctx.error(c, f"unexpected object '{c.cls}' in {obj.cls}; expected properties or "
                         f"'default_params'" + did_you_mean(c.cls, ["default_params"]))
    if prog.is_unified:
        if not prog.delegates:
            ctx.warning(obj, f"unified {obj.cls} '{obj.name}' has no 'delegate'", obj.name_tok)
    elif prog.source is None and languages[0] != "asm":
        ctx.error(obj, f"{obj.title()} has no 'source'", obj.name_tok,
                  ("name its shader file: 'source FILE'",))
    return prog


def translate_program_ref(obj: Obj, ctx: Ctx) -> ProgramRefDef | None:
    stage = PROGRAM_REF_CLASSES[obj.cls]
    if not obj.name:
        ctx.error(obj, f"{obj.cls} needs the name of a program: '{obj.cls} NAME {{ }}'")
        return None
    if obj.values:
        ctx.warning(obj, f"{obj.cls} takes only a name; '{obj.values[0].value}' is ignored",
                    obj.values[0])
    params = translate_params(obj, ctx, obj.cls)
    return ProgramRefDef(stage, obj.name, params, loc=obj.loc(obj.name_tok))


# --------------------------------------------------------------------------
# shared parameters
# --------------------------------------------------------------------------

def _shared_count(type_name: str) -> int | None:
    m = _MATRIX.match(type_name)
    if m:
        return int(m.group(1)) * int(m.group(2))
    m = re.fullmatch(r"(float|double|uint|int|bool)([1-4]?)", type_name)
    if m:
        return int(m.group(2) or 1)
    return None


def _shared_param(out: list, p: Prop, c: Ctx) -> None:
    name = arg(p, 0)
    type_tok = arg(p, 1)
    size = _shared_count(type_tok.value)
    if size is None:
        raise BadValue(type_tok, f"unknown shared parameter type '{type_tok.value}'; expected "
                                 f"float, float2..4, int.., uint.., double.., bool.. or "
                                 f"matrixRxC")
    start = 2
    array = 1
    if len(p.values) > 2 and p.values[2].value.startswith("["):
        text = p.values[2].value
        m = re.fullmatch(r"\[(\d+)\]", text)
        if m is None or int(m.group(1)) == 0:
            raise BadValue(p.values[2], f"invalid array size '{text}'; expected [N] with N > 0")
        array = int(m.group(1))
        start = 3
    base = "matrix" if type_tok.value.startswith("matrix") else \
        re.match(r"[a-z]+", type_tok.value).group(0)
    count = size * array
    given = len(p.values) - start
    values: list = []
    for k in range(start, min(len(p.values), start + count)):
        if base in ("float", "double", "matrix"):
            values.append(number(p, k, c))
        elif base == "bool":
            values.append(1 if boolean(p, k) else 0)
        else:
            values.append(integer(p, k, c, unsigned=base == "uint"))
    if given > count:
        c.warning(p, f"'{name.value}' holds {count} values, got {given}; the rest are ignored",
                  p.values[start + count])
    values.extend([0.0 if base in ("float", "double", "matrix") else 0] * (count - len(values)))
    out.append(ParamDef("named", name=name.value, type=type_tok.value, values=tuple(values),
                        loc=p.loc()))


SHARED = KeywordTable("shared_params", {
    "shared_param_named": Keyword(_shared_param, 2, None, "NAME TYPE [[N]] [VALUE...]"),
})


def translate_shared_params(obj: Obj, ctx: Ctx) -> SharedParamsDef | None:
    if not obj.name:
        ctx.error(obj, "shared_params needs a name: 'shared_params NAME { ... }'")
        return None
    sp = SharedParamsDef(obj.name, origin=ctx.origin, loc=obj.loc(obj.name_tok))
    seen: set[str] = set()
    for c in obj.children:
        if isinstance(c, Prop):
            n = len(sp.params)
            SHARED.apply(sp.params, c, ctx)
            if len(sp.params) > n:
                pname = sp.params[-1].name
                if pname in seen:
                    ctx.error(c, f"shared parameter '{pname}' is defined twice in "
                                 f"shared_params '{obj.name}'", c.values[0])
                    sp.params.pop()
                seen.add(pname)
        else:
            ctx.error(c, f"unexpected object '{c.cls}' in shared_params; expected "
                         f"'shared_param_named' lines")
    return sp
