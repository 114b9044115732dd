"""Programs for material passes that have none.

OGRE's GL3+ render system has no fixed-function pipeline: its run-time
shader system (RTSS) generates GLSL for every pass without programs, from the
pass's fixed-function state (lighting, colours, texture units, alpha
rejection) and its ``rtshader_system`` block (the ``GBuffer`` lighting stage
of OGRE 1.12's SSAO scripts). This package does the same with two templates,
``shaders/FFP/FFP_vp.glsl`` and ``FFP_fp.glsl``: a pass becomes a set of
``#define`` s and parameters (:func:`generate`), so each combination of
states is one program text, compiled once by the executor's program cache.

What it does not emulate is an :class:`Unsupported` naming the property at
its script line.
"""
from compositor.ffp.programs import (FFP_GROUP, FfpPrograms, Unsupported, anim_frames, generate,
                                     shader_group)

__all__ = ["FFP_GROUP", "FfpPrograms", "Unsupported", "anim_frames", "generate", "shader_group"]
