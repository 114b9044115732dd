"""SSAO/Post/Temporal's blend (shaders/SSAO/TemporalFP.glsl) run on its own:
frames of known accessibility and weight through one pass each, the output
fed back as the next frame's history, a still camera (the identity between
views). Plain: the mean of the frames. Ratio of sums (cRatioOfSums 1, the
occlusion's .g a frame's open visibility w): sum w A / sum w, which the mean
of ratios is not; a weight that is no positive finite number counts as 1.
The pass through the executor is tests/ssao/test_ssao_temporal.py."""
from __future__ import annotations

import numpy as np
import pytest

from ssao_harness import Texture, camera_uniforms, depth_texture, normal_texture
from ssao_scenes import facing_plane, render

from compositor.scene.camera import Camera

SIZE = (24, 16)
IDENTITY = tuple(float(v) for v in np.eye(4).reshape(-1))


def _run(runner, frames_a, frames_w, ratio_of_sums: float, cap: float = 32.0):
    cam = Camera()
    gbuf = render(cam, *SIZE, facing_plane(cam))
    uniforms = {**camera_uniforms(cam, *SIZE), "cPreviousFromCurrent": IDENTITY,
                "cMaxFrames": cap, "cPlaneTolerance": 0.01, "cRatioOfSums": ratio_of_sums}
    history = np.zeros((SIZE[1], SIZE[0], 4), np.float32)
    for k, (a, w) in enumerate(zip(frames_a, frames_w)):
        occ = np.stack([a, w], axis=-1).astype(np.float32)
        history = runner.run("TemporalFP.glsl", SIZE, {
            "sOcclusion": Texture(occ, address="clamp"),
            "sNormalDepth": normal_texture(gbuf.normal_depth),
            "sDepth": depth_texture(gbuf.view_depth()),
            "sHistory": Texture(history, address="clamp")},
            {**uniforms, "cHistoryValid": 0.0 if k == 0 else 1.0})
    return history


def _frames(n, seed=3):
    rng = np.random.default_rng(seed)
    a = rng.uniform(0.2, 1.0, (n, SIZE[1], SIZE[0]))
    w = rng.uniform(0.05, 1.5, (n, SIZE[1], SIZE[0]))
    return a, w


def test_without_weights_it_is_the_mean_of_the_frames(runner):
    a, w = _frames(7)
    out = _run(runner, a, w, ratio_of_sums=0.0)
    np.testing.assert_allclose(out[..., 0], a.mean(axis=0), atol=2e-6)
    assert np.all(out[..., 1] == 7.0) and np.all(out[..., 3] == 1.0)


def test_with_weights_it_is_the_ratio_of_the_frames_sums(runner):
    a, w = _frames(7)
    out = _run(runner, a, w, ratio_of_sums=1.0)
    expected = (w * a).sum(axis=0) / w.sum(axis=0)
    np.testing.assert_allclose(out[..., 0], expected, atol=3e-6)
    # and that is not the mean of the ratios (so the test could fail)
    assert np.max(np.abs(expected - a.mean(axis=0))) > 0.05
    np.testing.assert_allclose(out[..., 3], w.mean(axis=0), rtol=2e-6)


def test_the_cap_weighs_frames_alike_in_both_sums(runner):
    a, w = _frames(6, seed=5)
    cap = 2.0
    out = _run(runner, a, w, ratio_of_sums=1.0, cap=cap)
    s, ws = w[0] * a[0], w[0].copy()
    for k in range(1, 6):
        n = min(k + 1, cap)
        s = s + (w[k] * a[k] - s) / n
        ws = ws + (w[k] - ws) / n
    np.testing.assert_allclose(out[..., 0], s / ws, atol=3e-6)


@pytest.mark.parametrize("bad", [0.0, -1.0, np.nan, np.inf])
def test_a_weight_that_is_no_positive_finite_number_counts_as_one(runner, bad):
    a, w = _frames(4, seed=7)
    w[2, :, : SIZE[0] // 2] = bad
    out = _run(runner, a, w, ratio_of_sums=1.0)
    used = np.where(np.isfinite(w) & (w > 0.0), w, 1.0)
    np.testing.assert_allclose(out[..., 0], (used * a).sum(axis=0) / used.sum(axis=0),
                               atol=3e-6)
    assert np.all(np.isfinite(out))
