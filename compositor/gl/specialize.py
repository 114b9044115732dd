"""Specialisation constants: a uniform's value compiled into its program.

A GLSL source (or a file it includes) may declare

    #pragma compositor specialize NAME [NAME ...]

for uniforms it declares. When the pass gives such a uniform a value (its
``param_named``, a later ``set_param`` or a viewer slider), the executor
compiles the program with ``#define COMPOSITOR_SPEC_<NAME> <literal>`` (the
value as a literal of the uniform's type: ``2.0``, ``3``, ``3u``, ``true``,
``vec2(0.5, 1.0)``) and, for a scalar whose value is a whole number,
``#define COMPOSITOR_SPEC_<NAME>_INT <n>``: GLSL's ``#if`` takes integer
expressions only, so a shader that writes a loop out with the preprocessor
tests that one. The uniform is still set, so a shader may use either.

Why: llvmpipe runs both sides of every branch and a run-time loop far slower
than straight-line code (docs/ssao.md), so a count that is a slider costs a
loop; compiled in, it costs a copy of the body per iteration and nothing
else. OGRE ignores pragmas it does not know, so the same script and shader
run there on the uniform path; so does a value the literal cannot hold
(NaN, Inf).

No GL here: the pragma's parse and the literals; :mod:`compositor.gl.prepare`
compiles the variants.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from compositor.errors import ShaderError

PREFIX = "COMPOSITOR_SPEC_"

_PRAGMA = re.compile(r"^\s*#\s*pragma\s+compositor\b(.*)$")
_IDENT = re.compile(r"^[A-Za-z_]\w*$")
#: GLSL type -> (scalar kind, components) for the types a pragma may name.
_TYPES = {"float": ("f", 1), "int": ("i", 1), "uint": ("u", 1), "bool": ("b", 1)}
for _n in (2, 3, 4):
    _TYPES[f"vec{_n}"] = ("f", _n)
    _TYPES[f"ivec{_n}"] = ("i", _n)
    _TYPES[f"uvec{_n}"] = ("u", _n)
    _TYPES[f"bvec{_n}"] = ("b", _n)
#: Whole numbers a float holds exactly (float32's 24-bit significand).
_EXACT_INT = 2 ** 24


@dataclass(frozen=True)
class Pragma:
    """One name of a ``#pragma compositor specialize`` line."""

    name: str
    file: str
    line: int


def find_pragmas(lines: list[tuple[str, str, int]], program: str) -> list[Pragma]:
    """The names the ``#pragma compositor ...`` lines of an expanded source
    specialise (lines as :func:`compositor.frontend.sources.expand` gives
    them). A ``compositor`` pragma of another form is an error at its line:
    it is this framework's namespace, so it is a typo, not another tool's."""
    found: list[Pragma] = []
    for text, file, lineno in lines:
        m = _PRAGMA.match(text)
        if m is None:
            continue
        words = m.group(1).split("//")[0].split()
        if words and words[0] == "copy":
            # the front end's (frontend/copies.py: a copy the graph may elide)
            continue
        if not words or words[0] != "specialize" or len(words) < 2:
            raise ShaderError(f"'{text.strip()}': expected '#pragma compositor specialize "
                              f"NAME [NAME ...]' (uniforms whose values are compiled in) or "
                              f"'#pragma compositor copy SAMPLER'",
                              program=program, source_file=file, source_line=lineno)
        for name in words[1:]:
            if not _IDENT.match(name):
                raise ShaderError(f"#pragma compositor specialize: '{name}' is not a uniform "
                                  f"name (expected GLSL identifiers)", program=program,
                                  source_file=file, source_line=lineno)
            found.append(Pragma(name, file, lineno))
    return found


def check(pragmas: list[Pragma], types: dict[str, str], program: str,
          material: str = "") -> dict[str, str]:
    """name -> GLSL type of each specialised uniform; a name the source
    declares no uniform of, or one of a type no literal spells (a matrix, an
    array, a sampler), is an error at the pragma's line."""
    out: dict[str, str] = {}
    for p in pragmas:
        t = types.get(p.name)
        if t is None:
            have = ", ".join(sorted(n for n, x in types.items() if x in _TYPES)) or "none"
            raise ShaderError(f"#pragma compositor specialize {p.name}: the program declares "
                              f"no uniform '{p.name}' (expected a scalar or vector uniform it "
                              f"declares: {have})", program=program, source_file=p.file,
                              source_line=p.line, material=material)
        if t not in _TYPES:
            raise ShaderError(f"#pragma compositor specialize {p.name}: '{p.name}' is a {t}; "
                              f"only scalar and vector uniforms (float, int, uint, bool, "
                              f"vecN, ivecN, uvecN, bvecN) can be compiled in",
                              program=program, source_file=p.file, source_line=p.line,
                              material=material)
        out[p.name] = t
    return out


