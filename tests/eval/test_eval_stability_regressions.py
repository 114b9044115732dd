"""Regression tests for the shader guards the stability sweep called for.

Each test reproduces the case that failed before its guard, end to end
through the render graph, so that a later rewrite of the shaders that drops
the guard fails here, with the case named.
"""
from __future__ import annotations

import numpy as np
import pytest

from compositor.api import Resources
from compositor.eval import stability_scenes as ss
from compositor.eval.radius import RadiusSpec
from compositor.eval.reference import bake_reference
from compositor.eval.stability import count_bad, masked_rmse
from compositor.eval.variants import float16_gbuffer, variant_resources
from compositor.ssao.choices import TECHNIQUES

SIZE = (48, 36)


@pytest.fixture(scope="module")
def half():
    res = Resources.from_cfg()
    vres = variant_resources(res, float16_gbuffer)
    yield vres
    vres.release()
    res.release()


def _render(res, chain, scene, radius):
    with res.compile(chain, SIZE, timing="off") as graph:
        for name, value in RadiusSpec.world(radius).technique_params().items():
            if name in graph.params:
                graph.set_param(name, value)
        return np.array(graph.render(scene).image)


@pytest.mark.parametrize("technique", TECHNIQUES)
def test_float16_saturated_depth_is_not_geometry(half, technique):
    """SSAOCommon.glsl, SSAO_DEPTH_MAX. A float16 G-buffer stores a depth
    beyond the half-float range as 65504 (Mesa saturates). Before the guard
    that value was taken for a depth: a flat wall at 65504 behind tilted
    normals, in which HorizonBased and Volumetric found occlusion (RMSE 0.375
    against a trivial 0.242 on this scene). With SSAO_DEPTH_MAX=65504 those
    pixels are background: every technique answers exactly 1."""
    scene = ss.scaled(ss.cornell(), 1e4)          # every depth about 2.5e5
    img = _render(half, f"SSAO/{technique}/NoFilter", scene, 2e4)
    assert count_bad(img) == (0, 0, 0)
    assert np.all(img[..., 0] == 1.0), f"{technique}: min {img[..., 0].min():.3f}"


def test_float16_saturated_far_wall_behind_a_near_plane(half):
    """Partly saturated: a plane at 1 before a wall at 1e5 (stored as 65504).
    The wall is background now, the plane keeps its (open) answer; nothing
    darkens either side of the step. (This one passes with or without the
    guard: it checks that the guard takes no valid geometry for background.)"""
    scene = ss.depth_step(1e5)
    ref = bake_reference(scene, SIZE, 2.0, 32).ao
    for technique in ("HorizonBased", "Volumetric", "HemisphereMC", "Crytek"):
        img = _render(half, f"SSAO/{technique}/NoFilter", scene, 2.0)
        assert count_bad(img) == (0, 0, 0)
        assert masked_rmse(img[..., 0], ref) < 0.05, technique
