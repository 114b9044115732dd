"""One rendered frame: its image, any texture of the graph, and its stats.

Images are read back lazily, as float32 H x W x C arrays with the top row
first (see :mod:`compositor.gl.readback`). A frame can only be read until the
next frame of its graph is rendered (the textures are reused); reading a
stale frame is an error rather than a silent wrong answer.

Textures share memory when their lifetimes do not overlap, so an
intermediate texture may have been overwritten by the end of the frame;
:meth:`Frame.texture` says so, and compiling with ``keep=[name]`` keeps it.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol

import numpy as np

from compositor.errors import GraphError
from compositor.gl.readback import read_texture, save_image
from compositor.graph.model import DEPTH, PassNode, RenderGraph, Segment


class FrameSource(Protocol):
    """What a frame reads of the executor that rendered it (its public side)."""

    graph: RenderGraph
    timing: str
    ogre_v: bool

    @property
    def frame_number(self) -> int: ...
    @property
    def released(self) -> bool: ...
    @property
    def renderer(self) -> str: ...
    def read_output(self) -> np.ndarray: ...
    def segment_texture(self, seg: Segment) -> Any: ...


class Frame:
    """One rendered frame of a :class:`~compositor.api.Graph` (what ``graph.render``
    returns).

    :attr:`image` is the chain's output (H x W x C float32, top row first),
    :meth:`texture` any surface the graph kept (``keep=[...]`` at compile
    time: the others share memory and are overwritten within the frame),
    :attr:`stats` the per-pass times, culled passes and texture bytes, and
    :meth:`save` writes the output as ``.png`` or ``.npy``. Read textures
    before the graph's next render: a frame is stale after it (its
    :attr:`image`, once read, stays).
    """

    def __init__(self, source: FrameSource, number: int,
                 passes: list[tuple[PassNode, float, float]], frame_ms: float) -> None:
        """``passes``: (pass, cpu seconds, gpu seconds) of each pass run."""
        self._ex = source
        self.number = number
        self.frame_ms = frame_ms
        self.timing = source.timing
        self._passes = list(passes)
        self._image: np.ndarray | None = None
        # The api.Graph that rendered it (set there): the graph, whose textures
        # this frame reads, lives at least as long as the frame.
        self._graph: Any = None

    def _check(self) -> None:
        if self._ex.released:
            raise GraphError("the graph of this frame was released")
        if self._ex.frame_number != self.number + 1:
            raise GraphError(f"frame {self.number} is stale: frame {self._ex.frame_number - 1} "
                             f"has been rendered since; read images before the next render")

    @property
    def image(self) -> np.ndarray:
        """The output, H x W x C float32 (C: channels of the output format)."""
        if self._image is None:
            self._check()
            self._image = self._ex.read_output()
        return self._image

    def texture(self, name: str, mrt: int | str = 0) -> np.ndarray:
        """A texture of the graph as it was at the end of the frame.

        ``name``: ``Compositor:texture`` or a texture name only one compositor
        of the chain declares; ``mrt``: surface index, or ``"depth"``.
        """
        self._check()
        g = self._ex.graph
        tex = g.texture(name)
        if tex.is_output and mrt in (0, "colour"):
            return self.image
        if mrt in ("depth", DEPTH):
            s = tex.depth
            if s is None:
                raise GraphError(f"texture '{tex.key}' has no depth buffer")
        else:
            if not isinstance(mrt, int) or not 0 <= mrt < len(tex.surfaces):
                raise GraphError(f"texture '{tex.key}' has {len(tex.surfaces)} surface(s); "
                                 f"no surface {mrt}")
            s = tex.surfaces[mrt]
        if not s.needed or not s.segments:
            raise GraphError(f"'{s.name}' was never allocated ({s.reason or 'unused'}); "
                             f"compile the chain with keep=['{tex.key}'] to render and keep it")
        if s.desc.storage == "depth24s8":
            raise GraphError(f"'{s.name}' is a depth-stencil buffer (its target has stencil "
                             f"passes), which is not read back")
        seg = s.segments[-1]
        if not seg.intact_at_end:
            raise GraphError(f"'{s.name}' shares its memory with a texture written later in the "
                             f"frame; compile the chain with keep=['{tex.key}'] to read it back")
        phys = self._ex.segment_texture(seg)
        if phys is None:
            raise GraphError(f"'{s.name}' has no texture to read (a window's depth buffer)")
        img = read_texture(phys, s.desc.storage, s.format.channels)
        if self._ex.ogre_v and not tex.is_output:
            img = img[::-1]          # stored top row first (OGRE's convention)
        return img

    def save(self, path: str | Path) -> Path:
        """Write the output image: ``.png`` (8-bit) or ``.npy`` (float32)."""
        return save_image(self.image, path)

    @property
    def stats(self) -> dict[str, Any]:
        """Per-pass times, culled passes and texture memory, JSON-able."""
        g = self._ex.graph
        passes: dict[str, Any] = {}
        fenced_or_query = self.timing in ("fenced", "query")
        for node, cpu, gpu in self._passes:
            d = {"type": node.kind, "compositor": node.compositor, "target": node.target,
                 "cpu_ms": cpu * 1e3, "gpu_ms": gpu * 1e3 if fenced_or_query else None}
            if node.label:
                d["material"] = node.label
            passes[node.name] = d
        culled = [{"name": p.name, "reason": p.reason} for p in g.culled_passes]
        culled += [{"name": c.name, "reason": c.reason} for c in g.never_emitted]
        out = g.output.surfaces[0]
        gpu_total = (sum(d["gpu_ms"] for d in passes.values()) if fenced_or_query else None)
        return {
            "frame": self.number,
            "timing": self.timing,
            "renderer": self._ex.renderer,
            "chain": list(g.chain),
            "size": list(g.size),
            "frame_ms": self.frame_ms,
            "gpu_ms": gpu_total,
            "cpu_ms": sum(d["cpu_ms"] for d in passes.values()),
            "passes": passes,
            "culled": culled,
            "textures": {
                "allocated_bytes": g.allocated_bytes(),
                "declared_bytes": g.declared_bytes(),
                "output_bytes": out.desc.nbytes,
                "physical_textures": len(g.slots),
                "allocated_surfaces": sum(1 for s in g.surfaces
                                          if s.needed and not s.texture.is_output),
                "declared_surfaces": sum(1 for s in g.surfaces if not s.texture.is_output),
            },
        }
