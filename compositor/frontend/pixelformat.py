"""OGRE pixel formats (``PF_*`` names) as plain data: channels, storage, bytes, renderability.

The render graph needs to know, without a GL context, what a ``PF_*`` name
means: how many channels a shader sees, how the texture is stored, how many
bytes a texel costs (for the allocated-vs-declared figures) and whether it
can be rendered to at all. :mod:`compositor.gl.formats` maps the storage
class to moderngl arguments.

Storage classes name a GL internal format family: ``rgba8`` is GL_RGBA8,
``rgba16f`` GL_RGBA16F, ``r32f`` GL_R32F, ``depth24`` GL_DEPTH_COMPONENT24 and
so on. Three-channel formats are stored with four channels: RGB8/RGB16F/
RGB32F are not required to be colour-renderable by core OpenGL, and drivers
pad them anyway; the byte figures count the padded storage honestly.

A format read through a swizzle (luminance, alpha) has the swizzle in its
storage class (``r8/RRR1``): swizzle is texture state in GL, so textures
with different swizzles cannot be shared.

Byte order variants (``PF_A8R8G8B8`` vs ``PF_BYTE_RGBA``) differ only in how
texels are laid out for uploads from the CPU; for a render target they are
the same GL format, so they share one storage class and pool entries.
"""
from __future__ import annotations

from compositor.defs import pixel_formats
# the graph's own description of a format; OGRE's names for them are here
from compositor.graph.model import PixelFormat


def _c(name: str, channels: int, dtype: str, size: int, *, swizzle: str = "",
       renderable: bool = True) -> PixelFormat:
    stored = 4 if channels == 3 else channels
    suffix = {"f1": "8", "f2": "16f", "f4": "32f", "nu2": "16", "u1": "8ui", "u2": "16ui",
              "u4": "32ui", "i1": "8i", "i2": "16i", "i4": "32i"}[dtype]
    storage = "rgba"[:stored] + suffix if stored > 1 else "r" + suffix
    if swizzle:
        # Swizzle is texture state in GL, so it is part of the pool key.
        storage += "/" + swizzle
    return PixelFormat(name, channels, storage, stored, dtype, stored * size,
                       renderable=renderable, swizzle=swizzle)


