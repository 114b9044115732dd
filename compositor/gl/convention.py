"""Which v convention a graph runs in: GL's, or OGRE's for OGRE's quad programs."""
from __future__ import annotations

import re

from compositor.errors import CompositorError
from compositor.frontend.catalog import Catalog
from compositor.graph.model import RenderGraph


def uses_ogre_convention(graph: RenderGraph, catalog: Catalog) -> bool:
    """Whether the graph runs in OGRE's v convention, where v = 0 is the top
    row of images and of render targets (OGRE's GL render systems render into
    textures upside down): true when some full-screen pass's vertex program
    reads the quad's ``vertex``, is not one of the project's own shaders
    (``shaders/`` of the package) and does not declare
    ``#pragma compositor_convention(gl)`` (the project's quad programs declare
    it, so copies of them elsewhere keep GL's convention too); or is generated
    for a pass without programs (OGRE's RTSS makes those in OGRE, so an image
    on a fixed-function quad is upright in a graph of such quads alone).
    OGRE's own quad programs, and any written for OGRE, run unchanged and see
    what OGRE gives them.

    In OGRE's convention every render target except the output is stored top
    row first: passes into them get a projection with y negated and their
    culling swapped, as OGRE's GL3+ does, and quads are OGRE's (corners at
    +-1, ``uv0`` with v = 0 at the top). In GL's convention (v = 0 at the
    bottom row) the quad is one full-screen triangle, which measures faster."""
    for p in graph.live_passes:
        if p.kind != "render_quad":
            continue
        for rp in p.payload.passes:
            prog = rp.programs.get("vertex")
            if prog is None:
                continue
            if prog.generated:
                return True              # OGRE's RTSS made it: OGRE's convention
            try:
                rf = catalog.find_file(prog.source, prog.group, prog.defn.loc,
                                       what="program source")
                text = rf.read_text()
            except (CompositorError, OSError, UnicodeDecodeError):
                continue
            if catalog.is_own_shader(rf):
                continue                 # the project's own shaders: GL's convention
            code = _COMMENTS.sub(" ", text)
            if _DECLARES_VERTEX.search(code) and not _GL_PRAGMA.search(code):
                return True
    return False


_COMMENTS = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
_DECLARES_VERTEX = re.compile(r"\b(?:in|attribute)\s+(?:(?:highp|mediump|lowp)\s+)?"
                              r"vec[234]\s+vertex\b")
_GL_PRAGMA = re.compile(r"^[ \t]*#[ \t]*pragma[ \t]+compositor_convention[ \t]*\([ \t]*gl"
                        r"[ \t]*\)", re.M)
