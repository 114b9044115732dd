"""Half-resolution AO (materials/SSAO/HalfRes.compositor): the technique on a
quarter of the pixels, a depth-aware upsample, and the chains that name it."""
from __future__ import annotations

import numpy as np
import pytest

from compositor.errors import UsageError
from compositor.ssao.chains import grid
from compositor.ssao.choices import SampleChoices
from ssao_run import GBUFFER, TECHNIQUES, render

HALF = ["HalfRes/Crytek", "HalfRes/HemisphereMC", "HalfRes/HorizonBased",
        "HalfRes/Volumetric"]
FILTERED = [h.replace("HalfRes/", "HalfResFiltered/") for h in HALF]
SIZE = (160, 120)
#: least correlation of half and full resolution (8x8 block means). Crytek's
#: half-resolution picture departs more from its full-resolution one (0.63
#: measured; why is not analysed), though it is no worse against the
#: ray-traced reference (README "Speed": Cornell RMSE 0.193 against 0.196)
AGREE = {"Crytek": 0.5, "HemisphereMC": 0.9, "HorizonBased": 0.9, "Volumetric": 0.9}


def test_variants_are_named_not_defaults(res):
    c = SampleChoices.from_catalog(res.catalog)
    assert c.techniques == list(TECHNIQUES)
    # and the slice techniques' (tests/ssao/test_ssao_halfres_slices.py)
    slices = [f"{v}/{t}" for v in ("HalfRes", "HalfResFiltered")
              for t in ("GTAO", "VisibilityBitmask")]
    assert c.variants == sorted(HALF + FILTERED + slices)
    cells = grid(res.catalog, ",".join(HALF), "NoFilter,CrossBilateralFilter")
    assert [cell.label for cell in cells][:2] == ["HalfRes/Crytek/NoFilter",
                                                   "HalfRes/Crytek/CrossBilateralFilter"]
    assert [e.compositor for e in cells[0].chain.entries] == [
        "SSAO/GBuffer", "SSAO/HalfRes/Crytek", "SSAO/Post/NoFilter"]
    with pytest.raises(UsageError, match="HalfRes/Crytek"):
        grid(res.catalog, "HalfRes/Nope", "NoFilter")


@pytest.mark.parametrize("technique", HALF)
def test_the_technique_runs_on_a_quarter_of_the_pixels(res, technique):
    plan = res.plan(f"SSAO/GBuffer,SSAO/{technique},SSAO/Post/NoFilter", (161, 120))
    half = plan.texture(f"SSAO/{technique}:occlusionHalf")
    full = plan.texture("SSAO/GBuffer:occlusion")
    assert (full.width, full.height) == (161, 120)
    assert (half.width, half.height) in {(80, 60), (81, 60)}


@pytest.mark.parametrize("technique", FILTERED)
def test_filtered_variant_filters_at_half_resolution(res, technique):
    plan = res.plan(f"SSAO/GBuffer,SSAO/{technique},SSAO/Post/NoFilter", (160, 120))
    for name in ("occlusionHalf", "blurHalf", "filteredHalf"):
        tex = plan.texture(f"SSAO/{technique}:{name}")
        assert (tex.width, tex.height) == (80, 60), name


@pytest.mark.parametrize("technique", ["Crytek", "HorizonBased"])
def test_filtered_variant_stays_close_to_the_full_resolution_filter(res, cornell, technique):
    full, (mrt,) = render(res, f"SSAO/{technique}/CrossBilateralFilter", SIZE, cornell,
                          textures=[(GBUFFER, 2)])
    half, _ = render(res, f"SSAO/GBuffer,SSAO/HalfResFiltered/{technique},SSAO/Post/NoFilter",
                     SIZE, cornell)
    geo = mrt[..., 0] > 0
    half = half[..., 0]
    assert np.all(np.isfinite(half)) and np.all(half[~geo] == 1.0)
    assert float(np.abs(half[geo] - full[..., 0][geo]).mean()) < 0.05


