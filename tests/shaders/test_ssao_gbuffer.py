"""The G-buffer pass (GBufferVP/FP.glsl) on real triangles against the analytic G-buffer.

The techniques' tests use analytic G-buffers; these tests make sure the real
pass writes the same encoding (and so that the analytic one is a faithful
stand-in), and that it cleans up bad mesh data.
"""
from __future__ import annotations

import numpy as np
import pytest

from compositor.scene.camera import Camera
from compositor.ssao.gbuffer import decode_normals
from ssao_harness import rasterise_gbuffer
from ssao_scenes import CORNELL_CAMERA, Quad, quad_mesh, render, room

SIZE = (64, 48)
#: The half-float octahedral normal's error bound, per component
#: (SSAOOctahedral.glsl: 1.1e-3 radians).
NORMAL_ATOL = 1.5e-3


def gbuffer(runner, camera, meshes, **kw) -> np.ndarray:
    """The rasterised G-buffer read as the analytic one is laid out (H, W, 4):
    the decoded normal where there is geometry (else 0), and w = distance /
    far rebuilt from the view depth (surface 2), as gbufferDistance does."""
    s0, _, s2 = rasterise_gbuffer(runner, camera, SIZE, meshes, **kw)
    rays = camera.view_rays(*SIZE)
    geo = s2 > 0
    n = np.where(geo[..., None], decode_normals(s0), 0.0)
    w = s2 * np.linalg.norm(rays, axis=-1) / camera.far
    return np.concatenate([n, w[..., None]], axis=-1)


def _interior(mask: np.ndarray, margin: int = 1) -> np.ndarray:
    """Pixels whose (2 margin + 1)^2 neighbourhood is all inside ``mask``:
    away from silhouettes, where the rasteriser and the ray caster may disagree
    on which surface a pixel centre falls on."""
    out = mask.copy()
    for dy in range(-margin, margin + 1):
        for dx in range(-margin, margin + 1):
            out &= np.roll(np.roll(mask, dy, 0), dx, 1)
    out[:margin] = out[-margin:] = False
    out[:, :margin] = out[:, -margin:] = False
    return out


