"""The SSAO G-buffer through the executor: its three surfaces, which of them
each chain allocates, and front faces winning depth ties."""
from __future__ import annotations

import numpy as np
import pytest

from compositor.eval.primary import primary_hits
from compositor.eval.raycast import RayScene
from compositor.ssao.gbuffer import decode_normals
from ssao_run import GBUFFER, TECHNIQUES, chain_of, render


def test_three_surfaces_agree(res, cornell):
    """Surface 0 is the octahedron-encoded unit normal, surface 1 is p,
    surface 2 is -p.z; background is 0 in all three. The normal of a point
    of the Cornell box's walls is one of the room's axes (in view space:
    the camera looks down -z, unrotated)."""
    size = (160, 120)
    _, (s0, s1, s2) = render(res, "SSAO/HemisphereMC/NoFilter", size, cornell,
                             textures=[(GBUFFER, 0), (GBUFFER, 1), (GBUFFER, 2)])
    assert s0.shape == (120, 160, 2) and s2.shape == (120, 160, 1)
    z = s2[..., 0]
    geo = s1[..., 3] > 0
    assert 0.3 < geo.mean() < 1.0
    np.testing.assert_array_equal(z > 0, geo)
    np.testing.assert_allclose(z[geo], -s1[geo][:, 2], rtol=1e-6)
    n = decode_normals(s0[geo])
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-6)
    # facing the eye: towards it from the point
    assert np.all(np.einsum("ij,ij->i", n, -s1[geo][:, :3]) > 0)
    axis = np.abs(n).max(axis=1) > 1.0 - 2e-3
    assert axis.mean() > 0.7        # walls, floor, ceiling and the block; not the sphere
    assert np.all(s0[~geo] == 0) and np.all(s1[~geo] == 0) and np.all(z[~geo] == 0)


def _mrt_surfaces(plan) -> list[bool]:
    tex = plan.texture("SSAO/GBuffer:mrt")
    return [s.needed for s in tex.surfaces]


@pytest.mark.parametrize("technique", TECHNIQUES)
def test_chains_allocate_only_what_they_read(res, technique):
    """Techniques read the pixel's normal (surface 0) and depths (surface 2);
    the view positions (surface 1) are never allocated. UnsharpMask reads
    depth only."""
    for filter in ("NoFilter", "CrossBilateralFilter"):
        plan = res.plan(chain_of(technique, filter), (64, 48))
        needed = _mrt_surfaces(plan)
        normal = technique != "UnsharpMask" or filter == "CrossBilateralFilter"
        assert needed == [normal, False, True], (filter, needed)


@pytest.mark.parametrize("view", ["ShowViewPos", "ShowDepth"])
def test_position_and_distance_views_allocate_only_depth(res, view):
    """Positions and distances are rebuilt from the depth, as the techniques
    rebuild them: no view needs the position surface."""
    assert _mrt_surfaces(res.plan(f"SSAO/GBuffer/{view}", (64, 48))) == [False, False, True]


def test_front_faces_win_depth_ties(res, cornell):
    """A closed mesh's back face meets its front face at every silhouette edge
    at the same depth; the G-buffer must show the front face there. At
    320x240 the Cornell block's top face (seen from below: a back face) won
    the tie at one pixel of the front edge, which every technique showed as
    a dark speck on the back wall.

    Against the ray-traced primary hits (the reference's,
    compositor.eval.primary): wherever the G-buffer sees another surface
    than the ray through the pixel centre (another normal or depth), what it
    sees must be visible to the ray next door (a crease or a silhouette,
    whose pixel centre either may take); a hidden face, seen by no ray
    around, is a depth tie lost."""
    size = (320, 240)
    w, h = size
    _, (s0, s2) = render(res, "SSAO/HemisphereMC/NoFilter", size, cornell,
                         textures=[(GBUFFER, 0), (GBUFFER, 2)])
    hits = primary_hits(RayScene(cornell), cornell.camera, *size)
    view = cornell.camera.view_matrix()[:3, :3]
    ray_normal = np.zeros((h, w, 3))
    ray_depth = np.zeros((h, w))
    rows, cols = np.divmod(hits.pixel, w)
    ray_normal[rows, cols] = hits.normal @ view.T
    ray_depth[rows, cols] = hits.depth
    z = s2[..., 0]
    n = decode_normals(s0)
    both = hits.mask & (z > 0)
    same = both & (np.abs(z - ray_depth) <= 1e-3 * ray_depth) & \
        (np.einsum("ijk,ijk->ij", n, ray_normal) > 0.9)
    differs = both & ~same
    assert same.sum() > 0.98 * hits.mask.sum() and differs.sum() < 0.01 * both.sum()
    hidden = []
    for r, c in zip(*np.nonzero(differs)):
        nn = ray_normal[max(r - 1, 0):r + 2, max(c - 1, 0):c + 2].reshape(-1, 3)
        dd = ray_depth[max(r - 1, 0):r + 2, max(c - 1, 0):c + 2].reshape(-1)
        seen = (nn @ n[r, c] > 0.9) & (np.abs(dd - z[r, c]) <= 0.05 * z[r, c])
        if not seen.any():
            hidden.append((int(r), int(c)))
    assert not hidden, hidden
