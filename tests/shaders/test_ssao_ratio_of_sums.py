"""GTAO's open-slice weight (its output's .g) and the edge-aware filters'
cRatioOfSums, which weights each tap by it (shaders/SSAO/GTAOFP.glsl,
EdgeAwareFilterFP.glsl, SSAOEdgeAware.glsl; compiled in with
SSAO_RATIO_OF_SUMS=1, the programs of materials/SSAO/RatioOfSums.material).

GTAO writes per pixel A = sum vis_k / sum open_k over its slices and
w = sum open_k; a filter that weights each tap by w forms
sum w A / sum w = sum vis / sum open over the window, the ratio of the
filtered sums. Held here: w is 1 on a plane facing the camera and varies
with the slice direction on a slanted one (one slice a pixel, far less
with two: the weight's second harmonic in the slice angle cancels over two
slices a quarter turn apart); the filter compiled with the option, on a
one-channel occlusion, is the sample's filter but for the compiler's rounding
(two float ulps); on a window no edge cuts it is
the box-weighted ratio of sums; broken weights count 0.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from compositor.scene.camera import Camera
from ssao_harness import camera_uniforms, depth_texture, normal_texture
from ssao_scenes import CORNELL_CAMERA, Quad, facing_plane, render, room
from ssao_techniques import TECHNIQUES, material_params, run_filter

#: the programs of RatioOfSums.material
ROS = {"SSAO_RATIO_OF_SUMS": 1}
#: two float ulps near 1: where the option is off, the program compiled with
#: it and the sample's (without it) differ by the compiler's rounding only
MAX_ROUNDING = 2.5e-7


def ros_filter(runner, occlusion, gbuf, **overrides) -> np.ndarray:
    """SSAO/Post/EdgeAwareFilter/RatioOfSums: the sample filter's parameters
    (a test below holds the materials equal) in the program with the option."""
    return run_filter(runner, "EdgeAwareFilter", occlusion, gbuf, defines=ROS, **overrides)

#: the radius edge off its plateau nowhere on these planes (r = 20: a 5x5
#: window spans a few hundredths of r), the gradient fit off: the filter is
#: the edge-weighted box, so the ratio of sums has a closed form
PLAIN = dict(cSampleLengthWorldSpace=20.0, cGradientCorrection=0.0)


def gtao_rgba(runner, gbuf, **overrides) -> np.ndarray:
    """GTAO's whole output (H, W, 4): what a two-channel occlusion keeps of it
    is .r and .g."""
    tech = TECHNIQUES["GTAO"]
    cam = camera_uniforms(gbuf.camera, *gbuf.size)
    return runner.run(tech.fragment, gbuf.size,
                      {"sNormalDepth": normal_texture(gbuf.normal_depth),
                       "sDepth": depth_texture(gbuf.view_depth())},
                      {**cam, **tech.params, **overrides})


def slanted_wall(width: int = 64, height: int = 48):
    cam = Camera(position=(0.0, 0.0, 10.0), target=(0.0, 0.0, 0.0))
    a = math.radians(60.0)
    wall = Quad((0.0, 0.0, 0.0), (30.0 * math.cos(a), 0.0, -30.0 * math.sin(a)),
                (0.0, 30.0, 0.0))
    return render(cam, width, height, [wall])


def inner(gbuf, margin: int = 3) -> np.ndarray:
    """Geometry pixels whose 5x5 window is all geometry and on screen."""
    ok = gbuf.hit.copy()
    for dy in range(-2, 3):
        for dx in range(-2, 3):
            ok &= np.roll(np.roll(gbuf.hit, dy, 0), dx, 1)
    ok[:margin] = ok[-margin:] = False
    ok[:, :margin] = ok[:, -margin:] = False
    return ok


def test_gtao_writes_one_as_open_weight_on_a_plane_facing_the_camera(runner):
    gbuf = render(Camera(), 48, 36, facing_plane())
    out = gtao_rgba(runner, gbuf, cSliceCount=1.0)
    hit = gbuf.hit
    assert hit.all()
    assert np.abs(out[..., 0][hit] - 1.0).max() < 1e-6
    # where the normal is the view vector every slice's |n_s| (cos n + n sin n)
    # is 1: near the image centre (2 px off it the two lie 0.05 rad apart,
    # which moves the weight by under 2e-3); off axis it varies with the slice
    centre = out[16:21, 22:27, 1]
    assert np.abs(centre - 1.0).max() < 3e-3, centre
    assert np.abs(out[..., 1][hit] - 1.0).max() > 0.05


def test_the_open_weight_follows_the_slice_direction_on_a_slanted_wall(runner):
    gbuf = slanted_wall()
    px = inner(gbuf)
    one = gtao_rgba(runner, gbuf, cSliceCount=1.0)[..., 1][px]
    two = gtao_rgba(runner, gbuf, cSliceCount=2.0)[..., 1][px]
    # one slice a pixel: the slice across the slope sees the tilted normal
    # whole, the one along it a shortened one
    assert np.all(np.isfinite(one)) and one.min() > 0.0 and one.max() <= math.pi / 2 + 1e-4
    assert one.max() - one.min() > 0.2, (one.min(), one.max())
    # two slices a quarter turn apart (w sums them): the variation with the
    # angle cancels to first order, and the ratio of sums is nearly the mean
    # of ratios
    assert two.std() / two.mean() < 0.2 * one.std() / one.mean(), (two.std(), one.std())


def test_a_one_channel_occlusion_filters_as_the_samples_filter(runner):
    cam = CORNELL_CAMERA
    gbuf = render(cam, 80, 60, room())
    occ = gtao_rgba(runner, gbuf, cSliceCount=1.0)[..., 0]
    off = run_filter(runner, "EdgeAwareFilter", occ, gbuf)        # the sample's program
    on = ros_filter(runner, occ, gbuf, cRatioOfSums=1.0)
    # no weighting: one program gives the same bits with the option on or off
    assert np.array_equal(on, ros_filter(runner, occ, gbuf, cRatioOfSums=0.0))
    # and a second channel of zeros (no weight at the centre) the same
    zeros = np.stack([occ, np.zeros_like(occ)], axis=-1)
    assert np.array_equal(ros_filter(runner, zeros, gbuf, cRatioOfSums=1.0), on)
    # the sample's program, compiled without the option, rounds a few pixels
    # otherwise (measured: 8 of 4800 by one float ulp, 1.2e-7)
    assert np.abs(on - off).max() <= MAX_ROUNDING


def test_the_filter_forms_the_ratio_of_the_windows_sums(runner):
    gbuf = render(Camera(), 48, 36, facing_plane())
    rng = np.random.default_rng(13)
    ratio = rng.uniform(0.2, 1.0, gbuf.hit.shape).astype(np.float32)
    weight = rng.uniform(0.1, 1.5, gbuf.hit.shape).astype(np.float32)
    occ = np.stack([ratio, weight], axis=-1)
    out = ros_filter(runner, occ, gbuf, cRatioOfSums=1.0, **PLAIN)
    box = np.array([0.5, 1.0, 1.0, 1.0, 0.5])
    box = np.outer(box, box)
    num = np.zeros_like(ratio, dtype=np.float64)
    den = np.zeros_like(num)
    for dy in range(-2, 3):
        for dx in range(-2, 3):
            b = box[dy + 2, dx + 2]
            # the tap at (row + dy, col + dx); image rows grow downwards
            w = np.roll(np.roll(weight, -dy, 0), -dx, 1)
            a = np.roll(np.roll(ratio, -dy, 0), -dx, 1)
            num += b * w * a
            den += b * w
    px = inner(gbuf)
    assert np.abs(out[px] - (num / den)[px]).max() < 2e-6
    # the mean of the ratios is another picture: the option does something
    mean = ros_filter(runner, occ, gbuf, cRatioOfSums=0.0, **PLAIN)
    assert np.abs(mean[px] - out[px]).mean() > 0.01


def test_a_constant_weight_changes_nothing_with_the_gradient_fit(runner):
    gbuf = slanted_wall()
    occ = gtao_rgba(runner, gbuf, cSliceCount=1.0)[..., 0]
    const = np.stack([occ, np.full_like(occ, 0.7)], axis=-1)
    on = ros_filter(runner, const, gbuf, cRatioOfSums=1.0)
    off = ros_filter(runner, occ, gbuf, cRatioOfSums=0.0)
    assert np.abs(on - off).max() < 1e-5


def test_broken_weights_count_nothing(runner):
    gbuf = render(Camera(), 48, 36, facing_plane())
    rng = np.random.default_rng(7)
    ratio = rng.uniform(0.2, 1.0, gbuf.hit.shape).astype(np.float32)
    weight = rng.uniform(0.1, 1.5, gbuf.hit.shape).astype(np.float32)
    r, c = 18, 24
    for bad in (np.nan, np.inf, -1.0, 0.0):
        w = weight.copy()
        w[r, c + 1] = bad
        a = ratio.copy()
        out1 = ros_filter(runner, np.stack([a, w], -1), gbuf, cRatioOfSums=1.0,
                          **PLAIN)
        a[r, c + 1] = 1.0 - a[r, c + 1]          # the tap's own value no longer matters
        out2 = ros_filter(runner, np.stack([a, w], -1), gbuf, cRatioOfSums=1.0,
                          **PLAIN)
        assert np.all(np.isfinite(out1)), bad
        assert out1[r, c] == out2[r, c], bad
    # a broken weight at the centre: that pixel is filtered without weights
    w = weight.copy()
    w[r, c] = np.nan
    occ = np.stack([ratio, w], -1)
    on = ros_filter(runner, occ, gbuf, cRatioOfSums=1.0, **PLAIN)
    off = ros_filter(runner, occ, gbuf, cRatioOfSums=0.0, **PLAIN)
    assert on[r, c] == off[r, c]
    assert on[r, c + 3] != off[r, c + 3]


# --------------------------------------------------------------------------
# The separable form: the horizontal pass hands the rows' open weight on
# --------------------------------------------------------------------------

SEPARABLE = ("SSAO/Post/EdgeAwareFilterSeparable/X", "SSAO/Post/EdgeAwareFilterSeparable/Y")
SEPARABLE_ROS = ("SSAO/Post/EdgeAwareFilterSeparable/RatioOfSums/X",
                 "SSAO/Post/EdgeAwareFilterSeparable/RatioOfSums/Y")


def run_separable(runner, occlusion: np.ndarray, gbuf, rows_channels: int, ros: bool,
                  **overrides) -> np.ndarray:
    """The two passes as a compositor runs them, the rows in a texture of
    ``rows_channels`` channels (1: SSAO/Post/EdgeAwareFilter/Separable's, 2:
    its RatioOfSums form's), ``ros``: the RatioOfSums materials and program;
    the vertical pass's whole output (H, W, 4)."""
    from ssao_harness import Texture
    from ssao_techniques import material_vector

    cam = camera_uniforms(gbuf.camera, *gbuf.size)
    tex = {"sNormalDepth": normal_texture(gbuf.normal_depth),
           "sDepth": depth_texture(gbuf.view_depth())}
    data = np.asarray(occlusion, dtype=np.float32)
    for material in SEPARABLE_ROS if ros else SEPARABLE:
        params = {**material_params(material), **overrides,
                  "cDirection": material_vector(material, "cDirection")}
        out = runner.run("EdgeAwareFilterSeparableFP.glsl", gbuf.size,
                         {"sOcclusion": Texture(np.ascontiguousarray(data), address="clamp"),
                          **tex}, {**cam, **params}, ROS if ros else None)
        data = out[..., 0] if rows_channels == 1 else out[..., :2]
    return out


def test_the_separable_form_on_one_channel_is_the_samples_filter(runner):
    gbuf = render(CORNELL_CAMERA, 80, 60, room())
    occ = gtao_rgba(runner, gbuf, cSliceCount=1.0)[..., 0]
    on = run_separable(runner, occ, gbuf, 1, True)
    off = run_separable(runner, occ, gbuf, 1, False)
    assert np.abs(on - off).max() <= MAX_ROUNDING
    # the vertical pass writes the filters' (A, A, A, 1)
    assert np.array_equal(on[..., 1], on[..., 0]) and np.all(on[..., 3] == 1.0)


def test_the_separable_form_forms_the_ratio_of_the_windows_sums(runner):
    gbuf = render(Camera(), 48, 36, facing_plane())
    rng = np.random.default_rng(13)
    ratio = rng.uniform(0.2, 1.0, gbuf.hit.shape).astype(np.float32)
    weight = rng.uniform(0.1, 1.5, gbuf.hit.shape).astype(np.float32)
    out = run_separable(runner, np.stack([ratio, weight], -1), gbuf, 2, True, **PLAIN)
    box = np.array([0.5, 1.0, 1.0, 1.0, 0.5])
    num = np.zeros(ratio.shape)
    den = np.zeros(ratio.shape)
    for dy in range(-2, 3):
        for dx in range(-2, 3):
            b = box[dy + 2] * box[dx + 2]
            w = np.roll(np.roll(weight, -dy, 0), -dx, 1)
            num += b * w * np.roll(np.roll(ratio, -dy, 0), -dx, 1)
            den += b * w
    px = inner(gbuf)
    # with no edge the separable weights are the 2D box's: the same ratio
    assert np.abs(out[..., 0][px] - (num / den)[px]).max() < 2e-6
    assert np.array_equal(out[..., 1], out[..., 0])
    # a one-channel rows texture loses the rows' weights: another picture
    lost = run_separable(runner, np.stack([ratio, weight], -1), gbuf, 1, True, **PLAIN)
    assert np.abs(lost[..., 0][px] - out[..., 0][px]).mean() > 1e-3


@pytest.mark.parametrize("ros, base", [
    ("SSAO/Post/EdgeAwareFilter/RatioOfSums", "SSAO/Post/EdgeAwareFilter"),
    ("SSAO/Post/EdgeAwareFilterSeparable/RatioOfSums/X", "SSAO/Post/EdgeAwareFilterSeparable/X"),
    ("SSAO/Post/EdgeAwareFilterSeparable/RatioOfSums/Y", "SSAO/Post/EdgeAwareFilterSeparable/Y")])
def test_the_ratio_of_sums_materials_keep_the_filters_parameters(ros, base):
    """Their passes name other programs, so they inherit none of the sample
    filters' values: they repeat them, and must repeat them all."""
    mine = material_params(ros)
    assert mine.pop("cRatioOfSums") == 1.0
    mine.pop("cOpenOutput", None)
    assert mine == material_params(base)
