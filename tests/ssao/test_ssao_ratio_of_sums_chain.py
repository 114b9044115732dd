"""SSAO/GTAO/EdgeAwareFilter/RatioOfSums through the executor
(materials/SSAO/RatioOfSums.compositor): GTAO's ratio and open-slice weight
in a two-channel texture, the edge-aware filter weighting its taps by the
weight. Without the weighting it is SSAO/GTAO/EdgeAwareFilter's picture but
for the ratio's half precision (PF_FLOAT16_GR: within 1e-3), any other
filter gets GTAO's ratio through the chain's occlusion, the copy for them is
left out where no filter reads it, and with one slice
a pixel the weighting brings the picture nearer converged GTAO (measured at
400x300 on the Cornell box, r = 1: RMSE against unfiltered GTAO 16x32 0.0162
weighted, 0.0209 without; at the default 2 slices 0.0115 and 0.0116. At
160x120, where the 5x5 window spans more of r and its edges cut more of it,
one slice gains less: 0.0359 against 0.0362)."""
from __future__ import annotations

import numpy as np
import pytest

from compositor.errors import GraphError
from ssao_run import render

SIZE = (160, 120)
CHAIN = "SSAO/GTAO/EdgeAwareFilter/RatioOfSums"
RADIUS = {"cSampleInScreenspace": 0.0, "cSampleLengthWorldSpace": 1.0}
#: GTAO's ratio in the variant's PF_FLOAT16_GR texture: one half-float ulp
#: at 1 is 4.9e-4 (llvmpipe's conversion may truncate), which the gradient
#: fit's extrapolation can enlarge (measured: at most 4.8e-4, mean 5e-5)
MAX_ROUNDING = 1e-3


def test_without_the_weighting_it_is_the_edge_aware_picture(res, cornell):
    ros, _ = render(res, CHAIN, SIZE, cornell, params={"cRatioOfSums": 0.0})
    plain, _ = render(res, "SSAO/GTAO/EdgeAwareFilter", SIZE, cornell)
    # the ratio in half precision, and another program (the option compiled
    # in; alone it moved 50 of 19200 pixels by at most 1.8e-7)
    diff = np.abs(ros[..., 0] - plain[..., 0])
    assert diff.max() <= MAX_ROUNDING and float(diff.mean()) < 1e-4, (diff.max(), diff.mean())


def test_other_filters_read_the_ratio(res, cornell):
    chain = "SSAO/GBuffer,SSAO/GTAO/OpenWeight,SSAO/Post/BoxFilter"
    box, _ = render(res, chain, SIZE, cornell)
    plain, _ = render(res, "SSAO/GTAO/BoxFilter", SIZE, cornell)
    # the same program on the ratio rounded to half precision and back
    assert np.abs(box[..., 0] - plain[..., 0]).max() <= MAX_ROUNDING
    assert not np.array_equal(box[..., 0], np.ones_like(box[..., 0]))


def test_the_copy_for_other_filters_is_left_out_where_none_reads_it(res):
    live = [p.name for p in res.plan(CHAIN, SIZE).live_passes]
    assert not any(n.startswith("SSAO/GTAO/OpenWeight:occlusion#") for n in live), live
    assert any(n.startswith("SSAO/GTAO/OpenWeight:occlusionOpen#") for n in live), live
    box = "SSAO/GBuffer,SSAO/GTAO/OpenWeight,SSAO/Post/BoxFilter"
    live = [p.name for p in res.plan(box, SIZE).live_passes]
    assert any(n.startswith("SSAO/GTAO/OpenWeight:occlusion#") for n in live), live


def test_the_filter_needs_the_technique_that_writes_its_weight(res):
    with pytest.raises(GraphError, match=r"RatioOfSums\.compositor:\d+:\d+.*SSAO/GTAO/OpenWeight"):
        res.plan("SSAO/GBuffer,SSAO/HemisphereMC,SSAO/Post/EdgeAwareFilter/RatioOfSums", SIZE)


def test_with_one_slice_the_weighting_nears_converged_gtao(res, cornell):
    size = (400, 300)
    conv, _ = render(res, "SSAO/GTAO/NoFilter", size, cornell,
                     params={**RADIUS, "cSliceCount": 16.0, "cStepsPerSide": 32.0})
    conv = conv[..., 0]

    def rmse(slices: float, weighted: float) -> float:
        img, _ = render(res, CHAIN, size, cornell,
                        params={**RADIUS, "cSliceCount": slices, "cRatioOfSums": weighted})
        return float(np.sqrt(np.mean((img[..., 0] - conv) ** 2)))

    one_ros, one_mean = rmse(1.0, 1.0), rmse(1.0, 0.0)
    assert one_ros < 0.85 * one_mean, (one_ros, one_mean)
    two_ros, two_mean = rmse(2.0, 1.0), rmse(2.0, 0.0)
    assert abs(two_ros - two_mean) < 0.1 * two_mean, (two_ros, two_mean)


SEPARABLE = "SSAO/GTAO/EdgeAwareFilter/Separable/RatioOfSums"


def test_the_separable_form_without_the_weighting_is_the_separable_picture(res, cornell):
    ros, _ = render(res, SEPARABLE, SIZE, cornell, params={"cRatioOfSums": 0.0})
    plain, _ = render(res, "SSAO/GBuffer,SSAO/GTAO,SSAO/Post/EdgeAwareFilter/Separable", SIZE,
                      cornell)
    assert np.abs(ros[..., 0] - plain[..., 0]).max() <= MAX_ROUNDING


def test_the_separable_form_with_one_slice_nears_converged_gtao(res, cornell):
    size = (400, 300)
    conv, _ = render(res, "SSAO/GTAO/NoFilter", size, cornell,
                     params={**RADIUS, "cSliceCount": 16.0, "cStepsPerSide": 32.0})

    def rmse(weighted: float) -> float:
        img, _ = render(res, SEPARABLE, size, cornell,
                        params={**RADIUS, "cSliceCount": 1.0, "cRatioOfSums": weighted})
        return float(np.sqrt(np.mean((img[..., 0] - conv[..., 0]) ** 2)))

    ros, mean = rmse(1.0), rmse(0.0)
    assert ros < 0.85 * mean, (ros, mean)


@pytest.mark.parametrize("chain", [CHAIN, SEPARABLE])
def test_extremes_stay_finite_and_in_range(res, cornell, chain):
    """The stability sweep runs the sample's technique x filter cells, which
    these chains are not: their own extremes here (radius, counts, the fit)."""
    for r in (1e-4, 1e-2, 1.0, 1e2, 1e4):
        for slices, steps in ((1.0, 1.0), (1.0, 32.0), (16.0, 32.0)):
            img, _ = render(res, chain, (64, 48), cornell,
                            params={"cSampleInScreenspace": 0.0, "cSampleLengthWorldSpace": r,
                                    "cSliceCount": slices, "cStepsPerSide": steps,
                                    "cGradientCorrection": 0.0 if slices == 1.0 else 1.0})
            a = img[..., 0]
            assert np.all(np.isfinite(a)) and a.min() >= 0.0 and a.max() <= 1.0, (r, slices)
