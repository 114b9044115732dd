"""Which ``render_quad`` passes are copies: the fact copy elision needs.

A fragment shader may declare

    #pragma compositor copy SAMPLER

"this program writes its sampler SAMPLER's texel at each pixel, unchanged"
(a copy at the pixel centre, NEAREST; its author vouches for it, as for any
shader's result). The declaration is the shader's and the rest is the
pass's: a quad pass is a copy of the version its unit SAMPLER samples when
the pass draws one material pass that replaces every texel (no blending,
colour writes on, no alpha rejection, no depth or stencil test) of its one
colour surface, which has the source's size and storage. Then
:attr:`PassNode.copy_of` says so, and the graph decides whether the copy can
become a swap (:mod:`compositor.graph.elide`). OGRE ignores pragmas it does
not know: there the copy runs as written.

Why the front end and not the executor: the decision changes which textures
the graph allocates (the copy's source then gets a texture of its own), and
``compositor graph``, which compiles no program, shows it; the front end
reads GLSL sources already (their ``#include`` s, for hot reload), through
the same include rule as the executor (:mod:`compositor.frontend.sources`).
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from compositor.errors import CompositorError, ShaderError
from compositor.frontend.catalog import Catalog
from compositor.frontend.payloads import QuadPass, ResolvedProgram
from compositor.frontend.sources import Line, expand
from compositor.graph.model import PassNode, RenderGraph, Version

_PRAGMA = re.compile(r"^\s*#\s*pragma\s+compositor\s+copy\b(.*)$")
_IDENT = re.compile(r"^[A-Za-z_]\w*$")


@dataclass(frozen=True)
class CopyPragma:
    """A ``#pragma compositor copy SAMPLER`` line."""

    sampler: str
    file: str
    line: int


def find_copy(lines: list[Line], program: str) -> CopyPragma | None:
    """The copy pragma of an expanded source (None when it has none); a copy
    pragma without exactly one sampler name, or two of them, is an error at
    its line."""
    found: CopyPragma | None = None
    for text, file, lineno in lines:
        m = _PRAGMA.match(text)
        if m is None:
            continue
        words = m.group(1).split("//")[0].split()
        if len(words) != 1 or not _IDENT.match(words[0]):
            raise ShaderError(f"'{text.strip()}': expected '#pragma compositor copy SAMPLER' "
                              f"(the one sampler whose texel the program writes unchanged)",
                              program=program, source_file=file, source_line=lineno)
        if found is not None:
            raise ShaderError(f"a second '#pragma compositor copy' (the first at "
                              f"{found.file}:{found.line}): a program copies one sampler",
                              program=program, source_file=file, source_line=lineno)
        found = CopyPragma(words[0], file, lineno)
    return found


def mark_copies(catalog: Catalog, graph: RenderGraph) -> None:
    """Set :attr:`PassNode.copy_of` of every quad pass that is a copy into a
    surface read before it is written (the only copies elision can use, so
    the only passes whose shaders are read)."""
    for p in graph.passes:
        if p.kind == "render_quad" and isinstance(p.payload, QuadPass) and _into_history(p):
            p.copy_of = _copied(catalog, p)


def _into_history(p: PassNode) -> bool:
    return any(v.surface.versions[0].readers for v in p.writes)


def _copied(catalog: Catalog, p: PassNode) -> Version | None:
    q: QuadPass = p.payload
    if len(q.passes) != 1 or q.stencil is not None or p.uses_depth:
        return None
    rp = q.passes[0]
    d = rp.defn
    if d.scene_blend.enabled or not d.colour_write or d.alpha_rejection[0] != "always_pass":
        return None
    colour = p.target_texture.surfaces
    if len(colour) != 1 or len(p.writes) != 1 or p.writes[0].base is not None:
        return None
    frag = rp.programs.get("fragment")
    if frag is None or frag.generated:
        return None
    try:
        _, lines, _ = expand(catalog, frag)
    except (OSError, UnicodeDecodeError, CompositorError):
        return None            # the executor reports a source it cannot read, with its line
    pragma = find_copy(lines, frag.defn.name)
    if pragma is None:
        return None
    unit = _unit_of(frag, pragma.sampler)
    if unit is None or not 0 <= unit < len(rp.units):
        return None
    u = rp.units[unit]
    if u.kind != "surface" or u.version is None:
        return None
    src = u.version
    if src.surface.desc != colour[0].desc or src.surface.format != colour[0].format:
        return None
    return src


def _unit_of(frag: ResolvedProgram, sampler: str) -> int | None:
    """The texture unit ``sampler`` reads: its ``param_named`` (the last one
    given wins), else unit 0, GL's default."""
    unit = 0
    for prm in frag.params:
        if prm.kind == "named" and prm.name == sampler:
            if len(prm.values) != 1 or prm.values[0] != int(prm.values[0]):
                return None
            unit = int(prm.values[0])
    return unit
