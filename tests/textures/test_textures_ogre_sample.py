"""The Compositor sample's textures made by code, and the registry's checks."""
from __future__ import annotations

import numpy as np
import pytest

from compositor import textures
from compositor.textures.ogre_sample import dither_tex, halftone_volume
from compositor.textures.registry import TextureGeneratorError


def test_halftone_volume_is_a_stretched_sphere():
    t = halftone_volume(textures.TextureRequest("HalftoneVolume", (800, 600)))
    assert t.kind == "3d" and t.pixels.shape == (64, 64, 64, 1) and t.pixels.dtype == np.uint8
    assert set(np.unique(t.pixels)) == {0, 255}
    p = t.pixels[..., 0]
    # the sphere's centre lies beyond the volume (z = 97.5): at z = 0 nothing is
    # inside, and the white disc grows with z (the scene's luminance)
    assert not p[0].any()
    assert p[63, 32, 32] == 255 and p[63, 0, 0] == 0
    area = (p > 0).sum(axis=(1, 2))
    assert np.all(np.diff(area.astype(int)) >= 0) and area[63] > area[40] > 0


def test_dither_tex_is_uniform_in_64_to_191_and_reproducible():
    req = textures.TextureRequest("DitherTex", (80, 60))
    a, b = dither_tex(req), dither_tex(req)
    assert a.pixels.shape == (60, 80, 1)
    assert np.array_equal(a.pixels, b.pixels)
    assert a.pixels.min() >= 64 and a.pixels.max() <= 191
    assert abs(float(a.pixels.mean()) - 127.5) < 2.0


def test_builtins_are_registered_and_assigned():
    assert {"HalftoneVolume", "DitherTex"} <= set(textures.names())
    assert textures.assigned("Ogre/Compositor/Halftone", "noise") == "HalftoneVolume"
    assert textures.assigned("Ogre/Compositor/Dither", "noise") == "DitherTex"
    assert textures.assigned("Ogre/Compositor/Dither", "RT") is None


def test_generate_makes_each_size_once_and_names_missing_ones():
    calls = []

    def gen(req):
        calls.append(req.viewport)
        return textures.GeneratedTexture(np.zeros((1, 1, 1), np.uint8))

    textures.register("T/Once", gen)
    try:
        textures.generate("T/Once", (4, 4))
        textures.generate("T/Once", (4, 4))
        textures.generate("T/Once", (8, 4))
        assert calls == [(4, 4), (8, 4)]
        with pytest.raises(ValueError, match="already has a generator"):
            textures.register("T/Once", lambda r: None)
    finally:
        textures.unregister("T/Once")
    with pytest.raises(TextureGeneratorError, match="no generator for texture 'T/Once'"):
        textures.generate("T/Once", (4, 4))
