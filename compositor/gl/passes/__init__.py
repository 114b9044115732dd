"""Pass types as plug-ins: one module per pass type, each registering its
recorder with :func:`~compositor.gl.passes.registry.register`.

Importing this package registers the built-in ones.
"""
from compositor.gl.passes import (clear, compute, render_quad, render_scene,  # noqa: F401
                                  stencil)
from compositor.gl.passes.registry import (Draw, Record, Recorder, kinds, recorder_for,
                                           register, unregister)

__all__ = ["Draw", "Record", "Recorder", "kinds", "recorder_for", "register", "unregister"]
