"""The textures OGRE 1.12's Compositor sample makes in C++ (``createTextures``),
made the same way here and handed to the same texture units.

- ``HalftoneVolume``: 64 x 64 x 64 luminance, no mipmaps. Texel (x, y, z) is
  white inside a sphere of radius 32 about (32.5, 32.5) in x and y, whose z
  axis is stretched three times (``32 - z/3 + 0.5``): the lookup's z is the
  scene's luminance, so each halftone dot grows with brightness. Assigned to
  unit ``noise`` of ``Ogre/Compositor/Halftone``.
- ``DitherTex``: the viewport's size, luminance, each texel uniform in
  64..191 (``RangeRandom(64, 192)`` truncated to a byte). Assigned to unit
  ``noise`` of ``Ogre/Compositor/Dither``. OGRE draws it from C's ``rand()``;
  a fixed seed here keeps renders reproducible. The values of any one run of
  OGRE cannot be matched texel for texel, only in distribution.
"""
from __future__ import annotations

import numpy as np

from compositor.textures.registry import GeneratedTexture, TextureRequest, assign, register

#: The seed of DitherTex's noise (any fixed value: OGRE's is whatever rand() gives).
DITHER_SEED = 1


def halftone_volume(request: TextureRequest) -> GeneratedTexture:
    n = 64
    i = np.arange(n, dtype=np.float32)
    # float32 as the sample computes it, so ties at the sphere's surface fall alike
    fz = (np.float32(32) - i / np.float32(3) + np.float32(0.5))[:, None, None]
    fy = (np.float32(32) - i + np.float32(0.5))[None, :, None]
    fx = (np.float32(32) - i + np.float32(0.5))[None, None, :]
    inside = fx * fx + fy * fy + fz * fz < np.float32(1024)
    return GeneratedTexture(np.where(inside, 255, 0).astype(np.uint8)[..., None], kind="3d")


def dither_tex(request: TextureRequest) -> GeneratedTexture:
    w, h = request.viewport
    u = np.random.default_rng(DITHER_SEED).random((h, w), dtype=np.float32)
    return GeneratedTexture((np.float32(128) * u + np.float32(64)).astype(np.uint8)[..., None])


register("HalftoneVolume", halftone_volume)
register("DitherTex", dither_tex)
assign("Ogre/Compositor/Halftone", "noise", "HalftoneVolume")
assign("Ogre/Compositor/Dither", "noise", "DitherTex")
