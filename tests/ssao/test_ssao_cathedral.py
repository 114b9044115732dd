"""The benchmark cathedral through the real executor: geometry on every
pixel (what the scene is for) and a lit scene that samples its texture."""
from __future__ import annotations

import numpy as np
import pytest

from compositor.scene.presets import load_sample
from ssao_run import GBUFFER, render

SIZE = (200, 150)


@pytest.fixture(scope="module")
def cathedral():
    return load_sample("cathedral")


def test_geometry_covers_the_frame(res, cathedral):
    # the nave's own meshes leave a pixel-sized crack here and there
    _, (mrt,) = render(res, "SSAO/GBuffer,SSAO/ShowDepth", SIZE, cathedral,
                       textures=[(GBUFFER, 2)])
    depth = mrt[..., 0]
    assert np.all(np.isfinite(depth))
    assert np.mean(depth > 0.0) > 0.999


def test_the_lit_floor_shows_its_texture(res, cathedral):
    """The plain scene samples cathedral_stone_64x64.png on the floor: lit
    the same way, the textured floor divided by a white one (BaseWhite) is the
    stone's albedo, grey (0.3-0.7) and varying from stone to joint."""
    lit, _ = render(res, "", SIZE, cathedral)
    white = load_sample("cathedral")
    for m in white.meshes:
        m.material = "BaseWhite"
    plain, _ = render(res, "", SIZE, white)
    rows = slice(SIZE[1] - 20, SIZE[1])          # the floor in front of the camera
    albedo = lit[rows, :, 1] / plain[rows, :, 1]
    assert 0.35 < float(np.median(albedo)) < 0.7
    assert float(albedo.std()) > 0.02
