"""Golden images of every SSAO technique on the Cornell box, through the real
executor: without a filter and with the cross bilateral filter, 200x150,
float32 accessibility (the output's red channel; the filters write
(A, A, A, 1), which test_ssao_properties checks).

Tolerances. llvmpipe is deterministic here: on this machine the images
match exactly. Another Mesa (or LLVM) may round differently (contracted
multiply-adds, another rsqrt), which moves a sample that sits on a surface
to the other side of its test: one flipped sample changes a raw pixel by
1/32 (HemisphereMC, Volumetric by a chord's share), 1/24 (CreaseShading),
2/32 (Crytek, through min(2a, 1)) or one horizon increment (HorizonBased).
So the raw images allow a few flips in a pixel (max 0.13), about one at
the 99.5th percentile (0.04) and a mean of 2e-3; UnsharpMask is continuous
(no sample tests) but is held to the same. The bilateral filter averages
13 x 13 weighted pixels, so a flip is diluted: max 0.03, 99.5th percentile
0.01, mean 1e-3. A change of the estimator itself moves whole regions and
fails all three.
"""
from __future__ import annotations

import numpy as np
import pytest

from ssao_run import TECHNIQUES, chain_of

SIZE = (200, 150)

TOLERANCES = {
    "NoFilter": dict(max_error=0.13, percentile=99.5, percentile_error=0.04, mean_error=2e-3),
    "CrossBilateralFilter": dict(max_error=0.03, percentile=99.5, percentile_error=0.01,
                                 mean_error=1e-3),
}
# 7 x 7 weighted pixels dilute a flip less than 13 x 13, still far below 0.03
TOLERANCES["CrossBilateralFilter7"] = TOLERANCES["CrossBilateralFilter"]


@pytest.mark.parametrize("filter", ["NoFilter", "CrossBilateralFilter", "CrossBilateralFilter7"])
@pytest.mark.parametrize("technique", TECHNIQUES)
def test_cornell_golden(compositor_render, golden_image, technique, filter):
    img = compositor_render(chain_of(technique, filter), SIZE, sample="cornell")
    assert img.shape == (SIZE[1], SIZE[0], 4)
    ao = np.ascontiguousarray(img[..., 0])
    assert np.all(np.isfinite(ao)) and ao.min() >= 0.0 and ao.max() <= 1.0
    golden_image.check(ao, **TOLERANCES[filter])


@pytest.mark.parametrize("form", ["CrossBilateralFilterCS", "CrossBilateralFilterBlockCS"])
@pytest.mark.parametrize("technique", TECHNIQUES)
def test_cornell_golden_of_the_compute_filters(compositor_render, golden_image, technique, form):
    """The cross-bilateral filter's compute forms make its picture: they are
    held to its golden images (test_ssao_filter_compute.py holds them to the
    fragment form itself)."""
    img = compositor_render(chain_of(technique, form), SIZE, sample="cornell")
    ao = np.ascontiguousarray(img[..., 0])
    golden_image.check(ao, basename=f"test_cornell_golden_{technique}_CrossBilateralFilter_",
                       **TOLERANCES["CrossBilateralFilter"])
