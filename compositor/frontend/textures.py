"""Declaring a compositor's textures: sizes, formats, scopes and limits."""
from __future__ import annotations

from compositor.defs.model import CompositorTextureDef
from compositor.errors import GraphError
from compositor.frontend.pixelformat import DEPTH_STENCIL, PixelFormat, UnknownFormat, lookup
from compositor.graph.model import LogicalTexture, Surface
from compositor.graph.textures import Limits, SurfaceFactory

#: Depth buffers the graph adds to targets that render the scene (OGRE's
#: render textures get one from the depth pool).
IMPLICIT_DEPTH_FORMAT = "PF_DEPTH24_STENCIL8"


def resolve_size(tdef: CompositorTextureDef, viewport: tuple[int, int],
                 limits: Limits) -> tuple[int, int]:
    """Pixel size of a declaration: fixed, or scaled from the viewport as OGRE
    rounds it (truncation, at least one texel)."""
    vw, vh = viewport
    w = tdef.width if tdef.width > 0 else int(vw * tdef.width_factor)
    h = tdef.height if tdef.height > 0 else int(vh * tdef.height_factor)
    bad_w = tdef.width <= 0 and not tdef.width_factor > 0
    bad_h = tdef.height <= 0 and not tdef.height_factor > 0
    if bad_w or bad_h:
        raise GraphError(f"texture '{tdef.name}' has a non-positive size factor "
                         f"({tdef.width_factor} x {tdef.height_factor})", tdef.loc)
    w, h = max(1, w), max(1, h)
    if w > limits.max_texture_size or h > limits.max_texture_size:
        raise GraphError(f"texture '{tdef.name}' is {w}x{h}, larger than this GL's maximum "
                         f"texture size {limits.max_texture_size}", tdef.loc)
    return w, h


def declare(tdef: CompositorTextureDef, key: str, compositor: str,
            viewport: tuple[int, int], limits: Limits, factory: SurfaceFactory) -> LogicalTexture:
    """The logical texture of a ``texture`` line, its colour surfaces made."""
    w, h = resolve_size(tdef, viewport, limits)
    colour: list[PixelFormat] = []
    depth_fmt: PixelFormat | None = None
    names = list(tdef.formats) + ([tdef.depth_format] if tdef.depth_format else [])
    for name in names:
        try:
            fmt = lookup(name)
        except UnknownFormat as exc:
            raise GraphError(f"texture '{tdef.name}': {exc}", tdef.loc) from None
        if fmt.depth:
            if depth_fmt is not None and depth_fmt != fmt:
                raise GraphError(f"texture '{tdef.name}' declares two depth formats", tdef.loc)
            depth_fmt = fmt
        else:
            colour.append(fmt)
    if not colour and depth_fmt is None:
        raise GraphError(f"texture '{tdef.name}' has no pixel format", tdef.loc)
    if len(colour) > limits.max_color_attachments:
        raise GraphError(f"texture '{tdef.name}' has {len(colour)} surfaces; this GL renders to "
                         f"at most {limits.max_color_attachments}", tdef.loc)
    tex = LogicalTexture(key=key, name=tdef.name, compositor=compositor, scope=tdef.scope,
                         width=w, height=h, defn=tdef, loc=tdef.loc,
                         depth_allowed=tdef.depth_pool != 0 or depth_fmt is not None,
                         depth_format=depth_fmt)
    for i, fmt in enumerate(colour):
        tex.surfaces.append(factory.make(tex, i, fmt))
    if depth_fmt is not None:
        add_depth(factory, tex)
    return tex


def add_depth(factory: SurfaceFactory, tex: LogicalTexture) -> Surface:
    """``tex``'s depth surface, in its declared depth format or OGRE's default."""
    return factory.add_depth(tex, lookup(IMPLICIT_DEPTH_FORMAT))


def add_stencil(factory: SurfaceFactory, tex: LogicalTexture) -> Surface:
    """``tex``'s depth surface with stencil (GL_DEPTH24_STENCIL8): the target
    has stencil passes."""
    return factory.add_stencil(tex, DEPTH_STENCIL)
