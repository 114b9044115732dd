"""Vertex data: the full-screen triangle and scene meshes, by OGRE's names.

Full-screen pass convention (``render_quad``): one triangle covering the
viewport, vertices (-1,-1), (3,-1), (-1,3). Its attributes:

- ``vertex`` (vec4): (x, y, -1, 1), x and y spanning -1..1 over the viewport
  (clip space; z = -1 as OGRE's quad, so depth 0, in front of everything);
- ``uv0`` (vec2): 0..1 over the viewport, y up (v = 0 at the bottom row,
  which is how compositor textures are stored, so ``texture(t, uv0)`` reads
  the texel under the fragment);
- ``normal`` (vec3): with ``quad_normals camera_far_corners_view_space`` the
  far-plane point under the fragment in view space, with
  ``camera_far_corners_world_space`` the same point minus the camera
  position in world space (OGRE's far-corner rays; they interpolate
  linearly, so the triangle's extrapolated corners are exact); (0, 0, 1)
  otherwise.

A program that declares none of these (a ``gl_VertexID`` triangle) still
works: attributes it lacks are skipped.

Scene meshes: ``vertex`` (vec3, world space), ``normal`` (vec3), ``uv0``
(vec2, zero when the mesh has none), and the further attributes a mesh
carries (``tangent``, ``binormal``, ``colour``, ``secondary_colour``,
``uv1``..``uv7``: OGRE meshes), each from its own buffer when a program
declares it; what a mesh lacks is left to GL's default attribute value
(0, 0, 0, 1).
"""
from __future__ import annotations

import math

import moderngl
import numpy as np

from compositor.gl.tracker import ObjectTracker
from compositor.scene.camera import Camera
from compositor.scene.model import Mesh

#: NDC of the three vertices.
TRIANGLE_NDC = np.array([[-1.0, -1.0], [3.0, -1.0], [-1.0, 3.0]])
#: OGRE's quad: corners at (+-1, +-1) as OGRE's Rectangle2D draws them, its
#: strip top-left, bottom-left, top-right, bottom-right as the two triangles
#: OGRE's draw gives llvmpipe: (top-left, bottom-left, top-right) and
#: (bottom-left, bottom-right, top-right). llvmpipe interpolates from each
#: triangle's first vertex, so texel-boundary cases such as ASCII's
#: mod(uv, tile) round as in OGRE only with these vertex orders (probed
#: against OGRE 1.12's own renders, uv0 bit for bit: README, "OGRE's window").
TL, BL, TR, BR = (-1.0, 1.0), (-1.0, -1.0), (1.0, 1.0), (1.0, -1.0)
QUAD_NDC = np.array([TL, BL, TR, BL, BR, TR])


def far_corner_rays(camera: Camera, aspect: float, space: str,
                    ndc: np.ndarray = TRIANGLE_NDC) -> np.ndarray:
    """(n, 3) float32 ``normal`` values at the vertices ``ndc`` (the triangle's)."""
    tan_y = math.tan(math.radians(camera.fovy) / 2.0)
    tan_x = tan_y * aspect
    far = camera.far
    v = np.empty((len(ndc), 3))
    v[:, 0] = ndc[:, 0] * tan_x * far
    v[:, 1] = ndc[:, 1] * tan_y * far
    v[:, 2] = -far
    if space == "camera_far_corners_world_space":
        r, u, b = camera.basis()
        v = v[:, 0:1] * r + v[:, 1:2] * u + v[:, 2:3] * b
    return v.astype(np.float32)


def _layout(available: list[tuple[str, int]], wanted: set[str]) -> tuple[str, list[str]]:
    """A moderngl format for interleaved floats, padding what the program lacks."""
    parts, names = [], []
    for name, n in available:
        if name in wanted:
            parts.append(f"{n}f")
            names.append(name)
        else:
            parts.append(f"{n}x4")
    return " ".join(parts), names


