"""Textures made by code: OGRE's ``TextureManager::createManual`` for scripts.

OGRE's samples make some textures in C++ and hand them to materials (the
Compositor sample's ``HalftoneVolume``, a 3D texture, and ``DitherTex``).
Here a *generator* is a Python function registered by texture name; it is
consulted when a ``texture_unit`` names a texture that no file of the
resource group provides, and for a unit the script leaves empty when a
generated texture is *assigned* to it (as the sample's C++ does with
``getTextureUnitState("noise")->setTexture(tex)``)::

    import numpy as np
    from compositor import textures

    def stripes(request: textures.TextureRequest) -> textures.GeneratedTexture:
        pixels = np.zeros((8, 8, 1), np.uint8)
        pixels[:, ::2] = 255
        return textures.GeneratedTexture(pixels)

    textures.register("Stripes", stripes)
    textures.assign("My/Material", "noise", "Stripes")   # a unit with no texture

The built-ins (OGRE's Compositor sample) are registered on import; see
:mod:`compositor.textures.ogre_sample`.
"""
from compositor.textures.registry import (GeneratedTexture, TextureGenerator, TextureRequest,
                                          assign, assigned, generate, is_generated, names,
                                          register, unregister)

__all__ = ["GeneratedTexture", "TextureGenerator", "TextureRequest", "assign", "assigned",
           "generate", "is_generated", "names", "register", "unregister"]

from compositor.textures import ogre_sample as _ogre_sample  # noqa: E402,F401  (built-ins)
