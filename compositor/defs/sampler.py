"""Sampler state: the keywords shared by ``texture_unit`` and ``sampler``.

Script form (OGRE 1.12)::

    sampler NAME {
        tex_address_mode wrap|clamp|mirror|border [V [W]]
        tex_border_colour R G B [A]
        filtering none|bilinear|trilinear|anisotropic      // or MIN MAG MIP
        max_anisotropy N
        mipmap_bias F
        compare_test on|off
        comp_func less_equal|...
    }

and in a texture unit ``sampler_ref NAME``. The handlers set fields of the
same names on :class:`~compositor.defs.model.TextureUnitDef` and
:class:`~compositor.defs.model.SamplerDef`.
"""
from __future__ import annotations

from typing import Any

from compositor.defs.keywords import (BadValue, Ctx, Keyword, KeywordTable, boolean, choice,
                                      colour, integer, number)
from compositor.defs.model import SamplerDef
from compositor.script.nodes import Obj, Prop

ADDRESS_MODES = {"wrap": "wrap", "clamp": "clamp", "mirror": "mirror", "border": "border"}
FILTER_OPTIONS = {"none": "none", "point": "point", "linear": "linear",
                  "anisotropic": "anisotropic"}
#: ``filtering`` shorthands -> (min, mag, mip), as OGRE's TextureFilterOptions.
FILTERING = {
    "none": ("point", "point", "none"),
    "bilinear": ("linear", "linear", "point"),
    "trilinear": ("linear", "linear", "linear"),
    "anisotropic": ("anisotropic", "anisotropic", "linear"),
}
COMPARE_FUNCTIONS = {k: k for k in ("always_fail", "always_pass", "less", "less_equal", "equal",
                                    "not_equal", "greater_equal", "greater")}


def _address(t: Any, p: Prop, c: Ctx) -> None:
    u = choice(p, 0, ADDRESS_MODES)
    v = choice(p, 1, ADDRESS_MODES) if len(p.values) > 1 else u
    w = choice(p, 2, ADDRESS_MODES) if len(p.values) > 2 else u
    t.address_mode = (u, v, w)


def _border(t: Any, p: Prop, c: Ctx) -> None:
    t.border_colour = colour(p, c)


def _filtering(t: Any, p: Prop, c: Ctx) -> None:
    if len(p.values) == 1:
        t.filtering = choice(p, 0, FILTERING)
    elif len(p.values) == 3:
        t.filtering = (choice(p, 0, FILTER_OPTIONS), choice(p, 1, FILTER_OPTIONS),
                       choice(p, 2, FILTER_OPTIONS))
    else:
        raise BadValue(p.values[1], f"'filtering' expects 1 argument "
                                    f"(none|bilinear|trilinear|anisotropic) or 3 (MIN MAG MIP), "
                                    f"got {len(p.values)}")


def _anisotropy(t: Any, p: Prop, c: Ctx) -> None:
    t.max_anisotropy = integer(p, 0, c, "a non-negative integer", unsigned=True)


def _bias(t: Any, p: Prop, c: Ctx) -> None:
    t.mipmap_bias = number(p, 0, c)


def _compare(t: Any, p: Prop, c: Ctx) -> None:
    t.compare = boolean(p)


def _comp_func(t: Any, p: Prop, c: Ctx) -> None:
    t.comp_func = choice(p, 0, COMPARE_FUNCTIONS)


SAMPLER_KEYWORDS: dict[str, Keyword] = {
    "tex_address_mode": Keyword(_address, 1, 3, "wrap|clamp|mirror|border [V [W]]"),
    "tex_border_colour": Keyword(_border, 3, 4, "R G B [A]"),
    "filtering": Keyword(_filtering, 1, 3, "none|bilinear|trilinear|anisotropic, or MIN MAG MIP"),
    "max_anisotropy": Keyword(_anisotropy, 1, 1, "N"),
    "mipmap_bias": Keyword(_bias, 1, 1, "number"),
    "compare_test": Keyword(_compare, 1, 1, "on|off"),
    "comp_func": Keyword(_comp_func, 1, 1, "|".join(COMPARE_FUNCTIONS)),
    "compare_func": Keyword(_comp_func, 1, 1, "|".join(COMPARE_FUNCTIONS),
                            deprecated="'comp_func'"),
}

SAMPLER = KeywordTable("sampler", SAMPLER_KEYWORDS)

#: Fields a ``sampler_ref`` supplies to a texture unit.
SAMPLER_FIELDS = ("address_mode", "border_colour", "filtering", "max_anisotropy", "mipmap_bias",
                  "compare", "comp_func")


def translate_sampler(obj: Obj, ctx: Ctx) -> SamplerDef | None:
    if not obj.name:
        ctx.error(obj, "sampler needs a name: 'sampler NAME { ... }'")
        return None
    s = SamplerDef(obj.name, origin=ctx.origin, loc=obj.loc(obj.name_tok))
    for c in obj.children:
        if isinstance(c, Prop):
            SAMPLER.apply(s, c, ctx)
        else:
            ctx.error(c, f"unexpected object '{c.cls}' in sampler; expected sampler state "
                         f"properties (tex_address_mode, filtering, ...)")
    return s
