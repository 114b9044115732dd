"""Primary hits: the same pixels, positions and normals as the G-buffer."""
from __future__ import annotations

import math

import numpy as np
import pytest

from compositor.eval.primary import face_viewer, primary_hits
from compositor.eval.raycast import RayScene
from compositor.eval.shapes import make_mesh, quad
from compositor.scene.camera import Camera
from compositor.scene.model import Scene

W, H = 40, 30


def _plane_scene(half=100.0, y=0.0) -> Scene:
    return Scene("plane", [quad("floor", (0, y, 0), (0, 0, half), (half, 0, 0))])


def _analytic_plane_hits(camera: Camera, half: float, y: float = 0.0):
    """Ray-plane intersection per pixel centre, clipped to the quad and to near/far depth."""
    eye, d = camera.world_rays(W, H)
    _, _, back = camera.basis()
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (y - eye[1]) / d[..., 1]
    p = eye + t[..., None] * d
    depth = t * (d @ -back)
    mask = ((t > 0) & (np.abs(p[..., 0]) <= half) & (np.abs(p[..., 2]) <= half)
            & (depth >= camera.near) & (depth <= camera.far))
    return mask, p


def test_hits_are_the_ray_plane_intersections_of_the_pixel_centres():
    """Mask and positions agree with the analytic intersection of Camera.world_rays."""
    cam = Camera(position=(0.0, 5.0, 10.0), target=(0.0, 0.0, -30.0))
    scene = _plane_scene(half=60.0)
    prim = primary_hits(RayScene(scene), cam, W, H)
    mask, p = _analytic_plane_hits(cam, 60.0)
    assert 0 < mask.sum() < W * H   # the horizon is in view: both hits and background
    np.testing.assert_array_equal(prim.mask, mask)
    got = prim.position
    want = p.reshape(-1, 3)[prim.pixel]
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-5 * np.abs(want).max())
    assert np.all(got[:, 1] == 0.0)          # on the plane exactly (barycentric position)
    assert np.all(prim.normal == [0.0, 1.0, 0.0])
    # depth is the view-space distance along -Z
    _, _, back = cam.basis()
    np.testing.assert_allclose(prim.depth, (want - np.asarray(cam.position)) @ -back, rtol=1e-6)


def test_geometry_closer_than_near_is_seen_through_and_beyond_far_is_background():
    """GL clips fragments outside [near, far]; the primary rays start and end on those planes."""
    cam = Camera(position=(0.0, 5.0, 10.0), target=(0.0, 0.0, -30.0), near=0.5, far=80.0)
    floor = quad("floor", (0, 0, 0), (0, 0, 60), (60, 0, 0))
    # A screen right in front of the eye (view depth 0.2 < near), covering the whole view.
    r, u, back = cam.basis()
    centre = np.asarray(cam.position) - 0.2 * back
    screen = quad("screen", centre, 5 * r, 5 * u)
    with_screen = primary_hits(RayScene(Scene("s", [floor, screen])), cam, W, H)
    without = primary_hits(RayScene(Scene("s", [floor])), cam, W, H)
    np.testing.assert_array_equal(with_screen.mask, without.mask)
    np.testing.assert_array_equal(with_screen.position, without.position)
    mask, _ = _analytic_plane_hits(cam, 60.0)
    np.testing.assert_array_equal(without.mask, mask)  # depth <= 80 clips the far floor
    # A wall beyond far: nothing at all.
    far_wall = quad("wall", (0, 0, -200), (100, 0, 0), (0, 100, 0))
    assert not primary_hits(RayScene(Scene("s", [far_wall])), cam, W, H).mask.any()


def test_shading_normal_is_the_interpolated_vertex_normal():
    """On a quad with four different vertex normals, the normal at each hit is the
    barycentric blend of its triangle's vertex normals, normalised."""
    verts = np.array([[-2, 0, -2], [2, 0, -2], [2, 0, 2], [-2, 0, 2]], dtype=float)
    norms = np.array([[0.3, 1, 0], [-0.2, 1, 0.4], [0, 1, -0.5], [0.1, 1, 0.1]], dtype=float)
    mesh = make_mesh("tilted", verts, np.array([[0, 2, 1], [0, 3, 2]]), norms)
    cam = Camera(position=(0.3, 6.0, 0.2), target=(0.0, 0.0, 0.0))
    prim = primary_hits(RayScene(Scene("t", [mesh])), cam, W, H)
    assert prim.count > 100
    n = mesh.normals.astype(np.float64)
    v = mesh.vertices.astype(np.float64)
    for k in range(0, prim.count, 37):
        p = prim.position[k]
        for face in mesh.faces:
            a, b, c = v[face]
            m = np.array([b - a, c - a]).T[[0, 2]]       # the quad is flat in y = 0
            uv = np.linalg.solve(m, (p - a)[[0, 2]])
            if uv.min() >= -1e-9 and uv.sum() <= 1 + 1e-9:
                want = (1 - uv.sum()) * n[face[0]] + uv[0] * n[face[1]] + uv[1] * n[face[2]]
                want /= np.linalg.norm(want)
                np.testing.assert_allclose(prim.normal[k], want, atol=1e-5)
                break
        else:
            pytest.fail(f"hit {p} is on no triangle")


