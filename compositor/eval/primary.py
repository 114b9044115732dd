"""Primary hits: the surface point, normal and mask of every pixel, as the G-buffer sees them.

The reference casts one primary ray per pixel with
:meth:`Camera.world_rays` (through the pixel centre, row 0 = top). That is
where GL rasterises the G-buffer: a fragment is generated at the pixel
centre and its position and normal are the triangle's vertex attributes
interpolated (perspective-correctly, i.e. with the true barycentrics of the
point on the triangle) at that centre. A ray through the centre hits that
same point of the same triangle, so the two agree pixel for pixel, with these
exceptions:

* **silhouettes**: where a triangle edge passes near a pixel centre, the
  rasteriser's fill rule and the ray tracer's edge test may pick different
  triangles (a sub-pixel, measure-zero disagreement);
* **depth precision**: the G-buffer resolves visibility with a 24- or 32-bit
  depth buffer, the ray tracer with exact float32 distances, so surfaces a
  depth-buffer step apart (z-fighting) may resolve differently, more so far
  from the camera;
* **clipping**: GL clips fragments outside ``near <= depth <= far``; the
  primary ray starts on the near plane and ends on the far plane to match
  (geometry closer than ``near`` is seen through, as in GL).

Normals follow the G-buffer's rule (``shaders/SSAO/GBufferFP.glsl``,
``viewerFacingNormal``), so that both integrate over the same hemisphere:
the face normal is turned towards the eye; the shading normal is the
normalised interpolated vertex normal (the face normal if that is zero or
not finite), negated if it points into the face's back half-space (a mesh
with flipped normals), and, if it still leans away from the eye (smooth
normals at a silhouette), mirrored onto the eye's side of the plane
perpendicular to the view ray. Ray origins are lifted along the eye-facing
face normal. Pixels with no geometry are background: not in the mask, NaN
in the reference.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from compositor.eval.raycast import RayScene
from compositor.scene.camera import Camera


@dataclass
class PrimarySamples:
    """Visible surface per pixel of a W x H view (row 0 = top)."""

    width: int
    height: int
    mask: np.ndarray              # (H, W) bool: geometry in this pixel
    pixel: np.ndarray             # (P,) flat pixel index (row-major) of each sample
    position: np.ndarray          # (P, 3) float64 world position
    normal: np.ndarray            # (P, 3) float64 shading normal, faces the viewer
    geometric_normal: np.ndarray  # (P, 3) float64 face normal, faces the viewer
    view_dir: np.ndarray          # (P, 3) float64 unit primary-ray direction
    depth: np.ndarray             # (P,) float64 view-space depth (distance along -Z)

    @property
    def count(self) -> int:
        return len(self.pixel)


def face_viewer(normal: np.ndarray, geometric: np.ndarray,
                view_dir: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The G-buffer normal rule (module docstring): (shading, geometric), both facing -view_dir.

    ``normal`` is the unit interpolated normal (already the face normal
    where it was zero), ``geometric`` the unit face normal, ``view_dir`` the
    unit primary-ray direction (the eye is at ``-view_dir``).
    """
    to_eye = -view_dir
    ng = geometric.copy()
    # A degenerate face (zero normal) cannot say which side we see: face the eye.
    zero = ~np.any(ng != 0.0, axis=1)
    ng[zero] = to_eye[zero]
    ng[np.einsum("ij,ij->i", ng, to_eye) < 0.0] *= -1.0
    ns = normal.copy()
    ns[np.einsum("ij,ij->i", ns, ng) < 0.0] *= -1.0
    nv = np.einsum("ij,ij->i", ns, to_eye)
    lean = nv < 0.0
    ns[lean] -= 2.0 * nv[lean, None] * to_eye[lean]
    return ns, ng


def _dot(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Row-wise a . v, written out per component: a matrix-vector product may take
    a BLAS path whose rounding depends on how many rows there are, and a tile of
    an image must give its pixels the same bits as the whole image does."""
    return a[:, 0] * v[0] + a[:, 1] * v[1] + a[:, 2] * v[2]


def primary_hits(rays: RayScene, camera: Camera, width: int, height: int,
                 rows: tuple[int, int] | None = None) -> PrimarySamples:
    """Cast one ray per pixel centre, clipped to the camera's near and far planes.

    ``rows=(y0, y1)``: only the pixels of those rows of the W x H view (a
    tile); ``pixel`` and ``mask`` still index the whole image, and every
    sample is bit-identical to the whole image's.
    """
    y0, y1 = (0, height) if rows is None else (int(rows[0]), int(rows[1]))
    if not 0 <= y0 <= y1 <= height:
        raise ValueError(f"rows {y0}..{y1} are not within 0..{height}")
    eye, dirs = camera.world_rays(width, height, (y0, y1))
    dirs = dirs.reshape(-1, 3)
    _, _, back = camera.basis()
    # Ray parameter -> view depth: depth = t * cos(angle to the view axis).
    cos_axis = _dot(dirs, -back)
    t_near = camera.near / cos_axis
    t_far = camera.far / cos_axis
    origins = eye[None, :] + dirs * t_near[:, None]
    hits = rays.intersect(origins.astype(np.float32), dirs.astype(np.float32),
                          (t_far - t_near).astype(np.float32))
    index = np.flatnonzero(hits.hit)
    surf = rays.surface(hits, index)
    view = dirs[index]
    ns, ng = face_viewer(surf.shading_normal, surf.geometric_normal, view)
    depth = _dot(surf.position - eye, -back)
    mask = np.zeros(width * height, dtype=bool)
    pixel = index + y0 * width
    mask[pixel] = True
    return PrimarySamples(width, height, mask.reshape(height, width), pixel,
                          surf.position, ns, ng, view, depth)
