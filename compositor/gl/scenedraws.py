"""Scene draws: the draws of the graph's ``render_scene`` passes for one scene.

Made the first time a scene is rendered and again when it changes (meshes
added, removed, replaced or re-materialed). Each mesh is drawn with its
material's technique for the pass's ``material_scheme`` (render queue 50,
OGRE's main queue, when it lies in the pass's ``first/last_render_queue``);
a material without a technique of that scheme is replaced by the scheme's
fallback material (see :meth:`compositor.frontend.catalog.Catalog.scheme_fallback`),
else drawn with its first technique, as OGRE does. A material no script
defines is drawn with ``BaseWhite``, with a warning in :attr:`SceneDraws.warnings`
(the front end's :class:`~compositor.frontend.scene.SceneMaterials` decides).

G-buffer specialisation: when a ``render_scene`` pass renders into an MRT
some of whose surfaces no later live pass reads, those surfaces are not
allocated (see :mod:`compositor.gl.framebuffers`) and the programs of the
scene's materials are compiled with ``#define COMPOSITOR_MRT_MASK <bitmask>``
after the ``#version`` line (bit i set: surface i is used). A shader may
test it to skip work (``#if defined(COMPOSITOR_MRT_MASK) && (COMPOSITOR_MRT_MASK & 2) == 0``);
one that does not know it works unchanged.

Passes sharing a material, scheme, mask, target size and geometry share the
prepared material passes; vertex arrays are shared per mesh and program.

Face culling: a material pass's ``cull_hardware`` is honoured as OGRE does
(``clockwise``, OGRE's default, culls back faces) on a mesh whose winding
agrees with its normals (:func:`compositor.scene.winding.winding_agrees`).
A mesh whose winding does not is drawn with both faces by a technique whose
passes all cull the same side, so that it keeps the faces its normals light
instead of showing holes; a technique that draws the two sides itself (the
G-buffer's front pass, then its back pass pushed back by a depth bias)
draws every mesh as it says.
"""
from __future__ import annotations

import weakref

import moderngl

from compositor.gl import renderstate
from compositor.gl.geometry import MeshBuffers
from compositor.gl.passes.context import PassContext
from compositor.gl.passes.registry import Draw, Record
from compositor.gl.prepare import PreparedPass
from compositor.graph.model import PassNode
from compositor.scene.model import Mesh, Scene
from compositor.scene.winding import winding_agrees

#: OGRE's main render queue, where every mesh of a scene is.
RENDER_QUEUE_MAIN = 50


