"""SSAO/UnsharpMask's Gaussian against a numpy convolution.

The blur is two passes: GaussianBlurXFP.glsl writes the horizontal half to a
texture, UnsharpMaskFP.glsl computes the vertical half where it uses it (the
third pass OGRE's sample has, a vertical blur into a texture of its own, is
folded into the darkening). Whatever form the shaders take, the result must
be the same 19-tap Gaussian of the paper (sigma 3 taps, taps
``round(k * cKernelWidthBias)`` pixels apart, the support kept symmetric at
the screen's border, background read as the far plane), to float rounding:
these tests compute it in float64 numpy, axis by axis and as the full 2D
19 x 19 kernel, and compare.

The vertical half never leaves the darkening pass, so it is read back
through it: with a constant depth ``Z`` above every blurred value and
lambda 1, the pass writes ``A = 1 + (B - Z) / Z + eps = B / Z + eps``
exactly where the blur is ``B`` (``eps`` = SSAO_DEPTH_EPSILON), so
``B = Z (A - eps)``, to a few float32 ulps of Z.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from ssao_harness import camera_uniforms
from ssao_scenes import CORNELL_CAMERA, Sphere, render, room
from ssao_techniques import TECHNIQUES, unsharp_blur_x, unsharp_darken

SIZE = (64, 48)
EPS = 1.0e-5              # SSAO_DEPTH_EPSILON, the shaders' default
TAPS = np.arange(-9, 10)


def _blur_rows(a: np.ndarray, spacing: float) -> np.ndarray:
    """The normalised 19-tap Gaussian along the last axis, towards larger
    indices for k > 0, float64."""
    n = a.shape[-1]
    pos = np.arange(n)
    reach = np.minimum(pos, n - 1 - pos)
    total = np.zeros(a.shape)
    wsum = np.zeros(n)
    for k in TAPS:
        off = math.floor(k * spacing + 0.5)
        w = math.exp(-k * k / 18.0) * (abs(off) <= reach)
        total += w * a[..., np.clip(pos + off, 0, n - 1)]
        wsum += w
    return total / wsum


def gaussian_axis(img: np.ndarray, axis: int, spacing: float = 1.0) -> np.ndarray:
    """The normalised 19-tap Gaussian of ``img`` (row 0 at the top) along
    ``axis`` (1: x, 0: y), float64: taps k = -9..9 at offsets
    floor(k spacing + 1/2) pixels along GL's axis (x right, y up, so rows
    upwards) with weight exp(-k^2 / 18), a tap used only within the pixel's
    distance to the nearer border along the axis (the symmetric support).
    The offsets round halves up, so at half-integer spacings the direction
    matters."""
    a = np.asarray(img, dtype=np.float64)
    if axis == 1:
        return _blur_rows(a, spacing)
    # y: along the columns, bottom row first
    return _blur_rows(a[::-1].T, spacing).T[::-1]


def gaussian_2d_interior(img: np.ndarray) -> np.ndarray:
    """The full 2D 19 x 19 Gaussian (unit spacing) at pixels at least 9 from
    every border, where the support is whole: a direct double sum."""
    a = np.asarray(img, dtype=np.float64)
    h, w = a.shape
    g = np.exp(-TAPS.astype(np.float64) ** 2 / 18.0)
    kernel = np.outer(g, g)
    kernel /= kernel.sum()
    out = np.zeros((h - 18, w - 18))
    for i, dy in enumerate(TAPS):
        for j, dx in enumerate(TAPS):
            out += kernel[i, j] * a[9 + dy:h - 9 + dy, 9 + dx:w - 9 + dx]
    return out


def _params(spacing: float, lam: float = 1.0) -> dict:
    return {**TECHNIQUES["UnsharpMask"].params, "cKernelWidthBias": spacing, "cLambda": lam}


def _cam(size=SIZE) -> dict:
    return camera_uniforms(CORNELL_CAMERA, *size)


def vertical_blur(runner, blur_x: np.ndarray, spacing: float) -> np.ndarray:
    """The vertical half of the blur as UnsharpMaskFP.glsl computes it, read
    back through the darkening with a constant depth above every value."""
    z = np.float32(4.0 * float(blur_x.max()))
    depth = np.full(blur_x.shape, z, dtype=np.float32)
    out = unsharp_darken(runner, blur_x, depth, SIZE, _params(spacing, 1.0), _cam())
    a = out[..., 0].astype(np.float64)
    assert np.all((a > 0.0) & (a < 0.5)), "the read-back needs 0 < A < 1/2"
    return float(z) * (a - EPS), float(z)


@pytest.mark.parametrize("spacing", [1.0, 0.5, 1.5, 2.0, 0.0])
def test_horizontal_pass_is_the_gaussian(runner, spacing):
    rng = np.random.default_rng(11)
    depth = rng.uniform(1.0, 50.0, SIZE[::-1]).astype(np.float32)
    bx = unsharp_blur_x(runner, depth, SIZE, _params(spacing), _cam())
    np.testing.assert_allclose(bx, gaussian_axis(depth, 1, spacing), rtol=2e-6)


def test_horizontal_pass_reads_background_and_broken_depth_as_far(runner):
    rng = np.random.default_rng(12)
    depth = rng.uniform(1.0, 50.0, SIZE[::-1]).astype(np.float32)
    bad = rng.random(depth.shape)
    depth[bad < 0.2] = 0.0
    depth[(bad >= 0.2) & (bad < 0.25)] = np.nan
    depth[(bad >= 0.25) & (bad < 0.3)] = np.inf
    far = CORNELL_CAMERA.far
    expected = gaussian_axis(np.where(np.isfinite(depth) & (depth > 0), depth, far), 1)
    bx = unsharp_blur_x(runner, depth, SIZE, _params(1.0), _cam())
    assert np.all(np.isfinite(bx))
    np.testing.assert_allclose(bx, expected, rtol=2e-6)


@pytest.mark.parametrize("spacing", [1.0, 0.5, 1.5, 2.0, 0.0])
def test_vertical_half_in_the_darkening_pass_is_the_gaussian(runner, spacing):
    rng = np.random.default_rng(13)
    blur_x = rng.uniform(1.0, 2.0, SIZE[::-1]).astype(np.float32)
    got, z = vertical_blur(runner, blur_x, spacing)
    # a few float32 ulps of Z
    np.testing.assert_allclose(got, gaussian_axis(blur_x, 0, spacing), rtol=0, atol=8e-7 * z)


def test_both_passes_are_the_19x19_gaussian(runner):
    """Depth through both passes: the full 2D kernel wherever the support is
    whole, and the axis-by-axis form (symmetric support) everywhere."""
    rng = np.random.default_rng(14)
    depth = rng.uniform(1.0, 2.0, SIZE[::-1]).astype(np.float32)
    bx = unsharp_blur_x(runner, depth, SIZE, _params(1.0), _cam())
    got, z = vertical_blur(runner, bx, 1.0)
    separable = gaussian_axis(gaussian_axis(depth, 1), 0)
    np.testing.assert_allclose(got, separable, rtol=0, atol=8e-7 * z)
    np.testing.assert_allclose(got[9:-9, 9:-9], gaussian_2d_interior(depth), rtol=0,
                               atol=8e-7 * z)
    # and it is a blur: the random field loses most of its variance
    assert got[9:-9, 9:-9].std() < 0.2 * depth.std()


def test_darkening_of_a_scene_matches_numpy(runner):
    """The whole technique on the Cornell room: A = 1 + lambda min((G*D - D) /
    D + eps, 0) with G the numpy Gaussian (background as the far plane) and
    D the view depth; 1 on background."""
    gbuf = render(CORNELL_CAMERA, *SIZE, room() + [Sphere((2.0, 1.5, 1.0), 1.5)])
    z = gbuf.view_depth()
    params = _params(1.0, 5.0)
    bx = unsharp_blur_x(runner, z, SIZE, params, _cam())
    ao = unsharp_darken(runner, bx, z, SIZE, params, _cam())[..., 0]
    valid = z > 0
    g = gaussian_axis(gaussian_axis(np.where(valid, z, CORNELL_CAMERA.far), 1), 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        dd = (g - z) / z + EPS
    expected = np.where(valid, np.clip(1.0 + 5.0 * np.minimum(dd, 0.0), 0.0, 1.0), 1.0)
    np.testing.assert_allclose(ao, expected, rtol=0, atol=2e-5)
    assert (ao[valid] < 0.99).mean() > 0.05          # the room does get darkened
    assert np.all(ao[~valid] == 1.0)
