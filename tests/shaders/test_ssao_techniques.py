"""Property tests of the six SSAO techniques on analytic G-buffers.

Each technique writes accessibility (1 = open): an open plane must read 1,
a crease must be darker than a wall's centre, and no input -- degenerate
normals, NaN and Inf in the G-buffer, background, extreme radii, depth
ranges and sample counts -- may give anything outside [0, 1].
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from compositor.scene.camera import Camera
from ssao_scenes import CORNELL_CAMERA, Quad, Sphere, facing_plane, pixel_of, render, room
from ssao_techniques import SAMPLE_COUNTS, TECHNIQUES, run_technique

SIZE = (64, 48)
ALL = list(TECHNIQUES)
SAMPLING = ["Crytek", "HemisphereMC", "HorizonBased", "Volumetric", "GTAO",
            "VisibilityBitmask", "VisibilityBitmaskBackFaces"]   # have a sample radius

#: At 64x48 a pixel is ~0.4 units wide at the room's depth, and one pixel of
#: the floor near the back wall spans ~2 units of depth: the crease kernel
#: (3 pixels apart by default, meant for 800x600) is set to 1 pixel and its
#: range to 5 units, so that the floor's pixels next to a wall are in range.
SMALL_IMAGE = {"CreaseShading": {"cKernelSize": 1.0, "cRange": 5.0}}


def _run(runner, name, gbuf, **kw):
    return run_technique(runner, name, gbuf, **{**SMALL_IMAGE.get(name, {}), **kw})


def _check_range(ao: np.ndarray) -> None:
    assert np.all(np.isfinite(ao)), "NaN or Inf in the occlusion"
    assert ao.min() >= 0.0 and ao.max() <= 1.0, (ao.min(), ao.max())


def _interior(a: np.ndarray, margin: int = 4) -> np.ndarray:
    return a[margin:-margin, margin:-margin]


# --------------------------------------------------------------------------
# Open surfaces are unoccluded
# --------------------------------------------------------------------------

@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("screen_space", [0.0, 1.0])
def test_open_plane_facing_camera_is_unoccluded(runner, name, screen_space):
    gbuf = render(CORNELL_CAMERA, *SIZE, facing_plane(distance=20.0))
    extra = {"cSampleInScreenspace": screen_space} if name in SAMPLING else {}
    ao = _run(runner, name, gbuf, **extra)
    _check_range(ao)
    assert np.all(_interior(ao) >= 0.98), _interior(ao).min()


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("angle", [45.0, 80.0, 89.0])
def test_open_slanted_plane_is_unoccluded(runner, name, angle):
    # a large square turned about the vertical axis, seen from 10 units
    cam = Camera(position=(0.0, 0.0, 10.0), target=(0.0, 0.0, 0.0))
    a = math.radians(angle)
    quad = Quad((0.0, 0.0, 0.0), (30.0 * math.cos(a), 0.0, -30.0 * math.sin(a)), (0.0, 30.0, 0.0))
    gbuf = render(cam, *SIZE, [quad])
    ao = _run(runner, name, gbuf)
    _check_range(ao)
    inside = _interior(gbuf.hit)
    assert inside.sum() > 200
    assert np.all(_interior(ao)[inside] >= 0.98), _interior(ao)[inside].min()


FLOAT16 = {"SSAO_DEPTH_EPSILON": "2.0e-3"}     # docs/ssao.md: float16 G-buffers


@pytest.mark.parametrize("name", ALL)
def test_open_plane_in_float16_gbuffer(runner, name):
    """A float16 G-buffer (11-bit significands) must not make a plane
    self-occlude, given the depth precision it has."""
    gbuf = render(CORNELL_CAMERA, *SIZE, facing_plane(distance=20.0))
    gbuf.normal_depth = gbuf.normal_depth.astype(np.float16)
    ao = _run(runner, name, gbuf, defines=FLOAT16)
    _check_range(ao)
    if name == "Crytek":
        # each pixel's sphere estimate a = 1/2 +- noise, and min(2a, 1)
        # doubles the noise below 1; the 4x4 tile's mean is what the box
        # filter shows (test_ssao_filters checks the filter itself)
        assert _interior(ao).min() >= 0.95
        tiles = _interior(ao)[:36, :52].reshape(9, 4, 13, 4).mean(axis=(1, 3))
        assert tiles.min() >= 0.99, tiles.min()
    else:
        assert np.all(_interior(ao) >= 0.98), _interior(ao).min()


@pytest.mark.parametrize("name", ALL)
def test_crease_in_float16_gbuffer(runner, name, room_gbuffer):
    """float16 keeps creases dark: the precision margins do not wash them out."""
    import copy
    gbuf = copy.copy(room_gbuffer)
    gbuf.normal_depth = room_gbuffer.normal_depth.astype(np.float16)
    ao16 = _run(runner, name, gbuf, defines=FLOAT16)
    ao32 = _run(runner, name, room_gbuffer)
    _check_range(ao16)
    w, h = SIZE
    corner = pixel_of(CORNELL_CAMERA, w, h, (-4.9, 0.1, -4.9))
    centre = pixel_of(CORNELL_CAMERA, w, h, (0.0, 5.0, -5.0))
    assert _block(ao16, corner) < _block(ao16, centre) - 0.01
    assert abs(_block(ao16, corner) - _block(ao32, corner)) < 0.05


@pytest.mark.parametrize("name", ALL)
def test_background_is_exactly_unoccluded(runner, name):
    gbuf = render(CORNELL_CAMERA, *SIZE, [Sphere((0.0, 5.0, 0.0), 3.0)])
    ao = _run(runner, name, gbuf)
    _check_range(ao)
    assert np.all(ao[~gbuf.hit] == 1.0)


# --------------------------------------------------------------------------
# Creases are darker
# --------------------------------------------------------------------------

@pytest.fixture(scope="module")
def room_gbuffer():
    return render(CORNELL_CAMERA, *SIZE, room())


def _block(ao: np.ndarray, rc: tuple[int, int]) -> float:
    r, c = rc
    return float(ao[r - 1:r + 1, c - 2:c + 2].mean())     # a 2x4 block: spans the 4x4 tile


@pytest.mark.parametrize("name", ALL)
def test_crease_is_darker_than_wall_centre(runner, name, room_gbuffer):
    ao = _run(runner, name, room_gbuffer)
    _check_range(ao)
    w, h = SIZE
    crease = pixel_of(CORNELL_CAMERA, w, h, (0.0, 0.05, -4.95))       # floor meets back wall
    corner = pixel_of(CORNELL_CAMERA, w, h, (-4.9, 0.1, -4.9))        # floor, back, left wall
    centre = pixel_of(CORNELL_CAMERA, w, h, (0.0, 5.0, -5.0))         # back wall centre
    assert _block(ao, centre) >= 0.98
    assert _block(ao, crease) < _block(ao, centre) - 0.01
    assert _block(ao, corner) < _block(ao, centre) - 0.01


@pytest.mark.parametrize("name", ["HemisphereMC", "HorizonBased", "Volumetric", "GTAO",
                                  "VisibilityBitmask"])
def test_physically_based_creases_are_clearly_darker(runner, name, room_gbuffer):
    """The three physically based techniques see a 90-degree crease strongly
    (the reference AO of a point at a crease is 1/2 for r -> infinity)."""
    ao = _run(runner, name, room_gbuffer)
    w, h = SIZE
    corner = pixel_of(CORNELL_CAMERA, w, h, (-4.9, 0.1, -4.9))
    assert _block(ao, corner) < 0.95


# --------------------------------------------------------------------------
# Distant occluders
# --------------------------------------------------------------------------

def _wall_behind_occluder():
    """A wall at distance 30 and a small square 15 units in front of it."""
    cam = Camera(position=(0.0, 0.0, 30.0), target=(0.0, 0.0, 0.0))
    wall = Quad((0.0, 0.0, 0.0), (40.0, 0.0, 0.0), (0.0, 40.0, 0.0))
    board = Quad((0.0, 0.0, 15.0), (3.0, 0.0, 0.0), (0.0, 3.0, 0.0))
    gbuf = render(cam, *SIZE, [wall, board])
    wall_px = gbuf.depth() > 25.0
    return gbuf, wall_px


@pytest.mark.parametrize("name", ["HemisphereMC", "HorizonBased", "Volumetric", "CreaseShading",
                                  "GTAO", "VisibilityBitmask"])
def test_distant_occluder_casts_no_halo(runner, name):
    """An occluder 15 units (7.5 r) in front of a wall leaves the wall open:
    the range checks fade occluders farther than r."""
    gbuf, wall = _wall_behind_occluder()
    ao = _run(runner, name, gbuf)
    _check_range(ao)
    assert np.all(_interior(ao)[_interior(wall)] >= 0.98)


def test_crytek_distant_occluder_uses_default_accessibility(runner):
    """Crytek cannot tell a distant occluder's thickness: hidden samples count
    cDefaultAccessibility (seed Figure 2). With 1 the wall stays open; with 0
    a halo appears around the occluder's silhouette."""
    gbuf, wall = _wall_behind_occluder()
    open_ = _run(runner, "Crytek", gbuf, cDefaultAccessibility=1.0)
    dark = _run(runner, "Crytek", gbuf, cDefaultAccessibility=0.0)
    assert np.all(_interior(open_)[_interior(wall)] >= 0.98)
    assert _interior(dark)[_interior(wall)].min() < 0.9


