"""Half-resolution GTAO and visibility bitmask (materials/SSAO/HalfResSlices.compositor):
the technique on a quarter of the pixels, HalfResFiltered/<T> with the edge-aware
filter at half resolution, both upsampled depth-aware."""
from __future__ import annotations

import numpy as np
import pytest

from ssao_run import GBUFFER, render

TECHNIQUES = ["GTAO", "VisibilityBitmask"]
SIZE = (160, 120)


@pytest.mark.parametrize("technique", TECHNIQUES)
def test_the_passes_run_at_half_resolution(res, technique):
    plan = res.plan(f"SSAO/GBuffer,SSAO/HalfRes/{technique},SSAO/Post/NoFilter", (161, 120))
    half = plan.texture(f"SSAO/HalfRes/{technique}:occlusionHalf")
    assert (half.width, half.height) in {(80, 60), (81, 60)}
    plan = res.plan(f"SSAO/GBuffer,SSAO/HalfResFiltered/{technique},SSAO/Post/NoFilter", SIZE)
    for name in ("occlusionHalf", "filteredHalf"):
        tex = plan.texture(f"SSAO/HalfResFiltered/{technique}:{name}")
        assert (tex.width, tex.height) == (80, 60), name


@pytest.mark.parametrize("technique", TECHNIQUES)
def test_half_resolution_stays_close_to_full_resolution(res, cornell, technique):
    full, (mrt,) = render(res, f"SSAO/{technique}/EdgeAwareFilter", SIZE, cornell,
                          textures=[(GBUFFER, 2)])
    geo = mrt[..., 0] > 0
    full = full[..., 0]
    for variant, post in (("HalfRes", "EdgeAwareFilter"), ("HalfResFiltered", "NoFilter")):
        half, _ = render(res, f"SSAO/GBuffer,SSAO/{variant}/{technique},SSAO/Post/{post}",
                         SIZE, cornell)
        half = half[..., 0]
        assert np.all(np.isfinite(half)) and half.min() >= 0.0 and half.max() <= 1.0
        assert np.all(half[~geo] == 1.0), variant          # the upsample keeps background open
        diff = np.abs(half[geo] - full[geo])
        # as the seed techniques' half-resolution forms (test_ssao_halfres.py);
        # measured 0.031 for HalfResFiltered at 160x120
        assert float(diff.mean()) < 0.05, (variant, float(diff.mean()))
        # not "no occlusion": the half-resolution picture finds the creases
        dark = full < 0.7
        assert dark.sum() > 100 and float(half[dark].mean()) < 0.8, variant
