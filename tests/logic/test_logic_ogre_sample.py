"""The Compositor sample's bloom taps (compositor.logic.ogre_sample)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from compositor import logic
from compositor.logic.ogre_sample import (HDRListener, GaussianBlurListener, bloom_taps,
                                          gaussian)


def test_gaussian_is_the_normal_density():
    assert gaussian(0, 0, 3) == pytest.approx(1 / (3 * math.sqrt(2 * math.pi)), rel=1e-6)
    assert gaussian(3, 0, 3) == pytest.approx(gaussian(0, 0, 3) * math.exp(-0.5), rel=1e-6)
    assert gaussian(-2, 1, 3) == pytest.approx(gaussian(4, 1, 3), rel=1e-7)


def test_taps_are_a_symmetric_fifteen_tap_kernel():
    horz, vert, w = bloom_taps(1 / 600)
    assert len(horz) == len(vert) == len(w) == 15
    xs = [o[0] * 600 for o in horz]
    np.testing.assert_allclose(xs, [0, 1, 2, 3, 4, 5, 6, 7, -1, -2, -3, -4, -5, -6, -7],
                               atol=1e-4)
    assert all(o[1] == 0 for o in horz) and all(o[0] == 0 for o in vert)
    np.testing.assert_allclose([o[1] for o in vert], [o[0] for o in horz])
    for i in range(1, 8):
        assert w[i] == w[i + 7] and w[i][3] == 1.0
    # the density's mass within 7.5 texels at deviation 3 (2.5 sigma): 98.8 %
    assert sum(t[0] for t in w) == pytest.approx(0.988, abs=0.002)


def test_hdr_brightens_the_side_taps_and_uses_its_bloom_texture():
    inst = logic.CompositorInstance("HDR", "HDR", (800, 600),
                                    {"rt_bloom0": logic.TextureInfo("rt_bloom0", 128, 128,
                                                                    ("PF_BYTE_RGB",))})
    hdr = HDRListener(inst)
    blur = GaussianBlurListener(inst)
    assert hdr.horizontal[1][0] == pytest.approx(1 / 128)
    assert blur.horizontal[1][0] == pytest.approx(1 / 600)
    assert hdr.weights[0] == blur.weights[0]
    assert hdr.weights[1][0] == pytest.approx(1.25 * blur.weights[1][0], rel=1e-6)
    with pytest.raises(ValueError, match="no texture rt_bloom0"):
        HDRListener(logic.CompositorInstance("X", "HDR", (8, 8), {}))


def test_setup_sets_taps_only_for_the_blur_passes():
    class Mat:
        name = "m"

        def __init__(self):
            self.values = {}

        def set(self, uniform, value, pass_index=None):
            self.values[uniform] = value

        def uniforms(self):
            return ["sampleOffsets", "sampleWeights"]

    blur = GaussianBlurListener(logic.CompositorInstance("G", "GaussianBlur", (800, 600)))
    seen = {}
    for pid in (700, 701, 0, 800):
        m = Mat()
        blur.notify_material_setup(pid, m)
        seen[pid] = m.values
    assert seen[0] == {} and seen[800] == {}
    assert seen[701]["sampleOffsets"][1][0] > 0 and seen[701]["sampleOffsets"][1][1] == 0
    assert seen[700]["sampleOffsets"][1][1] > 0 and seen[700]["sampleOffsets"][1][0] == 0