def test_unsharp_mask_darkens_behind_silhouettes(runner):
    """Depth darkening is a drop shadow behind closer objects (seed 5.1)."""
    gbuf, wall = _wall_behind_occluder()
    ao = _run(runner, "UnsharpMask", gbuf)
    _check_range(ao)
    board = gbuf.hit & ~wall
    near_board = wall & (np.roll(board, 2, 1) | np.roll(board, -2, 1))
    assert near_board.any()
    assert ao[near_board].max() < 0.95
    assert np.all(ao[board] == 1.0)          # the closer object itself is not darkened


# --------------------------------------------------------------------------
# Degenerate and extreme inputs: always finite, always in [0, 1]
# --------------------------------------------------------------------------

def _corrupt(gbuf, kind: str, rng: np.random.Generator):
    nd = gbuf.normal_depth.copy()
    pick = rng.random(nd.shape[:2]) < 0.2
    if kind == "zero_normals":
        nd[..., :3] = 0.0
    elif kind == "flipped_normals":
        nd[..., :3] = -nd[..., :3]
    elif kind == "nan_normals":
        nd[pick, 0] = np.nan
    elif kind == "nan_depth":
        nd[pick, 3] = np.nan
    elif kind == "inf_depth":
        nd[pick, 3] = np.inf
    elif kind == "negative_depth":
        nd[pick, 3] = -nd[pick, 3]
    elif kind == "huge_normals":
        nd[..., :3] *= 1e30
    elif kind == "all_nan":
        nd[...] = np.nan
    gbuf.normal_depth = nd
    return gbuf


