"""Wiring: every read and write of every pass gets a surface version.

Done after emission, when it is known which textures need a depth surface
(those a scene is rendered into, and those declared with a depth format),
so a clear that precedes a scene render in the same target clears the depth
the scene render then tests against.

What a pass reads and writes, by type:

- ``clear``: a full write of the colour surfaces (``buffers colour``) and of
  the depth surface (``buffers depth``), where the target has them.
- ``render_scene``: a partial write of every colour surface and of depth
  (geometry covers only part of the target), and a read of the depth it
  tests against.
- ``compute``: reads the surfaces its texture units sample, and reads and
  partially writes those bound as images (``unordered_access_mip``: a
  dispatch may store into some texels only); its target is not touched.
- ``stencil``: reads and partially writes the target's depth-stencil surface
  (added for it); the passes after it in the target read that surface when
  their stencil test is on, and write it when its operations change values.
- ``render_quad``: reads the surfaces its texture units sample; writes the
  colour surfaces, fully unless its first material pass blends, masks colour
  writes, rejects by alpha or tests against the target's depth (then texels
  failing the test keep what was there: a quad covers every texel only when
  nothing can stop a fragment); with a depth surface it reads depth when
  depth checking and writes it when depth writing.
"""
from __future__ import annotations

from compositor.frontend.payloads import ComputePass
from compositor.frontend.pixelformat import DEPTH_STENCIL
from compositor.frontend.textures import add_depth, add_stencil
from compositor.graph.access import read as _read
from compositor.graph.access import start_versions
from compositor.graph.access import write as _write
from compositor.graph.model import GraphWarning, PassNode, RenderGraph, Surface
from compositor.graph.textures import SurfaceFactory


def wire(graph: RenderGraph) -> None:
    _add_depth_surfaces(graph)
    start_versions(graph)
    for p in graph.passes:
        _wire_pass(graph, p)


def _add_depth_surfaces(graph: RenderGraph) -> None:
    factory = SurfaceFactory()
    factory.surfaces = graph.surfaces      # keep numbering in one list
    for p in graph.passes:
        tex = p.target_texture
        if p.kind == "render_scene" and tex.depth is None and tex.depth_allowed:
            add_depth(factory, tex)
        elif p.kind == "stencil":
            add_stencil(factory, tex)


def _quad_is_opaque(p: PassNode, depth_tested: bool) -> bool:
    """Whether the quad replaces every texel of its target."""
    if not p.payload.passes:
        return True
    first = p.payload.passes[0].defn
    return (not first.scene_blend.enabled and first.colour_write
            and first.alpha_rejection[0] == "always_pass"
            and (not depth_tested or first.depth_func == "always_pass"))


def _wire_pass(graph: RenderGraph, p: PassNode) -> None:
    tex = p.target_texture
    colour = tex.surfaces
    depth = tex.depth
    if p.kind == "clear":
        if "colour" in p.payload.buffers:
            for s in colour:
                _write(p, s, partial=False)
        if depth is not None and _has_stencil(depth):
            # depth and stencil live in one surface: clearing one keeps the other
            cleared = {"depth", "stencil"} & set(p.payload.buffers)
            if cleared:
                _write(p, depth, partial=len(cleared) < 2)
        elif "depth" in p.payload.buffers and depth is not None:
            _write(p, depth, partial=False)
        return
    if p.kind == "stencil":
        # its state is the later passes'; reading and writing the stencil
        # buffer orders it between the passes that mark and those it limits
        _read(p, depth)
        _write(p, depth, partial=True)
        return
    if p.kind == "render_scene":
        if depth is not None:
            _read(p, depth)
        for s in colour:
            _write(p, s, partial=True)
        if depth is not None:
            _write(p, depth, partial=True)
        return
    if p.kind == "compute":
        _wire_compute(p)
        return
    # render_quad: sampled inputs first, so a pass reading its own target
    # reads the version before its write.
    sampled = []
    passes = p.payload.passes
    for rp in passes:
        for u in rp.units:
            if u.kind == "surface" and u.surface is not None:
                u.version = _read(p, u.surface)
                sampled.append(u.surface)
    first = passes[0].defn if passes else None
    checks = depth is not None and first is not None and first.depth_check
    writes_depth = depth is not None and first is not None and first.depth_write
    st = p.payload.stencil
    stencil_tests = st is not None and st.check and depth is not None
    if stencil_tests and any(op != "keep" for op in (st.fail_op, st.depth_fail_op,
                                                      st.pass_op)):
        writes_depth = True              # the stencil values it updates
    p.uses_depth = depth is not None and (checks or writes_depth or stencil_tests)
    if checks or stencil_tests:
        _read(p, depth)
    opaque = _quad_is_opaque(p, checks) and not stencil_tests
    for s in colour:
        if s in sampled and not opaque:
            graph.warnings.append(GraphWarning(
                f"pass '{p.name}' samples '{s.name}' and blends into it: a feedback loop "
                f"whose result GL leaves undefined", p.loc))
        _write(p, s, partial=not opaque)
    if writes_depth:
        _write(p, depth, partial=True)


def _wire_compute(p: PassNode) -> None:
    images = []
    for rp in p.payload.passes:
        for u in rp.units:
            if u.kind == "surface" and u.surface is not None:
                u.version = _read(p, u.surface)
                if ComputePass.is_image(u) and u.surface not in images:
                    images.append(u.surface)
    for s in images:
        _write(p, s, partial=True)


def _has_stencil(s: Surface) -> bool:
    return s.desc.storage == DEPTH_STENCIL.storage