def defines_for(name: str, gltype: str, value) -> dict[str, str]:
    """The defines that compile ``value`` in for uniform ``name`` of type
    ``gltype``; empty when no literal holds it (NaN, Inf, a count of values
    the uniform does not take: the uniform path then, whose packing reports
    a wrong count)."""
    kind, n = _TYPES[gltype]
    vals = np.asarray(value, dtype=np.float64).reshape(-1)
    if vals.size == 0 or vals.size > n or not np.all(np.isfinite(vals)):
        return {}
    vals = np.concatenate([vals, np.zeros(n - vals.size)])   # zero-padded, as packing does
    parts = [_scalar(kind, float(v)) for v in vals]
    if n == 1:
        out = {PREFIX + name: parts[0]}
        whole = _whole(kind, float(vals[0]))
        if whole is not None:
            out[PREFIX + name + "_INT"] = whole
        return out
    return {PREFIX + name: f"{gltype}({', '.join(parts)})"}


def _scalar(kind: str, v: float) -> str:
    if kind == "f":
        # the float32 the uniform holds, in the shortest text that reads back to it
        s = str(np.float32(v))
        if not any(c in s for c in ".e"):
            s += ".0"
        return f"({s})" if s.startswith("-") else s
    if kind == "b":
        return "true" if v != 0.0 else "false"
    i = int(np.rint(v))
    if kind == "u":
        return f"{max(i, 0) % 2 ** 32}u"
    i = max(min(i, 2 ** 31 - 1), -2 ** 31)
    return f"({i})" if i < 0 else str(i)


def _whole(kind: str, v: float) -> str | None:
    if kind == "b":
        return "1" if v != 0.0 else "0"
    if kind in "iu":
        i = int(np.rint(v))
        return f"({i})" if i < 0 else str(i)
    f = float(np.float32(v))
    if f != math.floor(f) or abs(f) > _EXACT_INT:
        return None
    i = int(f)
    return f"({i})" if i < 0 else str(i)


#: GLSL type -> (moderngl format, components, GL type enum) of the uniforms a
#: stand-in describes.
_GL = {"float": ("1f", 1, 0x1406), "vec2": ("2f", 2, 0x8B50), "vec3": ("3f", 3, 0x8B51),
       "vec4": ("4f", 4, 0x8B52), "int": ("1i", 1, 0x1404), "ivec2": ("2i", 2, 0x8B53),
       "ivec3": ("3i", 3, 0x8B54), "ivec4": ("4i", 4, 0x8B55), "uint": ("1I", 1, 0x1405),
       "uvec2": ("2I", 2, 0x8DC6), "uvec3": ("3I", 3, 0x8DC7), "uvec4": ("4I", 4, 0x8DC8),
       "bool": ("1i", 1, 0x8B56), "bvec2": ("2i", 2, 0x8B57), "bvec3": ("3i", 3, 0x8B58),
       "bvec4": ("4i", 4, 0x8B59), "mat2": ("4f", 4, 0x8B5A), "mat3": ("9f", 9, 0x8B5B),
       "mat4": ("16f", 16, 0x8B5C)}


@dataclass(frozen=True)
class DeclaredUniform:
    """What packing a value needs of a uniform the variant compiled now does
    not use (its value compiled in, or a path the defines leave out), read
    from its declaration: the bytes are kept for the variant that uses it."""

    name: str
    fmt: str
    dimension: int
    gl_type: int
    array_length: int = 1


def declared_uniform(name: str, gltype: str) -> DeclaredUniform | None:
    """A stand-in for ``name`` of GLSL type ``gltype``; None for a type it does
    not describe (arrays, samplers, structs)."""
    got = _GL.get(gltype)
    return None if got is None else DeclaredUniform(name, got[0], got[1], got[2])