CORRUPTIONS = ["zero_normals", "flipped_normals", "nan_normals", "nan_depth", "inf_depth",
               "negative_depth", "huge_normals", "all_nan"]


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("kind", CORRUPTIONS)
def test_corrupt_gbuffer_gives_valid_occlusion(runner, name, kind):
    rng = np.random.default_rng(7)
    gbuf = _corrupt(render(CORNELL_CAMERA, *SIZE, room()), kind, rng)
    ao = _run(runner, name, gbuf)
    _check_range(ao)
    if kind == "all_nan":
        assert np.all(ao == 1.0)


@pytest.mark.parametrize("name", ALL)
def test_zero_normals_on_open_plane_stay_open(runner, name):
    """A zero normal is replaced by the direction to the eye: a facing plane
    stays unoccluded."""
    gbuf = render(CORNELL_CAMERA, *SIZE, facing_plane(distance=20.0))
    gbuf.normal_depth[..., :3] = 0.0
    ao = _run(runner, name, gbuf)
    _check_range(ao)
    assert np.all(_interior(ao) >= 0.98)


@pytest.mark.parametrize("name", SAMPLING)
@pytest.mark.parametrize("radius", [1e-4, 1e-2, 1e2, 1e4, 1e30])
def test_extreme_world_radii(runner, name, radius, room_gbuffer):
    ao = _run(runner, name, room_gbuffer, cSampleLengthWorldSpace=radius)
    _check_range(ao)
    if radius <= 1e-2:
        # far below a pixel: nothing can be resolved, nothing is occluded
        assert np.all(ao[room_gbuffer.hit] >= 0.98)


