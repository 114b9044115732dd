"""SSAO/Post/EdgeAwareFilter/Separable (shaders/SSAO/EdgeAwareFilterSeparableFP.glsl):
EdgeAwareFilter as two 1D passes. Where no edge is within 2 pixels its weights
factor, so it must equal the 2D filter there (measured: within 6e-8; 1e-5
allows another compiler's rounding) and remove the 4x4 tile pattern the same
way; across an edge it must stop as the 2D filter does."""
from __future__ import annotations

import math

import numpy as np

from ssao_harness import Texture, camera_uniforms, depth_texture, normal_texture
from ssao_scenes import Quad, render
from ssao_techniques import material_params, material_vector, run_filter

from compositor.scene.camera import Camera

PASSES = ("SSAO/Post/EdgeAwareFilterSeparable/X", "SSAO/Post/EdgeAwareFilterSeparable/Y")
#: The separable form has the 2D filter's plane, normal and gradient terms, not
#: the radius edge it gained later (i13-accuracy): compared with that edge off.
NO_RADIUS_EDGE = {"cRadiusTolerance": 0.0}


def run_separable(runner, occlusion: np.ndarray, gbuf, **overrides) -> np.ndarray:
    """The compositor's two passes: rows into a PF_FLOAT32_R texture, then columns."""
    size = gbuf.size
    cam = camera_uniforms(gbuf.camera, *size)
    params = {**material_params(PASSES[0]), **overrides}
    tex = {"sNormalDepth": normal_texture(gbuf.normal_depth),
           "sDepth": depth_texture(gbuf.view_depth())}
    out = np.asarray(occlusion, dtype=np.float32)
    for direction in (material_vector(m, "cDirection") for m in PASSES):
        res = runner.run("EdgeAwareFilterSeparableFP.glsl", size,
                         {"sOcclusion": Texture(np.ascontiguousarray(out), address="clamp"), **tex},
                         {**cam, **params, "cDirection": direction})
        out = res[..., 0]
    return out


def _slanted_wall_and_board():
    cam = Camera(position=(0.0, 0.0, 10.0), target=(0.0, 0.0, 0.0))
    a = math.radians(60.0)
    wall = Quad((0.0, 0.0, 0.0), (30.0 * math.cos(a), 0.0, -30.0 * math.sin(a)), (0.0, 30.0, 0.0))
    board = Quad((0.0, 0.0, 5.0), (0.6, 0.0, 0.0), (0.0, 0.6, 0.0))
    gbuf = render(cam, 64, 48, [wall, board])
    board_px = gbuf.hit & (gbuf.normal_depth[..., 2] > 0.999)
    return gbuf, board_px


def _away_from(mask: np.ndarray, d: int = 2) -> np.ndarray:
    near = mask.copy()
    for dy in range(-d, d + 1):
        for dx in range(-d, d + 1):
            near |= np.roll(np.roll(mask, dy, 0), dx, 1)
    return ~near


def test_it_equals_the_2d_filter_away_from_edges_and_cancels_the_tile(runner):
    gbuf, board_px = _slanted_wall_and_board()
    yy, xx = np.mgrid[0:48, 0:64]
    pattern = ((xx & 3) + 4 * (yy & 3)) / 15.0
    occ = np.where(board_px, 0.0, pattern).astype(np.float32)
    sep = run_separable(runner, occ, gbuf)
    full = run_filter(runner, "EdgeAwareFilter", occ, gbuf, **NO_RADIUS_EDGE)
    assert np.all(np.isfinite(sep)) and sep.min() >= 0.0 and sep.max() <= 1.0
    inner = np.zeros_like(board_px)
    inner[4:-4, 4:-4] = True
    far = inner & gbuf.hit & ~board_px & _away_from(board_px) & _away_from(~gbuf.hit)
    assert far.sum() > 300
    np.testing.assert_allclose(sep[far], full[far], atol=1e-5)
    assert np.abs(sep[far] - 0.5).max() < 0.02
    # the board (0) is not lightened by the wall around it
    assert sep[board_px].max() < 0.05


def test_it_stops_at_a_crease_as_the_2d_filter_does(runner):
    """A floor meeting a wall: dark on one plane, light on the other; the
    normal edge keeps the planes apart in both forms."""
    cam = Camera(position=(0.0, 2.0, 8.0), target=(0.0, 0.0, 0.0))
    floor = Quad((-10.0, 0.0, -2.0), (20.0, 0.0, 0.0), (0.0, 0.0, 12.0))
    wall = Quad((-10.0, 0.0, -2.0), (20.0, 0.0, 0.0), (0.0, 10.0, 0.0))
    gbuf = render(cam, 64, 48, [floor, wall])
    up = gbuf.hit & (gbuf.normal_depth[..., 1] > 0.9)           # the floor's pixels
    occ = np.where(up, 0.2, 0.9).astype(np.float32)
    sep = run_separable(runner, occ, gbuf)
    full = run_filter(runner, "EdgeAwareFilter", occ, gbuf, **NO_RADIUS_EDGE)
    wall_px = gbuf.hit & ~up
    inner = np.zeros_like(up)
    inner[3:-3, 3:-3] = True
    assert (inner & up).sum() > 100 and (inner & wall_px).sum() > 100
    for out in (sep, full):
        assert np.abs(out[inner & up] - 0.2).max() < 0.02
        assert np.abs(out[inner & wall_px] - 0.9).max() < 0.02
