"""Making the graph's surfaces, and the GL limits the graph is checked against."""
from __future__ import annotations

from dataclasses import dataclass

from compositor.graph.model import DEPTH, LogicalTexture, PixelFormat, Surface, TextureDesc


@dataclass(frozen=True)
class Limits:
    """GL limits the graph checks against (the executor passes the context's)."""

    max_texture_size: int = 16384
    max_color_attachments: int = 8
    max_texture_units: int = 16


class SurfaceFactory:
    """Numbers surfaces as they are made."""

    def __init__(self) -> None:
        self.surfaces: list[Surface] = []

    def make(self, tex: LogicalTexture, index: int, fmt: PixelFormat) -> Surface:
        desc = TextureDesc(tex.width, tex.height, fmt.storage, fmt.bytes_per_texel)
        s = Surface(len(self.surfaces), tex, index, fmt, desc)
        self.surfaces.append(s)
        return s

    def add_stencil(self, tex: LogicalTexture, fmt: PixelFormat) -> Surface:
        """``tex``'s depth surface in ``fmt``, a format that keeps stencil: added,
        or the depth-only one made depth-stencil (the target has stencil passes)."""
        if tex.depth is None:
            tex.depth = self.make(tex, DEPTH, fmt)
        elif tex.depth.desc.storage != fmt.storage:
            tex.depth.format = fmt
            tex.depth.desc = TextureDesc(tex.width, tex.height, fmt.storage, fmt.bytes_per_texel)
        return tex.depth

    def add_depth(self, tex: LogicalTexture, default: PixelFormat) -> Surface:
        """``tex``'s depth surface, made with its declared depth format or
        ``default`` if it has none yet."""
        if tex.depth is None:
            tex.depth = self.make(tex, DEPTH, tex.depth_format or default)
        return tex.depth
