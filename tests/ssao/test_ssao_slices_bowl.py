"""GTAO and the visibility bitmask at the bottom of a hemispherical bowl, through
the real executor (a tessellated mesh in the G-buffer, not an analytic one).

The closed form is the reference baker's (tests/eval/test_eval_reference_analytic.py,
test_bottom_of_a_hemispherical_bowl): AO = 1 - m^2, m = min(1/sqrt 2, r / 2R).
The camera looks straight down into the bowl, which is then a height field:
what the slices integrate is the reference's visibility. Measured (96x96,
the 4x4 tile at the centre): with 16 slices x 32 steps and binary falloff
the three slice techniques (the back-face bitmask too: its segments clipped
to r) are within 0.01 of it at r/R = 0.5, 1, 1.3; the defaults
(2 slices x 8 steps) within 0.09, light (few steps reach the rim at r), and
far closer than HemisphereMC (up to 0.28 light at r/R = 1.3, whose
point samples attenuate with distance).
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from compositor.scene.camera import Camera

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "eval"))
from eval_analytic import bowl_scene  # noqa: E402

SIZE = (96, 96)
CONVERGED = {"cSliceCount": 16.0, "cStepsPerSide": 32.0}


@pytest.fixture(scope="module")
def bowl():
    scene = bowl_scene(1.0, 256, 128)
    scene.camera = Camera(position=(0.0, 2.5, 0.0), target=(0.0, -1.0, 0.0), up=(0.0, 0.0, -1.0),
                          fovy=60.0, near=0.05, far=20.0)
    return scene


def _centre(res, scene, technique: str, r: float, params: dict) -> float:
    with res.compile(f"SSAO/{technique}/NoFilter", SIZE) as g:
        g.set_param("cSampleLengthWorldSpace", r)
        for k, v in params.items():
            if k in g.params:
                g.set_param(k, v)
        a = g.render(scene).image[..., 0]
    assert np.all(np.isfinite(a)) and a.min() >= 0.0 and a.max() <= 1.0
    h, w = a.shape
    return float(a[h // 2 - 2:h // 2 + 2, w // 2 - 2:w // 2 + 2].mean())


def _expected(r: float) -> float:
    m = min(1.0 / math.sqrt(2.0), r / 2.0)
    return 1.0 - m * m


@pytest.mark.parametrize("technique", ["GTAO", "VisibilityBitmask", "VisibilityBitmaskBackFaces"])
@pytest.mark.parametrize("r", [0.5, 1.0, 1.3])
def test_converged_slices_meet_the_bowl(res, bowl, technique, r):
    got = _centre(res, bowl, technique, r, {**CONVERGED, "cFalloffRange": 0.0})
    assert abs(got - _expected(r)) <= 0.01, (got, _expected(r))


@pytest.mark.parametrize("technique", ["GTAO", "VisibilityBitmask", "VisibilityBitmaskBackFaces"])
@pytest.mark.parametrize("r", [0.5, 1.0, 1.3])
def test_default_slices_are_close_and_beat_hemisphere_mc(res, bowl, technique, r):
    got = _centre(res, bowl, technique, r, {})
    hmc = _centre(res, bowl, "HemisphereMC", r, {})
    exp = _expected(r)
    assert -0.01 <= got - exp <= 0.1, (got, exp)
    assert abs(got - exp) <= abs(hmc - exp) + 1e-3, (got, hmc, exp)