@pytest.mark.parametrize("name", SAMPLING)
@pytest.mark.parametrize("fraction", [1e-5, 0.5, 10.0])
def test_extreme_screen_space_radii(runner, name, fraction, room_gbuffer):
    """Screen-space radii from far below a pixel to ten screens."""
    ao = _run(runner, name, room_gbuffer, cSampleInScreenspace=1.0,
              cSampleLengthScreenSpace=fraction)
    _check_range(ao)
    if fraction < 1e-3:
        assert np.all(ao[room_gbuffer.hit] >= 0.98)


@pytest.mark.parametrize("name", SAMPLING)
@pytest.mark.parametrize("radius", [0.0, -1.0, float("nan"), float("inf")])
def test_invalid_radius_means_no_occlusion(runner, name, radius, room_gbuffer):
    ao = _run(runner, name, room_gbuffer, cSampleLengthWorldSpace=radius)
    assert np.all(ao == 1.0)


@pytest.mark.parametrize("name", ALL)
def test_near_far_ratio_of_a_million(runner, name):
    """near 1e-3, far 1e3: the room sits at w ~ 0.02; a wall 3e-3 from the eye
    at w ~ 3e-6 still works."""
    cam = Camera(position=(0.0, 5.0, 20.0), target=(0.0, 5.0, 0.0), near=1e-3, far=1e3)
    ao = _run(runner, name, render(cam, *SIZE, room()))
    _check_range(ao)
    close = Camera(position=(0.0, 0.0, 3e-3), target=(0.0, 0.0, 0.0), near=1e-3, far=1e3)
    gbuf = render(close, *SIZE, facing_plane(close, distance=3e-3))
    ao = _run(runner, name, gbuf, **({"cSampleInScreenspace": 1.0} if name in SAMPLING else {}))
    _check_range(ao)
    assert np.all(_interior(ao) >= 0.98)


@pytest.mark.parametrize("name", ALL)
def test_geometry_at_the_far_plane(runner, name):
    """A wall at the far clip distance (w = 1 at the centre, > 1 off axis)."""
    cam = Camera(position=(0.0, 0.0, 400.0), target=(0.0, 0.0, 0.0), near=0.1, far=400.0)
    gbuf = render(cam, *SIZE, facing_plane(cam, distance=400.0))
    assert gbuf.normal_depth[..., 3].max() > 1.0
    ao = _run(runner, name, gbuf)
    _check_range(ao)
    assert np.all(_interior(ao) >= 0.98)


@pytest.mark.parametrize("name", ALL)
def test_grazing_view_of_the_floor(runner, name):
    """The camera just above an endless floor: normals at ~90 degrees to the
    view rays, depth growing to the horizon."""
    cam = Camera(position=(0.0, 0.05, 0.0), target=(0.0, 0.05, -10.0), far=1000.0)
    floor = Quad((0.0, 0.0, -300.0), (300.0, 0.0, 0.0), (0.0, 0.0, 300.0))
    gbuf = render(cam, *SIZE, [floor])
    ao = _run(runner, name, gbuf)
    _check_range(ao)


# --------------------------------------------------------------------------
# Sample counts and per-technique parameters
# --------------------------------------------------------------------------

@pytest.mark.parametrize("name", list(SAMPLE_COUNTS))
@pytest.mark.parametrize("count", [1, 2, 7, 33, 256, 1000])
def test_sample_counts(runner, name, count, room_gbuffer):
    ao = _run(runner, name, room_gbuffer, cSampleCount=float(count))
    _check_range(ao)
    plane = render(CORNELL_CAMERA, *SIZE, facing_plane(distance=20.0))
    ao_plane = _run(runner, name, plane, cSampleCount=float(count))
    if name == "Crytek" and count % 2:
        # an odd count leaves one sample without its antipode: a plane is
        # exactly half occluded only on average
        return
    assert np.all(_interior(ao_plane) >= 0.98)


