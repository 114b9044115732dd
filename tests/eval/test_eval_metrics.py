"""Masked metrics against the reference."""
from __future__ import annotations

import math

import flip_evaluator
import numpy as np
import pytest
from skimage.metrics import structural_similarity

from compositor.errors import UsageError
from compositor.eval.metrics import (BACKGROUND_FILL, compare, error_map, prepare, srgb_encode,
                                     ssim)


def _reference(h=48, w=64, seed=0):
    """A smooth AO-like field in [0.2, 1] with a background band (NaN) at the top."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:h, 0:w]
    ref = 0.6 + 0.3 * np.sin(x / 7.0) * np.cos(y / 5.0) + 0.05 * rng.random((h, w))
    ref[: h // 4] = np.nan
    return ref


def test_identical_images_are_perfect():
    ref = _reference()
    m = compare(ref.copy(), ref)
    assert (m.rmse, m.mae, m.psnr, m.ssim, m.flip) == (0.0, 0.0, math.inf, 1.0, 0.0)
    assert m.pixels == int(np.isfinite(ref).sum()) and m.nonfinite == 0


def test_constant_offset_gives_exact_rmse_mae_psnr():
    ref = _reference()
    d = 0.05
    m = compare(ref + d, ref)
    assert m.rmse == pytest.approx(d, rel=1e-12)
    assert m.mae == pytest.approx(d, rel=1e-12)
    assert m.psnr == pytest.approx(-20.0 * math.log10(d), rel=1e-12)
    assert 0.0 < m.ssim < 1.0 and m.flip > 0.0


def test_background_pixels_never_count():
    """Whatever a result has where the reference has no geometry is ignored by every metric."""
    ref = _reference()
    res = ref + 0.02
    a = compare(res, ref)
    junk = res.copy()
    bg = ~np.isfinite(ref)
    junk[bg] = np.random.default_rng(1).random(bg.sum()) * 50 - 20
    junk[bg][::3] = np.nan
    b = compare(junk, ref)
    assert (a.rmse, a.mae, a.psnr, a.ssim, a.flip) == (b.rmse, b.mae, b.psnr, b.ssim, b.flip)
    assert b.nonfinite == 0


def test_a_mask_restricts_the_pixels():
    ref = _reference()
    res = ref.copy()
    res[:, 32:] += 0.1          # error only on the right half
    left = np.zeros(ref.shape, bool)
    left[:, :32] = True
    m = compare(res, ref, mask=left)
    assert m.rmse == 0.0 and m.pixels == int((left & np.isfinite(ref)).sum())
    assert compare(res, ref, mask=~left).rmse == pytest.approx(0.1)


def test_nonfinite_results_are_counted_and_scored_as_worst():
    """NaN/Inf inside the mask: replaced by the farthest value in [0, 1] from the reference."""
    ref = _reference()
    res = ref.copy()
    ys, xs = np.nonzero(np.isfinite(ref))
    bad = [(ys[i], xs[i]) for i in (0, 100, 500)]
    for k, (y, x) in enumerate(bad):
        res[y, x] = (np.nan, np.inf, -np.inf)[k]
    m = compare(res, ref)
    assert m.nonfinite == 3
    worst = [(1.0 - ref[y, x]) if ref[y, x] < 0.5 else ref[y, x] for y, x in bad]
    n = int(np.isfinite(ref).sum())
    assert m.rmse == pytest.approx(math.sqrt(sum(w * w for w in worst) / n), rel=1e-12)
    assert m.mae == pytest.approx(sum(worst) / n, rel=1e-12)
    assert math.isfinite(m.ssim) and math.isfinite(m.flip)


def test_out_of_range_values_count_in_linear_space_and_clip_in_display_space():
    ref = _reference()
    res = ref.copy()
    res[np.isfinite(ref)] = 1.5
    lin = compare(res, ref)
    d = 1.5 - ref[np.isfinite(ref)]
    assert lin.rmse == pytest.approx(float(np.sqrt(np.mean(d * d))))
    disp = compare(res, ref, space="display")
    e = 1.0 - srgb_encode(ref[np.isfinite(ref)])
    assert disp.rmse == pytest.approx(float(np.sqrt(np.mean(e * e))))


def test_display_space_is_the_srgb_encoding_of_both_images():
    ref = _reference()
    res = np.clip(ref * 0.9, 0, 1)
    m = compare(res, ref, space="display")
    mask = np.isfinite(ref)
    d = srgb_encode(res[mask]) - srgb_encode(ref[mask])
    assert m.rmse == pytest.approx(float(np.sqrt(np.mean(d * d))), rel=1e-12)
    assert m.space == "display"
    # dark errors weigh more once encoded: the same linear error at AO 0.1 vs 0.9
    dark = np.full((16, 16), 0.1)
    bright = np.full((16, 16), 0.9)
    assert (compare(dark + 0.05, dark, space="display").rmse
            > compare(bright + 0.05, bright, space="display").rmse)


def test_srgb_encode_matches_the_standard():
    x = np.array([0.0, 0.0031308, 0.5, 1.0])
    np.testing.assert_allclose(srgb_encode(x), [0.0, 0.04045, 0.7353569830524495, 1.0],
                               atol=1e-6)


def test_ssim_is_scikit_image_on_filled_images_averaged_over_the_mask():
    ref = _reference()
    res = np.clip(ref + np.random.default_rng(2).normal(0, 0.05, ref.shape), 0, 1)
    mask = np.isfinite(ref)
    ref_f = np.where(mask, ref, BACKGROUND_FILL)
    res_f = np.where(mask, res, BACKGROUND_FILL)
    _, smap = structural_similarity(ref_f, res_f, data_range=1.0, gaussian_weights=True,
                                    sigma=1.5, use_sample_covariance=False, full=True)
    inner = mask.copy()
    inner[:5], inner[-5:], inner[:, :5], inner[:, -5:] = False, False, False, False
    assert compare(res, ref).ssim == pytest.approx(float(smap[inner].mean()), rel=1e-12)
    # without background the mask average is scikit-image's own mean SSIM
    full = np.nan_to_num(ref, nan=0.5)
    res2 = np.clip(full + 0.03, 0, 1)
    own = structural_similarity(full, res2, data_range=1.0, gaussian_weights=True, sigma=1.5,
                                use_sample_covariance=False)
    assert compare(res2, full).ssim == pytest.approx(own, rel=1e-12)


def test_flip_is_flip_evaluator_on_grey_repeated_to_rgb():
    full = np.nan_to_num(_reference(), nan=0.4)
    res = np.clip(full + np.random.default_rng(3).normal(0, 0.04, full.shape), 0, 1)
    rgb = lambda a: np.ascontiguousarray(np.repeat(a[..., None], 3, axis=2), np.float32)  # noqa
    _, mean, _ = flip_evaluator.evaluate(rgb(full), rgb(res), "LDR", inputsRGB=False,
                                         applyMagma=False)
    assert compare(res, full).flip == pytest.approx(mean, rel=1e-5)
    # FLIP models the displayed image, so the declared space does not change it
    assert compare(res, full, space="display").flip == pytest.approx(mean, rel=2e-3)


def test_tiny_images_have_no_ssim_but_the_rest_works():
    ref = np.array([[0.5, 0.7, np.nan], [0.2, 0.9, 1.0]])
    m = compare(ref + 0.1, ref)
    assert math.isnan(m.ssim)
    assert m.rmse == pytest.approx(0.1) and m.pixels == 5 and math.isfinite(m.flip)
    one = compare(np.array([[0.3]]), np.array([[0.5]]))
    assert one.rmse == pytest.approx(0.2) and math.isnan(one.ssim)


def test_no_geometry_means_undefined_metrics():
    ref = np.full((20, 20), np.nan)
    m = compare(np.zeros((20, 20)), ref)
    assert m.pixels == 0
    assert all(math.isnan(v) for v in (m.rmse, m.mae, m.psnr, m.ssim, m.flip))


def test_channels_and_shapes():
    ref = _reference()
    assert compare(ref[..., None], ref).rmse == 0.0          # H x W x 1 is accepted
    with pytest.raises(UsageError, match="grey"):
        compare(np.repeat(ref[..., None], 3, axis=2), ref)
    with pytest.raises(UsageError, match="64x48"):
        compare(ref[:10], ref)
    with pytest.raises(UsageError, match="space"):
        compare(ref, ref, space="log")
    with pytest.raises(UsageError, match="mask"):
        compare(ref, ref, mask=np.ones((2, 2), bool))


def test_error_map():
    ref = _reference()
    res = ref - 0.25
    e = error_map(res, ref)
    assert np.all(np.isnan(e[~np.isfinite(ref)]))
    np.testing.assert_allclose(e[np.isfinite(ref)], 0.25)
    np.testing.assert_allclose(error_map(res, ref, signed=True)[np.isfinite(ref)], -0.25)


def test_prepare_fills_background_identically():
    ref = _reference()
    p = prepare(ref * 0.5, ref)
    bg = ~np.isfinite(ref)
    assert np.all(p.result[bg] == p.reference[bg])
    assert np.isnan(ssim(prepare(ref, np.full_like(ref, np.nan))))