def _same_surface(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Pixels where two G-buffers see the same surface (normals agree)."""
    return (np.sum(a[..., :3] * b[..., :3], axis=-1) > 0.999) & (a[..., 3] > 0) & (b[..., 3] > 0)


@pytest.fixture(scope="module")
def room_meshes():
    return [quad_mesh(q) for q in room()]


def test_matches_analytic_gbuffer(runner, room_meshes):
    _, s1, s2 = rasterise_gbuffer(runner, CORNELL_CAMERA, SIZE, room_meshes)
    s0 = gbuffer(runner, CORNELL_CAMERA, room_meshes)
    ref = render(CORNELL_CAMERA, *SIZE, room())
    ok = _interior(_same_surface(s0, ref.normal_depth))
    assert ok.sum() > 0.3 * ok.size    # the room fills about half the view
    np.testing.assert_allclose(s0[ok][:, :3], ref.normal_depth[ok][:, :3], atol=NORMAL_ATOL)
    # distance / far rebuilt from the depth; compare as distances (world units)
    np.testing.assert_allclose(s0[ok][:, 3] * CORNELL_CAMERA.far,
                               ref.normal_depth[ok][:, 3] * CORNELL_CAMERA.far, rtol=1e-4)
    np.testing.assert_allclose(s1[ok][:, :3], ref.position[ok][:, :3], rtol=1e-4, atol=1e-4)
    assert np.all(s1[ok][:, 3] == 1.0)
    # surface 2: the view depth -z, what the techniques sample
    np.testing.assert_allclose(s2[ok], -ref.position[ok][:, 2], rtol=1e-4)
    np.testing.assert_allclose(s2[ok], ref.view_depth()[ok], rtol=1e-4)


def test_background_is_zero_and_geometry_positive(runner, room_meshes):
    s0, s1, s2 = rasterise_gbuffer(runner, CORNELL_CAMERA, SIZE, room_meshes)
    ref = render(CORNELL_CAMERA, *SIZE, room())
    bg = _interior(~ref.hit, 1)
    assert bg.any()
    assert np.all(s0[bg] == 0.0) and np.all(s1[bg] == 0.0) and np.all(s2[bg] == 0.0)
    geo = s1[..., 3] > 0
    assert np.all(s1[geo][:, 3] == 1.0)
    np.testing.assert_array_equal(s2 > 0, geo)
    assert np.all(np.abs(s0[geo]) <= 1.0)      # on the octahedron's square
    n = np.linalg.norm(decode_normals(s0[geo]), axis=-1)
    np.testing.assert_allclose(n, 1.0, atol=1e-6)


@pytest.mark.parametrize("flip_winding,normal_scale", [
    (True, 1.0),      # faces wound the other way: drawn anyway (both faces)
    (False, -1.0),    # normals flipped against the winding
    (True, -1.0),
    (False, 0.0),     # zero normals: the face normal replaces them
])
def test_bad_mesh_normals_are_repaired(runner, flip_winding, normal_scale):
    meshes = [quad_mesh(q, flip_winding=flip_winding, normal_scale=normal_scale)
              for q in room()]
    s0 = gbuffer(runner, CORNELL_CAMERA, meshes)
    ref = render(CORNELL_CAMERA, *SIZE, room())
    geo = _interior((s0[..., 3] > 0) & ref.hit, 1)
    # same geometry seen, with normals facing the viewer and equal to the true ones
    agree = np.sum(s0[..., :3] * ref.normal_depth[..., :3], axis=-1)
    assert np.mean(agree[geo] > 0.999) > 0.97
    assert np.all(np.isfinite(s0))


def test_open_mesh_seen_from_behind(runner):
    # a single quad whose normal points away from the camera: the visible side
    # gets a normal towards the camera
    cam = Camera(position=(0.0, 0.0, 10.0), target=(0.0, 0.0, 0.0))
    q = Quad((0.0, 0.0, 0.0), (3.0, 0.0, 0.0), (0.0, -3.0, 0.0))   # u x v = -z
    s0 = gbuffer(runner, cam, [quad_mesh(q)])
    geo = s0[..., 3] > 0
    assert geo.sum() > 100
    assert np.all(s0[geo][:, 2] > 0.999)      # view-space +z: towards the eye


@pytest.mark.parametrize("mask", [1, 2, 3, 4, 5, 6, 7])
def test_mrt_mask_skips_unused_surfaces(runner, room_meshes, mask):
    full0, full1, full2 = rasterise_gbuffer(runner, CORNELL_CAMERA, SIZE, room_meshes)
    s0, s1, s2 = rasterise_gbuffer(runner, CORNELL_CAMERA, SIZE, room_meshes,
                                   defines={"COMPOSITOR_MRT_MASK": mask})
    if mask & 1:
        np.testing.assert_array_equal(s0, full0)
    else:
        assert np.all(s0 == 0.0)
    if mask & 2:
        np.testing.assert_array_equal(s1, full1)
    else:
        assert np.all(s1 == 0.0)
    if mask & 4:
        np.testing.assert_array_equal(s2, full2)
    else:
        assert np.all(s2 == 0.0)


def test_extreme_near_far_ratio(runner):
    # near/far = 1e-6: the depth spans 1e-6..1 of far and stays exact in float32
    cam = Camera(position=(0.0, 5.0, 20.0), target=(0.0, 5.0, 0.0), near=1e-3, far=1e3)
    meshes = [quad_mesh(q) for q in room()]
    s0 = gbuffer(runner, cam, meshes)
    s2 = rasterise_gbuffer(runner, cam, SIZE, meshes)[2]
    ref = render(cam, *SIZE, room())
    ok = _interior(_same_surface(s0, ref.normal_depth))
    assert ok.sum() > 0.3 * ok.size
    np.testing.assert_allclose(s0[ok][:, 3], ref.normal_depth[ok][:, 3], rtol=1e-4)
    np.testing.assert_allclose(s2[ok], ref.view_depth()[ok], rtol=1e-4)
