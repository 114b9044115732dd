"""OGRE pixel format names, as the script translators check them.

Scripts may name a format by its native name (``PF_A8B8G8R8``) or by a
byte-order alias (``PF_BYTE_RGBA``); OGRE matches names case-insensitively.
The translators keep the name as written; :func:`native` gives the name
OGRE reports for it on a little-endian machine (what its own model dump
prints), which is how our dump is compared with OGRE's.

What a format means to the renderer (channels, storage, renderability) is
the render graph's business (:mod:`compositor.frontend.pixelformat`); here we
only know which names exist, which are compressed (OGRE does not accept
those for render targets or as a texture's desired format: its lookup only
sees "accessible" formats) and which are depth formats.
"""
from __future__ import annotations

_NATIVE = (
    "PF_L8 PF_L16 PF_A8 PF_A4L4 PF_BYTE_LA PF_R5G6B5 PF_B5G6R5 PF_R3G3B2 PF_A4R4G4B4 "
    "PF_A1R5G5B5 PF_R8G8B8 PF_B8G8R8 PF_A8R8G8B8 PF_A8B8G8R8 PF_B8G8R8A8 PF_R8G8B8A8 "
    "PF_X8R8G8B8 PF_X8B8G8R8 PF_A2R10G10B10 PF_A2B10G10R10 "
    "PF_FLOAT16_R PF_FLOAT16_GR PF_FLOAT16_RGB PF_FLOAT16_RGBA PF_FLOAT32_R PF_FLOAT32_GR "
    "PF_FLOAT32_RGB PF_FLOAT32_RGBA PF_SHORT_GR PF_SHORT_RGB PF_SHORT_RGBA "
    "PF_R11G11B10_FLOAT PF_R9G9B9E5_SHAREDEXP "
    "PF_R8_UINT PF_R8G8_UINT PF_R8G8B8_UINT PF_R8G8B8A8_UINT PF_R16_UINT PF_R16G16_UINT "
    "PF_R16G16B16_UINT PF_R16G16B16A16_UINT PF_R32_UINT PF_R32G32_UINT PF_R32G32B32_UINT "
    "PF_R32G32B32A32_UINT PF_R8_SINT PF_R8G8_SINT PF_R8G8B8_SINT PF_R8G8B8A8_SINT "
    "PF_R16_SINT PF_R16G16_SINT PF_R16G16B16_SINT PF_R16G16B16A16_SINT PF_R32_SINT "
    "PF_R32G32_SINT PF_R32G32B32_SINT PF_R32G32B32A32_SINT "
    "PF_R8 PF_RG8 PF_R8_SNORM PF_R8G8_SNORM PF_R8G8B8_SNORM PF_R8G8B8A8_SNORM PF_R16_SNORM "
    "PF_R16G16_SNORM PF_R16G16B16_SNORM PF_R16G16B16A16_SNORM PF_R16_UNORM "
    "PF_DEPTH16 PF_DEPTH24_STENCIL8 PF_DEPTH32 PF_DEPTH32F"
).split()

_COMPRESSED = (
    "PF_DXT1 PF_DXT2 PF_DXT3 PF_DXT4 PF_DXT5 PF_BC4_UNORM PF_BC4_SNORM PF_BC5_UNORM "
    "PF_BC5_SNORM PF_BC6H_UF16 PF_BC6H_SF16 PF_BC7_UNORM PF_PVRTC_RGB2 PF_PVRTC_RGBA2 "
    "PF_PVRTC_RGB4 PF_PVRTC_RGBA4 PF_PVRTC2_2BPP PF_PVRTC2_4BPP PF_ETC1_RGB8 PF_ETC2_RGB8 "
    "PF_ETC2_RGBA8 PF_ETC2_RGB8A1 PF_ATC_RGB PF_ATC_RGBA_EXPLICIT_ALPHA "
    "PF_ATC_RGBA_INTERPOLATED_ALPHA"
).split() + [f"PF_ASTC_RGBA_{b}_LDR" for b in (
    "4X4", "5X4", "5X5", "6X5", "6X6", "8X5", "8X6", "8X8", "10X5", "10X6", "10X8", "10X10",
    "12X10", "12X12")]

#: Alias -> native name (little-endian byte order, as OGRE resolves them).
ALIASES = {
    "PF_BYTE_RGB": "PF_B8G8R8", "PF_BYTE_BGR": "PF_R8G8B8",
    "PF_BYTE_RGBA": "PF_A8B8G8R8", "PF_BYTE_BGRA": "PF_A8R8G8B8",
    "PF_BYTE_ARGB": "PF_B8G8R8A8", "PF_BYTE_ABGR": "PF_R8G8B8A8",
    "PF_BYTE_L": "PF_L8", "PF_BYTE_A": "PF_A8", "PF_SHORT_L": "PF_L16",
    "PF_L8A8": "PF_BYTE_LA", "PF_R8G8": "PF_RG8", "PF_DEPTH": "PF_DEPTH16",
    # names newer OGRE versions use for the same formats
    "PF_R8_UNORM": "PF_R8", "PF_R8G8_UNORM": "PF_RG8", "PF_BYTE_RG": "PF_RG8",
    "PF_FLOAT16_RG": "PF_FLOAT16_GR", "PF_FLOAT32_RG": "PF_FLOAT32_GR",
    "PF_R16G16_UNORM": "PF_SHORT_GR", "PF_R16G16B16A16_UNORM": "PF_SHORT_RGBA",
    "PF_D16_UNORM": "PF_DEPTH16", "PF_D24_UNORM_S8_UINT": "PF_DEPTH24_STENCIL8",
    "PF_D24_UNORM": "PF_DEPTH24_STENCIL8", "PF_D24_UNORM_X8": "PF_DEPTH24_STENCIL8",
    "PF_D32_FLOAT": "PF_DEPTH32F", "PF_DEPTH24": "PF_DEPTH24_STENCIL8",
    "PF_A8R8G8B8_SRGB": "PF_A8R8G8B8", "PF_A8B8G8R8_SRGB": "PF_A8B8G8R8",
}

_ACCESSIBLE = frozenset(_NATIVE)
_COMPRESSED_SET = frozenset(_COMPRESSED)
_DEPTH = frozenset({"PF_DEPTH16", "PF_DEPTH24_STENCIL8", "PF_DEPTH32", "PF_DEPTH32F"})


def native(name: str) -> str | None:
    """The native OGRE name of ``name`` (any case, alias or not), or None."""
    key = name.upper()
    key = ALIASES.get(key, key)
    if key in _ACCESSIBLE or key in _COMPRESSED_SET:
        return key
    return None


def is_known(name: str) -> bool:
    return native(name) is not None


def is_compressed(name: str) -> bool:
    return native(name) in _COMPRESSED_SET


def is_depth(name: str) -> bool:
    return native(name) in _DEPTH


def all_names() -> list[str]:
    """Every accepted spelling (upper case), for "did you mean"."""
    return sorted(_ACCESSIBLE | _COMPRESSED_SET | set(ALIASES))
