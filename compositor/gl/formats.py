"""OGRE pixel formats to GL textures (moderngl).

The graph describes a texture by storage class (see
:mod:`compositor.frontend.pixelformat`); this module makes it: ``rgba32f`` is
``ctx.texture(size, 4, dtype="f4")`` (GL_RGBA32F), ``rgba8`` ``dtype="f1"``
(GL_RGBA8), ``rgba16`` ``dtype="nu2"`` (GL_RGBA16), integer classes use the
``u``/``i`` dtypes, depth classes make depth textures. A swizzle suffix
(``r8/RRR1``) is set as the texture's swizzle, so a luminance format samples
as (L, L, L, 1) as in OGRE.

Render targets start with nearest filtering and no mipmaps; samplers (one
per texture unit, see :mod:`compositor.gl.textures`) decide filtering and
addressing when they are read.
"""
from __future__ import annotations

import re

import moderngl

from compositor.graph.model import TextureDesc

_STORAGE = re.compile(r"^(?P<ch>r|rg|rgb|rgba)(?P<bits>8|16|32)(?P<kind>f|ui|i)?(?:/(?P<sw>\w{4}))?$")

_DEPTH = {"depth16", "depth24", "depth32", "depth32f"}
#: The storage of a depth surface with stencil (targets with stencil passes).
DEPTH_STENCIL = "depth24s8"


def texture_args(storage: str) -> tuple[int, str, str]:
    """(components, moderngl dtype, swizzle) of a colour storage class."""
    m = _STORAGE.match(storage)
    if m is None:
        raise ValueError(f"unknown storage class '{storage}'")
    comps = len(m["ch"])
    bits, kind = m["bits"], m["kind"] or ""
    if kind == "f":
        dtype = {"16": "f2", "32": "f4"}[bits]
    elif kind == "ui":
        dtype = {"8": "u1", "16": "u2", "32": "u4"}[bits]
    elif kind == "i":
        dtype = {"8": "i1", "16": "i2", "32": "i4"}[bits]
    else:
        dtype = {"8": "f1", "16": "nu2"}[bits]
    return comps, dtype, m["sw"] or ""


class DepthStencilTexture:
    """A GL_DEPTH24_STENCIL8 texture, which moderngl cannot make: the depth
    and stencil attachment of a target with stencil passes. It is attached
    by raw GL (:meth:`compositor.gl.rawgl.RawGL.attach_depth_stencil`) and
    is not sampled or read back."""

    def __init__(self, raw, width: int, height: int) -> None:
        self._raw = raw
        self.size = (width, height)
        self.glo = raw.depth_stencil_texture(width, height)

    def release(self) -> None:
        if self.glo:
            self._raw.delete_texture(self.glo)
            self.glo = 0


def create_texture(ctx: moderngl.Context, desc: TextureDesc, raw=None):
    """An empty texture for a render-target surface (``raw``: the context's
    RawGL, which a depth-stencil surface needs)."""
    size = (desc.width, desc.height)
    if desc.storage == DEPTH_STENCIL:
        if raw is None or not raw.stencil:
            from compositor.errors import GraphError
            raise GraphError("this GL context gives no raw GL entry points for a "
                             "depth-stencil texture (stencil passes need one)")
        return DepthStencilTexture(raw, desc.width, desc.height)
    if desc.storage in _DEPTH:
        # moderngl's depth textures are GL_DEPTH_COMPONENT24.
        tex = ctx.depth_texture(size)
        tex.compare_func = ""
    else:
        comps, dtype, swizzle = texture_args(desc.storage)
        tex = ctx.texture(size, comps, dtype=dtype)
        if swizzle:
            tex.swizzle = swizzle
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    tex.repeat_x = tex.repeat_y = False
    return tex


def numpy_dtype(storage: str) -> str:
    """Numpy dtype of a storage class as read back raw."""
    if storage in _DEPTH:
        return "f4"
    _, dtype, _ = texture_args(storage)
    return {"f1": "u1", "f2": "f2", "f4": "f4", "nu2": "u2", "u1": "u1", "u2": "u2",
            "u4": "u4", "i1": "i1", "i2": "i2", "i4": "i4"}[dtype]


def is_integer_storage(storage: str) -> bool:
    """Integer textures must be sampled with nearest filtering (and written
    by an integer fragment output)."""
    if storage.startswith("depth"):
        return False
    _, dtype, _ = texture_args(storage)
    return dtype[0] in "ui"
