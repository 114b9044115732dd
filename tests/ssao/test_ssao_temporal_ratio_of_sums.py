"""SSAO/GTAO/Temporal/EdgeAwareFilter/RatioOfSums and its separable form through
the executor (materials/SSAO/RatioOfSums.compositor): GTAO 1 x 8 R2 whose
slices turn every frame, SSAO/Post/Temporal accumulating the frames weighted by
GTAO's open visibility (.g) on the two-channel texture and writing back (A, W),
the ratio-of-sums filter reading that. On a still camera A must be the ratio of
the frames' sums, sum(w a) / sum(w), and W the frames' mean weight."""
from __future__ import annotations

import numpy as np
import pytest

from compositor.errors import GraphError
from ssao_run import render

SIZE = (160, 120)
CHAIN = "SSAO/GTAO/Temporal/EdgeAwareFilter/RatioOfSums"
SEPARABLE = "SSAO/GTAO/Temporal/EdgeAwareFilter/Separable/RatioOfSums"
#: the technique's (ratio, open weight) before the temporal pass writes over it
TECHNIQUE = "SSAO/GBuffer,SSAO/GTAO/OpenWeight/Temporal,SSAO/Post/EdgeAwareFilter/Temporal/RatioOfSums"
OPEN = "SSAO/GTAO/OpenWeight/Temporal:occlusionOpen"
ACCUM = "SSAO/Post/Temporal/RatioOfSums:accum"
RADIUS = {"cSampleInScreenspace": 0.0, "cSampleLengthWorldSpace": 1.0}
#: the ratio in the PF_FLOAT16_GR texture (as tests/ssao/test_ssao_ratio_of_sums_chain.py)
MAX_ROUNDING = 1e-3


def _frames(res, chain: str, n: int, scene, keep: tuple[str, ...] = (), **params):
    with res.compile(chain, SIZE, timing="off", keep=list(keep)) as g:
        for k, v in {**RADIUS, **params}.items():
            g.set_param(k, v)
        out = []
        for _ in range(n):
            f = g.render(scene)
            out.append((f.image[..., 0].copy(), [f.texture(t).copy() for t in keep]))
        return out


@pytest.mark.parametrize("chain", [CHAIN, SEPARABLE])
def test_the_chains_resolve_to_the_temporal_pass_on_the_two_channel_texture(res, chain):
    live = [p.name for p in res.plan(chain, SIZE).live_passes]
    assert any(n.startswith(ACCUM + "#") for n in live), live
    # the temporal pass writes (A, W) back into the technique's texture
    assert any(n.startswith("SSAO/Post/Temporal/RatioOfSums:occlusionOpen#") for n in live), live
    # and GTAO's copy of its ratio for one-channel filters is left out
    assert not any(n.startswith("SSAO/GTAO/OpenWeight/Temporal:occlusion#") for n in live), live


def test_still_camera_accumulates_the_ratio_of_the_frames_sums(res, cornell):
    n = 5
    singles = _frames(res, TECHNIQUE, n, cornell, keep=(OPEN,))
    acc_frames = _frames(res, CHAIN, n, cornell, keep=(ACCUM,))
    a = np.array([s[1][0][..., 0] for s in singles], dtype=np.float64)
    w = np.array([s[1][0][..., 1] for s in singles], dtype=np.float64)
    geo = acc_frames[0][1][0][..., 2] > 0.0
    # the technique's logic advances its noise: the frames differ
    assert np.mean(np.abs(a[1] - a[0])[geo]) > 1e-3
    for k in range(n):
        acc = acc_frames[k][1][0]
        ratio = np.sum(w[:k + 1] * a[:k + 1], axis=0) / np.sum(w[:k + 1], axis=0)
        assert np.max(np.abs(acc[..., 0] - ratio)[geo]) < 2e-5, k
        assert np.max(np.abs(acc[..., 3] - np.mean(w[:k + 1], axis=0))[geo]
                      / np.mean(w[:k + 1], axis=0)[geo]) < 2e-5, k
        assert np.all(acc[..., 1][geo] == k + 1)
    # the ratio of sums is not the mean of the ratios the plain pass forms
    mean = np.mean(a, axis=0)
    assert np.mean(np.abs(ratio - mean)[geo]) > 1e-3


def test_without_the_weighting_it_is_the_mean_of_the_frames(res, cornell):
    n = 4
    singles = _frames(res, TECHNIQUE, n, cornell, keep=(OPEN,))
    acc = _frames(res, CHAIN, n, cornell, keep=(ACCUM,), cRatioOfSums=0.0)[-1][1][0]
    a = np.array([s[1][0][..., 0] for s in singles], dtype=np.float64)
    geo = acc[..., 2] > 0.0
    assert np.max(np.abs(acc[..., 0] - np.mean(a, axis=0))[geo]) < 2e-5


