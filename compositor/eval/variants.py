"""Variants of the compiled scripts, derived in Python from the real definitions.

The stability sweep needs the SSAO sample with a float16 G-buffer and with
other compile-time counts (CreaseShading's ``CREASE_RINGS``). Rather than a
second copy of the scripts that would drift from the first, the variants
are made from the loaded :class:`~compositor.library.Library`: the
definitions to change are copied (``dataclasses.replace``) with new texture
formats or ``preprocessor_defines``; everything else is shared, unchanged.
:func:`variant_resources` wraps the result in a
:class:`~compositor.api.Resources` that reads files from the same resource
groups and draws on the same GL context.
"""
from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Any, Callable, Mapping

from compositor.defs.model import CompositorDef, GpuProgramDef
from compositor.errors import UsageError
from compositor.library import Library

if TYPE_CHECKING:
    from compositor.api import Resources

#: The float16 G-buffer's depth precision (docs/ssao.md, "Depth precision"):
#: four half-float ulps of an 11-bit significand.
FLOAT16_DEPTH_EPSILON = "2e-3"
#: The largest half float: a float16 target saturates a larger depth to it,
#: so the shaders must not take it for a depth (SSAOCommon.glsl, SSAO_DEPTH_MAX).
FLOAT16_DEPTH_MAX = "65504.0"
GBUFFER = "SSAO/GBuffer"
GBUFFER_TEXTURE = "mrt"

LibraryTransform = Callable[[Library], Library]


def _copy(library: Library) -> Library:
    """A new Library sharing every definition (the dicts are new, so
    replacing one definition leaves the original library as it was)."""
    return library.copy()


#: Each float32 colour format and its float16 counterpart.
FLOAT16_OF = {"PF_FLOAT32_R": "PF_FLOAT16_R", "PF_FLOAT32_GR": "PF_FLOAT16_GR",
              "PF_FLOAT32_RGB": "PF_FLOAT16_RGB", "PF_FLOAT32_RGBA": "PF_FLOAT16_RGBA"}


def with_texture_formats(library: Library, compositor: str, texture: str,
                         formats: Callable[[str], str]) -> Library:
    """A copy where each colour surface of ``compositor``'s ``texture`` has
    format ``formats(old format)``."""
    if compositor not in library.compositors:
        return library
    old: CompositorDef = library.compositors[compositor]
    found = False
    techniques = []
    for t in old.techniques:
        textures = []
        for tex in t.textures:
            if tex.name == texture:
                found = True
                tex = replace(tex, formats=tuple(formats(f) for f in tex.formats))
            textures.append(tex)
        techniques.append(replace(t, textures=textures))
    if not found:
        raise UsageError(f"compositor '{compositor}' declares no texture '{texture}'")
    out = _copy(library)
    out.compositors[compositor] = replace(old, techniques=techniques)
    return out


def with_program_defines(library: Library, defines: Mapping[str, str],
                         where: Callable[[GpuProgramDef], bool]) -> Library:
    """A copy where every program for which ``where`` holds gets ``defines``
    added to its ``preprocessor_defines``."""
    out = _copy(library)
    for name, prog in library.programs.items():
        if where(prog):
            out.programs[name] = replace(prog, defines={**prog.defines, **defines})
    return out


def _ssao_fragment(prog: GpuProgramDef) -> bool:
    return prog.stage == "fragment" and prog.name.startswith("SSAO/")


def float16_gbuffer(library: Library) -> Library:
    """The SSAO sample with every float32 surface of its G-buffer ``mrt`` in
    the float16 format of as many channels (PF_FLOAT32_RGBA -> PF_FLOAT16_RGBA,
    PF_FLOAT32_R -> PF_FLOAT16_R), and every SSAO fragment program told the
    depth's precision (``SSAO_DEPTH_EPSILON``), as docs/ssao.md prescribes for
    a float16 G-buffer, and its saturation (``SSAO_DEPTH_MAX``: a depth
    beyond the half-float range is stored as 65504, which is not a depth)."""
    out = with_texture_formats(library, GBUFFER, GBUFFER_TEXTURE,
                               lambda f: FLOAT16_OF.get(f, f))
    return with_program_defines(out, {"SSAO_DEPTH_EPSILON": FLOAT16_DEPTH_EPSILON,
                                      "SSAO_DEPTH_MAX": FLOAT16_DEPTH_MAX},
                                _ssao_fragment)


def crease_rings(rings: int) -> LibraryTransform:
    """CreaseShading with ``rings`` diamond rings (8 m samples on ring m)."""
    def transform(library: Library) -> Library:
        return with_program_defines(library, {"CREASE_RINGS": str(int(rings))},
                                    lambda p: p.name == "SSAO/CreaseShading_fp")
    return transform


def variant_resources(res: "Resources", transform: LibraryTransform) -> "Resources":
    """A :class:`~compositor.api.Resources` of ``res``'s groups with every
    library transformed, on ``res``'s GL context (release it when done)."""
    from compositor.api import Resources

    libraries = {g: transform(lib) for g, lib in res.libraries.items()}
    return Resources(res.config, libraries=libraries, context=res.context,
                     scheme_materials=res.scheme_materials)