class SceneDraws:
    def __init__(self) -> None:
        self._pc: PassContext | None = None
        self._records: list[Record] = []
        #: Warnings of the scenes drawn so far (a material no script defines).
        self.warnings: list[str] = []
        self._scene_ref: weakref.ref | None = None
        self._scene_key: tuple | None = None
        self._meshes: list[MeshBuffers] = []
        self.prepared: list[PreparedPass] = []
        self._vaos: list[moderngl.VertexArray] = []

    def bind(self, pc: PassContext) -> None:
        self._pc = pc

    def add(self, rec: Record) -> None:
        """A render_scene record whose draws this fills per scene."""
        self._records.append(rec)

    def current(self, scene: Scene) -> bool:
        return (self._scene_ref is not None and self._scene_ref() is scene
                and self._scene_key == scene_key(scene))

    def prepare(self, scene: Scene) -> None:
        """Make the draws of ``scene`` (the previous scene's are released after
        the new ones are made, so programs both use stay compiled)."""
        old = (self._meshes, self.prepared, self._vaos)
        self._meshes, self.prepared, self._vaos = [], [], []
        self._scene_ref = self._scene_key = None
        try:
            self._prepare(scene)
        except BaseException:
            # Nothing half-made may be drawn: the next render prepares again.
            self.release()
            raise
        finally:
            self._release_objects(*old)

    def _prepare(self, scene: Scene) -> None:
        pc = self._pc
        assert pc is not None
        self._meshes = [MeshBuffers(pc.ctx, pc.tracker, m) for m in scene.meshes]
        cache: dict[tuple, list[PreparedPass]] = {}
        vaos: dict[tuple, moderngl.VertexArray] = {}
        agreement: dict[int, bool] = {}

        def agrees(mi: int, mesh: Mesh) -> bool:
            # once per mesh and scene, only for meshes a culling pass draws
            if mi not in agreement:
                agreement[mi] = winding_agrees(mesh)
            return agreement[mi]

        for rec in self._records:
            p = rec.node
            rec.draws = []
            sp = p.payload
            if not sp.visibility_mask or not (sp.first_render_queue <= RENDER_QUEUE_MAIN
                                              <= sp.last_render_queue):
                continue
            target = (p.target_texture.width, p.target_texture.height)
            has_depth = any(v.surface.is_depth for v in p.reads)
            n = len(p.target_texture.surfaces)
            full = (1 << n) - 1
            defines = ({"COMPOSITOR_MRT_MASK": str(p.mrt_mask)}
                       if n > 1 and p.mrt_mask != full else None)
            fog = _FOG_MODES.get(getattr(getattr(scene, "fog", None), "mode", "none"), 0)
            if fog:
                # the scene's fog mode picks the fog formula of generated
                # programs, as OGRE's RTSS bakes the scene manager's mode in
                defines = {**(defines or {}), "COMPOSITOR_FOG_MODE": str(fog)}
            stencil = renderstate.stencil_state(sp.stencil) if sp.stencil is not None else None
            for mi, mesh in enumerate(scene.meshes):
                material = self._material(scene, mesh.name, mesh.material, p)
                geometry = pc.geometry("scene", p)
                key = (material, sp.scheme, p.mrt_mask if defines else -1, fog, target,
                       has_depth, geometry)
                passes = cache.get(key)
                if passes is None:
                    passes = []
                    for rp in sp.materials.passes(material):
                        pp = pc.preparer.prepare(rp, geometry, target, has_depth,
                                                 pc.unit_textures(rp), defines)
                        self.prepared.append(pp)
                        pc.overrides.apply(pp)
                        passes.append(pp)
                    cache[key] = passes
                both_faces = _culls_one_side(passes) and not agrees(mi, mesh)
                for pp in passes:
                    state = renderstate.without_culling(pp.state) if both_faces else pp.state
                    state = renderstate.with_stencil(state, stencil)
                    d = Draw(pp, self._vao(vaos, mi, pp), state,
                             (state.colour_mask, state.depth_mask))
                    # a specialised program's new variant needs its own array
                    pp.on_swap.append(lambda d=d, mi=mi, pp=pp, vaos=vaos: setattr(
                        d, "vao", self._vao(vaos, mi, pp)))
                    rec.draws.append(d)
        self._scene_ref = weakref.ref(scene)
        self._scene_key = scene_key(scene)

    def _vao(self, vaos: dict, mi: int, pp: PreparedPass) -> moderngl.VertexArray:
        # keyed by the program object, not its id: a variant given back to the
        # cache may be freed, and a new one must not find its vertex array
        vkey = (mi, pp.cp)
        vao = vaos.get(vkey)
        if vao is None:
            vao = self._meshes[mi].vertex_array(pp.cp.program, pp.cp.attributes)
            vaos[vkey] = vao
            self._vaos.append(vao)
        return vao

    def _material(self, scene: Scene, mesh: str, name: str, p: PassNode) -> str:
        # The front end's resolver knows the materials (frontend/scene.py).
        material, warning = p.payload.materials.for_mesh(scene.name, mesh, name)
        if warning is not None and warning not in self.warnings:
            self.warnings.append(warning)
        return material

    def _release_objects(self, meshes, prepared, vaos) -> None:
        pc = self._pc
        for vao in vaos:
            pc.tracker.release(vao)
        for pp in prepared:
            pc.preparer.release(pp)
        for m in meshes:
            m.release()

    def release(self) -> None:
        if self._pc is not None:
            self._release_objects(self._meshes, self.prepared, self._vaos)
        self._meshes, self.prepared, self._vaos = [], [], []
        for rec in self._records:
            rec.draws = []
        self._scene_ref = None
        self._scene_key = None


def _culls_one_side(passes: list[PreparedPass]) -> bool:
    """Every pass culls, and all cull the same side (a technique that draws
    a mesh's two sides in passes of its own does not)."""
    sides = {pp.state.cull_face if pp.state.flags & moderngl.CULL_FACE else None
             for pp in passes}
    return len(sides) == 1 and None not in sides


#: Scene fog modes, as compositor/ffp and shaders/FFP code them (FFP_FOG_MODE).
_FOG_MODES = {"none": 0, "linear": 1, "exp": 2, "exp2": 3}


def scene_key(scene: Scene) -> tuple:
    """Changes when meshes are added, removed, replaced or re-materialed, or
    the fog mode changes."""
    return (tuple((id(m), id(m.vertices), m.material) for m in scene.meshes),
            getattr(getattr(scene, "fog", None), "mode", "none"))