def test_the_filter_reads_the_accumulated_ratio_and_weight(res, cornell):
    # frame 0 of the temporal chain hands the filter its technique's (a, w):
    # the single-frame ratio-of-sums chain at the same settings, but for the
    # ratio's round trip through the half-float texture
    first = _frames(res, CHAIN, 1, cornell)[0][0]
    single, _ = render(res, "SSAO/GTAO/EdgeAwareFilter/RatioOfSums", SIZE, cornell,
                       params={**RADIUS, "cSliceCount": 1.0, "cSequence": 1.0})
    assert np.abs(first - single[..., 0]).max() <= MAX_ROUNDING
    # later frames: the filter of the accumulation (not the first frame's)
    later = _frames(res, CHAIN, 4, cornell)
    geo = first < 0.999
    assert np.mean(np.abs(later[3][0] - later[0][0])[geo]) > 1e-3


def test_one_channel_filters_after_it_read_the_accumulation(res, cornell):
    chain = ("SSAO/GBuffer,SSAO/GTAO/OpenWeight/Temporal,SSAO/Post/Temporal/RatioOfSums,"
             "SSAO/Post/NoFilter")
    frames = _frames(res, chain, 4, cornell, keep=(ACCUM,))
    for img, (acc,) in frames:
        geo = acc[..., 2] > 0.0
        assert np.max(np.abs(img - acc[..., 0])[geo]) < 1e-6
    # the copy into the chain's occlusion is left out where no filter reads it
    live = [p.name for p in res.plan(CHAIN, SIZE).live_passes]
    assert not any(n.startswith("SSAO/Post/Temporal/RatioOfSums:occlusion#") for n in live)
    live = [p.name for p in res.plan(chain, SIZE).live_passes]
    assert any(n.startswith("SSAO/Post/Temporal/RatioOfSums:occlusion#") for n in live), live


def test_a_cut_restarts_the_history_and_the_technique_keeps_turning(res, cornell):
    # a cut the application declares (a teleport), on a still camera, so that
    # every pixel of geometry has a history to drop
    with res.compile(CHAIN, SIZE, timing="off", keep=[ACCUM]) as g:
        for k, v in RADIUS.items():
            g.set_param(k, v)
        for _ in range(3):
            before = g.render(cornell).texture(ACCUM).copy()
        run = g.executor.before_pass.__self__
        temporal = run.listeners["SSAO/Post/Temporal/RatioOfSums"][1]
        technique = run.listeners["SSAO/GTAO/OpenWeight/Temporal"][1]
        temporal.cut()
        acc = g.render(cornell).texture(ACCUM)
        assert temporal.resets == [0, 3]
        # the technique's frame index goes on: its slices keep turning
        assert technique.frame_index == 3
    geo = acc[..., 2] > 0.0
    assert geo.sum() > 0.3 * geo.size
    assert np.all(before[..., 1][geo] == 3.0) and np.all(acc[..., 1][geo] == 1.0)


def test_the_temporal_pass_needs_its_technique(res):
    chain = ("SSAO/GBuffer,SSAO/GTAO/OpenWeight,SSAO/Post/Temporal/RatioOfSums,"
             "SSAO/Post/EdgeAwareFilter/RatioOfSums")
    with pytest.raises(GraphError,
                       match=r"RatioOfSums\.compositor:\d+:\d+.*SSAO/GTAO/OpenWeight/Temporal"):
        res.plan(chain, SIZE)


def test_the_single_frame_chain_keeps_still(res, cornell):
    # SSAO/GTAO/OpenWeight's material is a variable the temporal variant
    # sets: the single-frame chain keeps SSAO/GTAO's (cTemporalNoise 0, no
    # logic), the same picture frame after frame (its goldens and
    # test_ssao_ratio_of_sums_chain.py hold the picture itself)
    frames = _frames(res, "SSAO/GTAO/EdgeAwareFilter/RatioOfSums", 3, cornell)
    assert all(np.array_equal(f[0], frames[0][0]) for f in frames[1:])


@pytest.mark.parametrize("chain", [CHAIN, SEPARABLE])
def test_extremes_stay_finite_and_in_range(res, cornell, chain):
    for r in (1e-4, 1.0, 1e4):
        for steps in (1.0, 32.0):
            for img, _ in _frames(res, chain, 3, cornell, cSampleLengthWorldSpace=r,
                                  cStepsPerSide=steps):
                assert np.all(np.isfinite(img)) and img.min() >= 0.0 and img.max() <= 1.0, (r,
                                                                                         steps)