_TABLE: list[PixelFormat] = [
    # 8-bit unsigned normalised
    _c("PF_L8", 1, "f1", 1, swizzle="RRR1"),
    _c("PF_A8", 1, "f1", 1, swizzle="000R"),
    _c("PF_R8", 1, "f1", 1),
    _c("PF_BYTE_LA", 2, "f1", 1, swizzle="RRRG"),
    _c("PF_RG8", 2, "f1", 1),
    _c("PF_R8G8B8", 3, "f1", 1),
    _c("PF_A8R8G8B8", 4, "f1", 1),
    # 16-bit unsigned normalised
    _c("PF_L16", 1, "nu2", 2, swizzle="RRR1"),
    _c("PF_R16_UNORM", 1, "nu2", 2),
    _c("PF_SHORT_GR", 2, "nu2", 2),
    _c("PF_SHORT_RGB", 3, "nu2", 2),
    _c("PF_SHORT_RGBA", 4, "nu2", 2),
    # half and full floats
    _c("PF_FLOAT16_R", 1, "f2", 2),
    _c("PF_FLOAT16_GR", 2, "f2", 2),
    _c("PF_FLOAT16_RGB", 3, "f2", 2),
    _c("PF_FLOAT16_RGBA", 4, "f2", 2),
    _c("PF_FLOAT32_R", 1, "f4", 4),
    _c("PF_FLOAT32_GR", 2, "f4", 4),
    _c("PF_FLOAT32_RGB", 3, "f4", 4),
    _c("PF_FLOAT32_RGBA", 4, "f4", 4),
    # integer formats (written by integer outputs, sampled with usampler/isampler)
    *[_c(f"PF_{''.join(f'{ch}{bits}' for ch in 'RGBA'[:n])}_{kind}", n,
         ("u" if kind == "UINT" else "i") + str(bits // 8), bits // 8)
      for kind in ("UINT", "SINT") for bits in (8, 16, 32) for n in (1, 2, 3, 4)],
    # depth: moderngl makes every depth texture GL_DEPTH_COMPONENT24 (stored in
    # 4 bytes); the formats differ only in name here, and stencil is not kept.
    PixelFormat("PF_DEPTH16", 1, "depth24", 1, "f4", 4, depth=True),
    PixelFormat("PF_DEPTH24_STENCIL8", 1, "depth24", 1, "f4", 4, depth=True, stencil=True),
    PixelFormat("PF_DEPTH32", 1, "depth24", 1, "f4", 4, depth=True),
    PixelFormat("PF_DEPTH32F", 1, "depth24", 1, "f4", 4, depth=True),
]

#: The depth-stencil format of a target with stencil passes (GL_DEPTH24_STENCIL8:
#: the one depth format here that keeps stencil; storage ``depth24s8``).
DEPTH_STENCIL = PixelFormat("PF_DEPTH24_STENCIL8", 1, "depth24s8", 1, "f4", 4, depth=True,
                            stencil=True)

#: Native OGRE names that differ from a table entry only in byte order or
#: padding: one GL storage for a render target. Every other spelling (aliases,
#: case) is resolved to its native name by :mod:`compositor.defs.pixel_formats`,
#: the one table of OGRE's names.
_SAME_STORAGE = {
    "PF_B8G8R8": "PF_R8G8B8", "PF_X8R8G8B8": "PF_R8G8B8", "PF_X8B8G8R8": "PF_R8G8B8",
    "PF_A8B8G8R8": "PF_A8R8G8B8", "PF_B8G8R8A8": "PF_A8R8G8B8", "PF_R8G8B8A8": "PF_A8R8G8B8",
}

#: Formats OGRE knows that cannot be rendered to (block-compressed, packed
#: formats GL cannot attach); named so the error can say why.
_UNRENDERABLE_PREFIXES = ("PF_DXT", "PF_BC", "PF_PVRTC", "PF_ETC", "PF_ATC", "PF_ASTC",
                          "PF_R5G6B5", "PF_B5G6R5", "PF_A4R4G4B4", "PF_A1R5G5B5",
                          "PF_R3G3B2", "PF_A4L4", "PF_R9G9B9E5", "PF_A2R10G10B10",
                          "PF_A2B10G10R10", "PF_R11G11B10_FLOAT", "PF_SHORT_RGBA_SNORM")

_BY_NAME = {f.name: f for f in _TABLE}


class UnknownFormat(ValueError):
    """Raised by :func:`lookup`; the graph turns it into a located GraphError."""


def lookup(name: str) -> PixelFormat:
    """The :class:`PixelFormat` of an OGRE ``PF_*`` name (case-insensitive).

    Raises :class:`UnknownFormat` with the reason for names that are unknown or
    that no render target can have.
    """
    key = pixel_formats.native(name) or name.upper()
    fmt = _BY_NAME.get(_SAME_STORAGE.get(key, key))
    if fmt is not None:
        return fmt
    if key.startswith(_UNRENDERABLE_PREFIXES) or key.endswith("_SNORM"):
        raise UnknownFormat(f"pixel format '{name}' cannot be a render target (compressed, "
                            f"packed and signed-normalised formats are not colour-renderable "
                            f"in core OpenGL)")
    import difflib
    close = difflib.get_close_matches(key, known_names(), n=1, cutoff=0.6)
    hint = f" (did you mean '{close[0]}'?)" if close else (
        "; render targets take e.g. PF_BYTE_RGBA, PF_FLOAT16_RGBA, PF_FLOAT32_R, PF_DEPTH24_STENCIL8")
    raise UnknownFormat(f"unknown pixel format '{name}'{hint}")


def known_names() -> list[str]:
    """Every spelling :func:`lookup` accepts (upper case)."""
    return [n for n in pixel_formats.all_names()
            if _SAME_STORAGE.get(pixel_formats.native(n), pixel_formats.native(n)) in _BY_NAME]


def is_depth_name(name: str) -> bool:
    try:
        return lookup(name).depth
    except UnknownFormat:
        return name.upper().startswith(("PF_DEPTH", "PF_D16", "PF_D24", "PF_D32"))
