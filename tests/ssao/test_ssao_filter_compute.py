"""The cross-bilateral filter's compute forms (SSAO/Post/CrossBilateralFilterCS:
a tile in shared memory; SSAO/Post/CrossBilateralFilterBlockCS: blocks of 8
pixels in registers) against the fragment form, SSAO/Post/CrossBilateralFilter,
through the real executor.

They compute the same sums of the same taps with the same weights, so they
are held to the fragment form's picture at 1e-6 (on this machine's llvmpipe
they are bit-identical: the largest difference measured is 0): on the Cornell
box, and on the cathedral (geometry on every pixel) at sizes whose tiles and
blocks do not divide the image, smaller than the dispatch's invocations and
larger than one walk over the tiles covers, and with parameters that are not
the defaults (which must reach the compute programs).
"""
from __future__ import annotations

import numpy as np
import pytest

from compositor.scene.presets import load_sample
from ssao_run import chain_of, render

FORMS = ["CrossBilateralFilterCS", "CrossBilateralFilterBlockCS"]
#: the fragment form's picture, held to this (measured here: 0)
MAX_DIFFERENCE = 1e-6


@pytest.fixture(scope="module")
def cathedral():
    return load_sample("cathedral")


def _ao(res, technique, filter, size, scene, params=None) -> np.ndarray:
    image, _ = render(res, chain_of(technique, filter), size, scene, params)
    return image[..., 0].astype(np.float64)


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("technique", ["HemisphereMC", "HorizonBased"])
def test_the_cornell_box_matches_the_fragment_form(res, cornell, form, technique):
    size = (200, 150)
    fragment = _ao(res, technique, "CrossBilateralFilter", size, cornell)
    compute = _ao(res, technique, form, size, cornell)
    assert np.abs(compute - fragment).max() <= MAX_DIFFERENCE
    # the picture is filtered, not copied: the technique's 4x4 pattern is gone
    raw = _ao(res, technique, "NoFilter", size, cornell)
    assert np.abs(compute - raw).max() > 0.05


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("size", [(37, 23), (203, 151), (1100, 64)])
def test_any_size_matches_the_fragment_form(res, cathedral, form, size):
    """37x23: fewer tiles than the dispatch has groups; 203x151: partial tiles
    and blocks at the right and top edges; 1100x64: more tiles and blocks
    than the dispatch has groups and invocations (each takes several)."""
    fragment = _ao(res, "Crytek", "CrossBilateralFilter", size, cathedral)
    compute = _ao(res, "Crytek", form, size, cathedral)
    assert compute.shape == fragment.shape == (size[1], size[0])
    assert np.abs(compute - fragment).max() <= MAX_DIFFERENCE


@pytest.mark.parametrize("form", FORMS)
def test_parameters_reach_the_compute_programs(res, cathedral, form):
    params = {"cSpatialSigma": 1.5, "cPhotometricExponent": 40.0}
    size = (160, 120)
    fragment = _ao(res, "Volumetric", "CrossBilateralFilter", size, cathedral, params)
    compute = _ao(res, "Volumetric", form, size, cathedral, params)
    default = _ao(res, "Volumetric", form, size, cathedral)
    assert np.abs(compute - fragment).max() <= MAX_DIFFERENCE
    assert np.abs(compute - default).max() > 1e-3


def test_the_forms_are_compute_dispatches(res, cornell):
    """Two dispatches (X, then Y on the X result) and the copy to the output:
    no fragment pass filters."""
    with res.compile(chain_of("Crytek", "CrossBilateralFilterBlockCS"), (64, 48)) as g:
        kinds = [(p.name.split(":", 1)[1], p.kind) for p in g.plan.live_passes
                 if p.name.startswith("SSAO/Post/")]
    assert kinds == [("accessibility#0:compute", "compute"), ("filtered#0:compute", "compute"),
                     ("output#0:render_quad", "render_quad")]