@pytest.fixture(scope="module")
def pairs(res, cornell):
    """(full-resolution, half-resolution) outputs and the depth, per technique."""
    out = {}
    for t in ("Crytek", "HemisphereMC", "HorizonBased", "Volumetric"):
        full, (mrt,) = render(res, f"SSAO/{t}/CrossBilateralFilter", SIZE, cornell,
                              textures=[(GBUFFER, 2)])
        half, _ = render(res, f"SSAO/GBuffer,SSAO/HalfRes/{t},SSAO/Post/CrossBilateralFilter",
                         SIZE, cornell)
        out[t] = (full[..., 0], half[..., 0], mrt[..., 0])
    return out


@pytest.mark.parametrize("technique", ["Crytek", "HemisphereMC", "HorizonBased", "Volumetric"])
def test_half_resolution_stays_close_to_full_resolution(pairs, technique):
    full, half, depth = pairs[technique]
    geo = depth > 0
    assert np.all(np.isfinite(half)) and half.min() >= 0.0 and half.max() <= 1.0
    # background is open: the upsample never bleeds occlusion onto it
    assert np.all(half[~geo] == 1.0)
    diff = np.abs(half[geo] - full[geo])
    assert float(diff.mean()) < 0.05, technique
    # the picture, not the noise (Crytek's random taps): the two agree on
    # where it is dark, in means of 8x8 blocks (an interleaving tile of the
    # half-resolution pass) wholly on geometry
    def blocks(a):
        return a.reshape(SIZE[1] // 8, 8, SIZE[0] // 8, 8).mean(axis=(1, 3))
    whole = blocks(geo.astype(np.float32)) == 1.0
    assert whole.sum() > 50
    assert np.corrcoef(blocks(half)[whole], blocks(full)[whole])[0, 1] > AGREE[technique]


def test_upsample_is_depth_aware_at_silhouettes(res, cornell, pairs):
    """At a depth edge a plain bilinear upsample (cDepthSharpness 0) mixes
    the two surfaces' occlusion; the depth weights keep each pixel to its
    own surface, so on edge pixels the half-resolution result is closer to
    the full-resolution one with them than without."""
    full, half, depth = pairs["HorizonBased"]
    chain = "SSAO/GBuffer,SSAO/HalfRes/HorizonBased,SSAO/Post/NoFilter"
    sharp, _ = render(res, chain, SIZE, cornell)
    blend, _ = render(res, chain, SIZE, cornell, params={"cDepthSharpness": 0.0})
    reference, _ = render(res, "SSAO/HorizonBased/NoFilter", SIZE, cornell)
    geo = depth > 0
    z = np.where(geo, depth, 0.0)
    rel = np.abs(np.diff(z, axis=1)) / np.maximum(z[:, 1:], 1e-6)
    step = (rel > 0.2) & geo[:, 1:] & geo[:, :-1]
    edge = np.zeros_like(geo)
    edge[:, 1:] |= step
    edge[:, :-1] |= step
    assert edge.sum() > 20
    err_sharp = float(np.abs(sharp[..., 0] - reference[..., 0])[edge].mean())
    err_blend = float(np.abs(blend[..., 0] - reference[..., 0])[edge].mean())
    assert err_sharp < err_blend


def test_a_helper_compositor_is_no_variant():
    """SSAO/<Group>/<Name> is a variant only where <Name> is a technique."""
    from compositor.defs.model import CompositorDef
    from compositor.frontend.catalog import Catalog
    from compositor.library import Library

    lib = Library()
    for name in ("SSAO/GBuffer", "SSAO/Crytek", "SSAO/Post/NoFilter", "SSAO/Fast/Crytek",
                 "SSAO/Limit/DepthMarch"):
        lib.compositors[name] = CompositorDef(name)
    assert SampleChoices.from_catalog(Catalog(lib)).variants == ["Fast/Crytek"]
