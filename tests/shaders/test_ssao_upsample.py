"""SSAO/HalfRes/Upsample (shaders/SSAO/DepthAwareUpsampleFP.glsl) puts each
half-resolution sample where its depth came from: low sample (i, j) was
computed with the depth of full-resolution texel (2i+1, 2j+1), so on one
depth (every depth weight equal) that pixel reads the sample alone, and the
pixels between blend their neighbours bilinearly. (The upsample placed the
samples at 2i + 1, half a pixel off: that pixel read 0.75 / 0.25 blends.)"""
from __future__ import annotations

import numpy as np

from ssao_harness import Texture, camera_uniforms, depth_texture
from ssao_scenes import CORNELL_CAMERA

W, H = 64, 48


def _upsample(runner, low: np.ndarray, depth: np.ndarray) -> np.ndarray:
    out = runner.run("DepthAwareUpsampleFP.glsl", (W, H),
                     {"sOcclusionHalf": Texture(low, address="clamp"),
                      "sDepth": depth_texture(depth)},
                     {**camera_uniforms(CORNELL_CAMERA, W, H), "cDepthSharpness": 10.0})
    return out[..., 0]


def test_each_sample_lands_on_the_texel_it_was_computed_at(runner):
    rng = np.random.default_rng(7)
    low = rng.uniform(0.0, 1.0, (H // 2, W // 2)).astype(np.float32)
    depth = np.full((H, W), 5.0, np.float32)
    up = _upsample(runner, low, depth)
    # rows are top-first in both images; texel (2i+1, 2j+1) counts from the
    # bottom in GL, which for an even height is row 2j of the top-first image
    at = up[0::2, 1::2]
    np.testing.assert_allclose(at[1:-1, 1:-1], low[1:-1, 1:-1], atol=1e-6)
    # a pixel between two samples along x (texel 2i + 2) is their mean
    between = up[0::2, 2:-1:2]
    np.testing.assert_allclose(between[1:-1, 1:-1], 0.5 * (low[1:-1, 1:-2] + low[1:-1, 2:-1]),
                               atol=1e-6)
