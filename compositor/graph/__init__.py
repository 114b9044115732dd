"""The render graph: chains compiled into passes that declare reads and
writes, culled from the output backwards, with lifetimes and pooled
textures. No GL and no script text here (see :mod:`compositor.graph.build`).
"""
from compositor.graph.build import BuildOptions, build_graph
from compositor.graph.catalog import Catalog
from compositor.graph.chain import ChainSpec, chain_spec
from compositor.graph.describe import describe, to_dot
from compositor.graph.model import (DEPTH, OUTPUT, SCENE_COMPOSITOR, LogicalTexture, PassNode,
                                    RenderGraph, Segment, Surface, TextureDesc, Version)
from compositor.graph.pool import TexturePool
from compositor.graph.textures import Limits

__all__ = [
    "BuildOptions", "build_graph", "Catalog", "ChainSpec", "chain_spec", "describe", "to_dot",
    "DEPTH", "OUTPUT", "SCENE_COMPOSITOR", "LogicalTexture", "PassNode", "RenderGraph",
    "Segment", "Surface", "TextureDesc", "Version", "TexturePool", "Limits",
]