@pytest.mark.parametrize("name", list(SAMPLE_COUNTS))
def test_unset_sample_count_means_default(runner, name, room_gbuffer):
    """An unset uniform reads 0: it must mean the default (32), not 1 sample."""
    unset = _run(runner, name, room_gbuffer, cSampleCount=0.0)
    default = _run(runner, name, room_gbuffer, cSampleCount=32.0)
    np.testing.assert_array_equal(unset, default)


def test_more_hemisphere_samples_converge(runner, room_gbuffer):
    """HemisphereMC's estimate with 256 samples is close to the 512-direction
    limit of 128: interleaved kernels are consistent estimators."""
    a = _run(runner, "HemisphereMC", room_gbuffer, cSampleCount=128.0)
    b = _run(runner, "HemisphereMC", room_gbuffer, cSampleCount=256.0)
    assert np.abs(a - b).mean() < 0.01


@pytest.mark.parametrize("dirs,steps", [(1, 1), (2, 3), (4, 7), (8, 16), (32, 64), (100, 100)])
def test_horizon_based_direction_and_step_counts(runner, dirs, steps, room_gbuffer):
    ao = _run(runner, "HorizonBased", room_gbuffer, cNumDirections=float(dirs),
              cNumSteps=float(steps))
    _check_range(ao)


@pytest.mark.parametrize("bias", [0.0, 0.2, math.pi / 2, 10.0])
def test_horizon_based_angle_bias(runner, bias, room_gbuffer):
    ao = _run(runner, "HorizonBased", room_gbuffer, cAngleBias=bias)
    _check_range(ao)
    if bias >= math.pi / 2:
        # the horizon must rise above t + pi/2: only where the tangent dips
        # (t < 0) is that possible, and then barely
        assert ao.min() >= 0.99


def test_horizon_based_bias_reduces_occlusion(runner, room_gbuffer):
    low = _run(runner, "HorizonBased", room_gbuffer, cAngleBias=0.0)
    high = _run(runner, "HorizonBased", room_gbuffer, cAngleBias=0.6)
    assert np.all(high >= low - 1e-6)
    assert high.mean() > low.mean()


@pytest.mark.parametrize("count", [32, 256])
@pytest.mark.parametrize("offset", [0.01, 1e-6, 1.0])
def test_crytek_iterative_and_closed_form_agree(runner, count, offset, room_gbuffer):
    """Both evaluate l_i = r s0^(1 - (i+1)/n); in float32 they agree to
    rounding: no sample changes side (a flip would move a pixel by 1/n), the
    continuous parts (distant-occluder blend) move by float32 noise."""
    closed = _run(runner, "Crytek", room_gbuffer, cSampleCount=float(count), cOffsetScale=offset)
    iterative = _run(runner, "Crytek", room_gbuffer, cSampleCount=float(count),
                     cOffsetScale=offset, cIterativeScaling=1.0)
    _check_range(iterative)
    diff = np.abs(closed - iterative)
    assert diff.max() < 0.5 / count
    assert diff.mean() < 1e-5


@pytest.mark.parametrize("highlight,expected", [(0.0, 1.0), (0.5, 0.75), (1.0, 0.5)])
def test_crytek_edge_highlight_sets_plane_level(runner, highlight, expected):
    """A plane has a = 1/2: it maps to 1 - h/2, leaving room above it for convex edges."""
    gbuf = render(CORNELL_CAMERA, *SIZE, facing_plane(distance=20.0))
    ao = _run(runner, "Crytek", gbuf, cEdgeHighlight=highlight)
    np.testing.assert_allclose(_interior(ao), expected, atol=0.02)


