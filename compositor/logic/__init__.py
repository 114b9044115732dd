"""Compositor logic in Python: OGRE's ``CompositorLogic`` and
``CompositorInstance::Listener`` (see :mod:`compositor.logic.registry`).

Register a logic under the name a script gives in ``compositor_logic NAME``::

    from compositor import logic

    class Pulse(logic.Listener):
        def __init__(self, instance: logic.CompositorInstance) -> None:
            self.frames = 0

        def notify_material_render(self, pass_id: int, material: logic.PassMaterial) -> None:
            self.frames += 1
            material.set("strength", 0.5 + 0.5 * (self.frames % 2))

    logic.register("Pulse", Pulse)

The command line loads such a file with ``--logic FILE.py`` (or a module
name). OGRE's Compositor sample's ``HDR`` and ``GaussianBlur`` are built in
(:mod:`compositor.logic.ogre_sample`).
"""
from compositor.logic.registry import (CompositorInstance, CompositorLogic, FrameInfo,
                                       Listener, LogicError, PassMaterial, TextureInfo, get,
                                       names, register, unregister)

__all__ = ["CompositorInstance", "CompositorLogic", "FrameInfo", "Listener", "LogicError",
           "PassMaterial", "TextureInfo", "get", "names", "register", "unregister"]

from compositor.logic import ogre_sample as _ogre_sample  # noqa: E402,F401  (built-ins)
from compositor.logic import temporal as _temporal  # noqa: E402,F401  (built-ins)