def test_flipped_and_zero_vertex_normals_follow_the_gbuffer_rule():
    """Normals pointing into the face's back half-space are negated; zero ones become the
    face normal."""
    good = quad("q", (0, 0, 0), (0, 0, 5), (5, 0, 0))
    flipped = make_mesh("f", good.vertices, good.faces, -good.normals.astype(float))
    # make_mesh re-winds faces to agree with the normals: undo that, as a bad file would have it
    flipped.faces = good.faces.copy()
    zero = quad("z", (0, 0, 0), (0, 0, 5), (5, 0, 0))
    zero.normals = np.zeros_like(zero.normals)
    cam = Camera(position=(1.0, 4.0, 3.0), target=(0.0, 0.0, 0.0))
    ref = primary_hits(RayScene(Scene("g", [good])), cam, W, H)
    for mesh in (flipped, zero):
        prim = primary_hits(RayScene(Scene("x", [mesh])), cam, W, H)
        np.testing.assert_array_equal(prim.mask, ref.mask)
        np.testing.assert_allclose(prim.normal, ref.normal, atol=1e-12)
        np.testing.assert_allclose(prim.geometric_normal, ref.geometric_normal, atol=1e-12)


def test_back_faces_get_normals_facing_the_eye():
    """A quad seen from behind (winding and normals point away) still gets eye-facing normals."""
    cam = Camera(position=(0.5, -4.0, 2.0), target=(0.0, 0.0, 0.0))   # below the floor
    prim = primary_hits(RayScene(_plane_scene(10.0)), cam, W, H)
    assert prim.count > 100
    assert np.all(np.einsum("ij,ij->i", prim.normal, prim.view_dir) < 0)
    assert np.all(prim.normal == [0.0, -1.0, 0.0])
    assert np.all(prim.geometric_normal == [0.0, -1.0, 0.0])


def test_silhouette_lean_is_mirrored_onto_the_eye_side():
    """A shading normal leaning away from the eye is reflected across the plane perpendicular
    to the view ray: unit length, facing the eye, the component across the ray unchanged."""
    view = np.array([[0.0, 0.0, -1.0]])
    face = np.array([[0.0, 0.6, 0.8]])                      # faces the eye (+z side)
    lean = np.array([[0.0, math.sin(1.65), math.cos(1.65)]])  # slightly past perpendicular
    assert lean[0] @ face[0] > 0 and lean[0] @ -view[0] < 0
    ns, ng = face_viewer(lean, face, view)
    assert ns[0] @ -view[0] > 0
    assert abs(np.linalg.norm(ns[0]) - 1.0) < 1e-12
    assert abs(ns[0, 1] - lean[0, 1]) < 1e-12 and abs(ns[0, 2] + lean[0, 2]) < 1e-12
    np.testing.assert_array_equal(ng, face)


def test_grazing_views_hit_the_plane_accurately():
    """A camera 1 unit above a huge plane, looking 89.9 degrees from its normal.

    Hits far away (hundreds of units at a grazing angle) still lie on the
    plane exactly and match the analytic intersection of the float32 rays
    within float32's own error there.
    """
    angle = math.radians(89.9)
    target = (math.sin(angle) * 1000.0, 1.0 - math.cos(angle) * 1000.0, 0.0)
    cam = Camera(position=(0.0, 1.0, 0.0), target=target, fovy=2.0, near=0.01, far=2000.0)
    scene = _plane_scene(half=1e4)
    prim = primary_hits(RayScene(scene), cam, W, H)
    mask, _ = _analytic_plane_hits(cam, 1e4)
    np.testing.assert_array_equal(prim.mask, mask)
    # The analytic hit of the float32 ray Embree traced (as the GPU would, in float32):
    eye, d = cam.world_rays(W, H)
    d = d.reshape(-1, 3)[prim.pixel]
    _, _, back = cam.basis()
    o = (eye + d * (cam.near / (d @ -back))[:, None]).astype(np.float32).astype(np.float64)
    d32 = d.astype(np.float32).astype(np.float64)
    want = o + (-o[:, 1] / d32[:, 1])[:, None] * d32
    dist = np.linalg.norm(want - eye, axis=1)
    assert dist.max() > 500.0
    err = np.linalg.norm(prim.position - want, axis=1)
    # float32 intersection: the hit distance is ill-conditioned by 1/sin(grazing angle),
    # and float32 barycentrics carry an error of a few ulps of the triangle's size.
    bound = 16 * 2.0 ** -24 * (dist / np.abs(d32[:, 1]) + 2e4)
    assert np.all(err <= bound)
    assert np.all(prim.position[:, 1] == 0.0)