class FullScreenTriangle:
    """The triangle's buffers; far-corner normals are rewritten per frame.

    ``ndc`` :data:`QUAD_NDC` makes OGRE's quad instead, whose ``uv0`` has
    v = 0 at the top (y = +1), as OGRE's (see :class:`FullScreenQuad`).
    """

    ndc = TRIANGLE_NDC
    uv_top_down = False
    mode = moderngl.TRIANGLES

    def __init__(self, ctx: moderngl.Context, tracker: ObjectTracker) -> None:
        self.ctx = ctx
        self.tracker = tracker
        ndc = self.ndc
        n = len(ndc)
        data = np.zeros((n, 6), dtype=np.float32)
        data[:, 0:2] = ndc
        data[:, 2] = -1.0
        data[:, 3] = 1.0
        data[:, 4] = (ndc[:, 0] + 1.0) / 2.0
        data[:, 5] = (1.0 - ndc[:, 1] if self.uv_top_down else ndc[:, 1] + 1.0) / 2.0
        self.static = tracker.add("buffer", ctx.buffer(data.tobytes()), data.nbytes)
        flat = np.tile(np.array([0.0, 0.0, 1.0], dtype=np.float32), (n, 1))
        self.flat_normals = tracker.add("buffer", ctx.buffer(flat.tobytes()), flat.nbytes)
        #: (space, aspect) -> buffer of far-corner rays, updated per frame.
        self.ray_buffers: dict[tuple[str, float], moderngl.Buffer] = {}

    def rays(self, space: str, aspect: float) -> moderngl.Buffer:
        key = (space, aspect)
        buf = self.ray_buffers.get(key)
        if buf is None:
            size = 12 * len(self.ndc)
            buf = self.tracker.add("buffer", self.ctx.buffer(reserve=size, dynamic=True), size)
            self.ray_buffers[key] = buf
        return buf

    def update_rays(self, camera: Camera) -> None:
        for (space, aspect), buf in self.ray_buffers.items():
            buf.write(far_corner_rays(camera, aspect, space, self.ndc).tobytes())

    def vertex_array(self, program: moderngl.Program, attributes: set[str],
                     quad_normals: str, aspect: float) -> moderngl.VertexArray:
        content = []
        fmt, names = _layout([("vertex", 4), ("uv0", 2)], attributes)
        if names:
            content.append((self.static, fmt, *names))
        if "normal" in attributes:
            buf = self.rays(quad_normals, aspect) if quad_normals else self.flat_normals
            content.append((buf, "3f", "normal"))
        vao = self.ctx.vertex_array(program, content)
        return self.tracker.add("vertex_array", vao)

    def release(self) -> None:
        for buf in [self.static, self.flat_normals, *self.ray_buffers.values()]:
            self.tracker.release(buf)
        self.ray_buffers.clear()


class FullScreenQuad(FullScreenTriangle):
    """OGRE's full-screen quad, for OGRE's quad vertex programs: corners at
    (+-1, +-1) (``StdQuad_vp.glsl`` derives uv from ``sign(vertex.xy)``, which
    a triangle's corners at 3 would break), ``uv0`` with v = 0 at the top, as
    OGRE's Rectangle2D gives it."""

    ndc = QUAD_NDC
    uv_top_down = True
    mode = moderngl.TRIANGLES


class MeshBuffers:
    """One mesh uploaded: interleaved vertex/normal/uv0 and 32-bit indices."""

    def __init__(self, ctx: moderngl.Context, tracker: ObjectTracker, mesh: Mesh) -> None:
        self.ctx = ctx
        self.tracker = tracker
        self.mesh = mesh
        n = len(mesh.vertices)
        data = np.zeros((n, 8), dtype=np.float32)
        data[:, 0:3] = mesh.vertices
        data[:, 3:6] = mesh.normals
        if mesh.uvs is not None:
            data[:, 6:8] = mesh.uvs
        faces = np.ascontiguousarray(mesh.faces, dtype=np.uint32)
        self.vbo = tracker.add("buffer", ctx.buffer(data.tobytes()), data.nbytes)
        self.ibo = tracker.add("buffer", ctx.buffer(faces.tobytes()), faces.nbytes)
        self.index_count = int(faces.size)
        #: name -> (buffer, components) of the mesh's further attributes
        self.extra: dict[str, tuple[moderngl.Buffer, int]] = {}
        for name, values in mesh.attributes.items():
            a = np.ascontiguousarray(values, dtype=np.float32).reshape(n, -1)
            self.extra[name] = (tracker.add("buffer", ctx.buffer(a.tobytes()), a.nbytes),
                                a.shape[1])

    def vertex_array(self, program: moderngl.Program, attributes: set[str]
                     ) -> moderngl.VertexArray:
        fmt, names = _layout([("vertex", 3), ("normal", 3), ("uv0", 2)], attributes)
        content = [(self.vbo, fmt, *names)] if names else []
        for name, (buf, comps) in self.extra.items():
            if name in attributes:
                content.append((buf, f"{comps}f", name))
        vao = self.ctx.vertex_array(program, content, index_buffer=self.ibo, index_element_size=4)
        return self.tracker.add("vertex_array", vao)

    def release(self) -> None:
        self.tracker.release(self.vbo)
        self.tracker.release(self.ibo)
        for buf, _ in self.extra.values():
            self.tracker.release(buf)
        self.extra.clear()
