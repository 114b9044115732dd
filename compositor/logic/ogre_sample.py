"""The compositor logic of OGRE 1.12's Compositor sample (``HelperLogics.cpp``),
written from what it does.

Both logics give the 15-tap Gaussian of ``Ogre/Compositor/HDR/GaussianBloom``
(``hdr_bloom.glsl``: ``sampleOffsets[15]``, ``sampleWeights[15]``, vec4s) its
taps, once, when the pass is set up; nothing changes per frame. Tap 0 is the
centre, taps 1..7 step one texel to one side and 8..14 mirror them; weights are
OGRE's ``Math::gaussianDistribution(i, 0, 3)`` (a normal density of deviation
3 texels) in r, g, b with 1 in alpha.

- ``GaussianBlur`` (compositor "Gaussian Blur"): a texel is 1/min(viewport
  width, height); pass ``identifier 701`` blurs along x, ``700`` along y.
- ``HDR``: a texel is 1/width of the instance's ``rt_bloom0`` texture, and the
  side taps weigh 1.25 times the density (the bloom is brightened); ``701``
  along x, ``700`` along y. The sample's listener sets nothing for the
  luminance downsamples (990-994) and the bright pass (800): their programs
  take ``inverse_texture_size`` as an auto constant.
"""
from __future__ import annotations

import math

import numpy as np

from compositor.logic.registry import CompositorInstance, Listener, PassMaterial, register

TAPS = 15
DEVIATION = 3.0
HORIZONTAL_PASS = 701
VERTICAL_PASS = 700


def gaussian(x: float, offset: float, scale: float) -> float:
    """OGRE's ``Math::gaussianDistribution``: the normal density at ``x``, in
    single precision as OGRE's ``Real`` computes it (the last bit decides ties)."""
    f = np.float32
    nom = np.exp(-np.square(f(x) - f(offset)) / (f(2) * np.square(f(scale))))
    denom = f(scale) * np.sqrt(f(2) * f(math.pi))
    return float(f(nom / denom))


def bloom_taps(texel: float, side_gain: float = 1.0
               ) -> tuple[list[list[float]], list[list[float]], list[list[float]]]:
    """(horizontal offsets, vertical offsets, weights), 15 vec4s each."""
    horz = [[0.0, 0.0, 0.0, 0.0] for _ in range(TAPS)]
    vert = [[0.0, 0.0, 0.0, 0.0] for _ in range(TAPS)]
    f = np.float32
    g0 = gaussian(0, 0, DEVIATION)
    weights = [[g0, g0, g0, 1.0]]
    for i in range(1, 8):
        g = float(f(side_gain) * f(gaussian(i, 0, DEVIATION)))
        weights.append([g, g, g, 1.0])
        horz[i][0] = float(f(i) * f(texel))
        vert[i][1] = horz[i][0]
    for i in range(8, TAPS):
        weights.append(list(weights[i - 7]))
        horz[i][0] = -horz[i - 7][0]
        vert[i][1] = -vert[i - 7][1]
    return horz, vert, weights


class _BloomTaps(Listener):
    def __init__(self, texel: float, side_gain: float) -> None:
        self.horizontal, self.vertical, self.weights = bloom_taps(texel, side_gain)

    def notify_material_setup(self, pass_id: int, material: PassMaterial) -> None:
        if pass_id == HORIZONTAL_PASS:
            offsets = self.horizontal
        elif pass_id == VERTICAL_PASS:
            offsets = self.vertical
        else:
            return
        material.set("sampleOffsets", offsets)
        material.set("sampleWeights", self.weights)


class GaussianBlurListener(_BloomTaps):
    def __init__(self, instance: CompositorInstance) -> None:
        w, h = instance.viewport
        super().__init__(float(np.float32(1) / np.float32(min(w, h))), 1.0)


class HDRListener(_BloomTaps):
    def __init__(self, instance: CompositorInstance) -> None:
        bloom = instance.textures.get("rt_bloom0")
        if bloom is None:
            raise ValueError(f"compositor '{instance.name}' has no texture rt_bloom0, whose "
                             f"width the HDR logic's bloom taps are in texels of")
        super().__init__(float(np.float32(1) / np.float32(bloom.width)), 1.25)


register("GaussianBlur", GaussianBlurListener)
register("HDR", HDRListener)