def test_crytek_edge_highlight_brightens_convex_edges(runner):
    """Convex edges have more empty space than a plane: with h = 1 they rise above 1/2."""
    cam = Camera(position=(6.0, 6.0, 12.0), target=(0.0, 0.0, 0.0))
    box = [Quad((0.0, 0.0, 2.0), (2.0, 0.0, 0.0), (0.0, 2.0, 0.0)),       # front
           Quad((2.0, 0.0, 0.0), (0.0, 0.0, -2.0), (0.0, 2.0, 0.0)),      # right
           Quad((0.0, 2.0, 0.0), (2.0, 0.0, 0.0), (0.0, 0.0, -2.0))]      # top
    gbuf = render(cam, *SIZE, box)
    ao = _run(runner, "Crytek", gbuf, cEdgeHighlight=1.0, cOffsetScale=0.3)
    _check_range(ao)
    assert ao[gbuf.hit].max() > 0.6


@pytest.mark.parametrize("rings,count", [(1, 8), (2, 24), (3, 48), (7, 224)])
def test_crease_rings(runner, rings, count, room_gbuffer):
    """CREASE_RINGS rings of the stippled diamond: 4 M (M + 1) samples; an
    unset cAverager (0) divides by that count."""
    ao = _run(runner, "CreaseShading", room_gbuffer, defines={"CREASE_RINGS": rings},
              cAverager=0.0)
    _check_range(ao)
    same = _run(runner, "CreaseShading", room_gbuffer, defines={"CREASE_RINGS": rings},
                cAverager=float(count))
    np.testing.assert_allclose(ao, same, atol=1e-6)


@pytest.mark.parametrize("name,params", [
    ("CreaseShading", {"cRange": 0.0}),
    ("CreaseShading", {"cKernelSize": 0.0}),
    ("CreaseShading", {"cMinimumCrease": 1.0}),
    ("CreaseShading", {"cBias": 0.0}),
    ("UnsharpMask", {"cLambda": 0.0}),
    ("UnsharpMask", {"cKernelWidthBias": 0.0}),
])
def test_parameters_that_switch_a_technique_off(runner, name, params, room_gbuffer):
    ao = _run(runner, name, room_gbuffer, **params)
    assert np.all(ao == 1.0)


@pytest.mark.parametrize("name,params", [
    ("CreaseShading", {"cAverager": 1e-3, "cBias": 2.0, "cRange": 10.0, "cKernelSize": 10.0}),
    ("UnsharpMask", {"cLambda": 10.0, "cKernelWidthBias": 10.0}),
    ("Crytek", {"cOffsetScale": 1.0, "cDefaultAccessibility": 0.0, "cEdgeHighlight": 1.0}),
    ("HemisphereMC", {"cSampleLengthExponent": 0.0}),
    ("HemisphereMC", {"cSampleLengthExponent": 5.0}),
])
def test_slider_extremes(runner, name, params, room_gbuffer):
    ao = _run(runner, name, room_gbuffer, **params)
    _check_range(ao)


@pytest.mark.parametrize("name", ["HemisphereMC", "Volumetric"])
def test_interleaving_tile_is_4x4(runner, name, room_gbuffer):
    """Interleaved techniques repeat their kernels with a period of 4 pixels:
    on a plane region every pixel of a 4x4 tile uses a different kernel, and
    the tile repeats exactly (same geometry -> same value)."""
    gbuf = render(CORNELL_CAMERA, 64, 48, facing_plane(distance=20.0))
    # a crease across a uniform plane: put a second wall at a right angle
    cam = CORNELL_CAMERA
    floor = Quad((0.0, 0.0, 0.0), (60.0, 0.0, 0.0), (0.0, 0.0, 60.0))
    wall = Quad((0.0, 0.0, -5.0), (60.0, 0.0, 0.0), (0.0, 60.0, 0.0))
    gbuf = render(cam, 64, 48, [floor, wall])
    ao = _run(runner, name, gbuf)
    # along the crease (one row), the G-buffer is nearly shift-invariant
    # horizontally; the occlusion pattern must show the 4-pixel period
    w, h = gbuf.size
    r, _ = pixel_of(cam, w, h, (0.0, 0.3, -4.7))
    row = ao[r, 8:-8]
    assert row.std() > 0.0
    shifted = np.abs(row[4:] - row[:-4]).mean()
    adjacent = np.abs(row[1:] - row[:-1]).mean()
    assert shifted < adjacent
