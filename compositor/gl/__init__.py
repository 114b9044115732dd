"""The moderngl executor: a render graph made ready on a GL context, and run.

Modules, one job each:

- :mod:`.context`: standalone EGL contexts (headless, the default) and a
  glfw window's current context; GL limits; software-renderer detection.
- :mod:`.formats`: OGRE pixel formats (storage classes) to GL textures.
- :mod:`.programs`: GLSL sources by name, ``#include``, inserted
  ``#define`` s, compile/link errors mapped to file and line; a cache.
- :mod:`.textures`: image files through Pillow; samplers from texture units.
- :mod:`.autoparams`: ``param_named_auto`` values; :mod:`.uniforms` packs them.
- :mod:`.prepare`: a material pass made drawable (program, uniforms, samplers).
- :mod:`.geometry`: the full-screen triangle and scene meshes.
- :mod:`.renderstate`: a pass's render state, applied by difference.
- :mod:`.timing`: query / fenced / off timing modes (:class:`~.timing.PassTimer`).
- :mod:`.framebuffers`: slot textures leased from the pool, the output, framebuffers.
- :mod:`.passes`: pass types as plug-ins: a registry of recorders keyed by
  the pass kind, one module per type (clear, render_scene, render_quad, ...).
- :mod:`.scenedraws`: render_scene draws per scene, the MRT-mask specialisation.
- :mod:`.overrides`: ``set_param`` values; :mod:`.convention`: GL's or OGRE's v.
- :mod:`.executor`: orchestrates: the frame as a flat list of prebuilt closures.
- :mod:`.frame`, :mod:`.readback`: images, textures and stats of a frame.
- :mod:`.tracker`, :mod:`.rawgl`, :mod:`.caches`: object accounting, the few
  raw GL calls moderngl lacks, the caches graphs share.

Conventions shaders rely on (details in the module named):

- Full-screen passes draw one triangle, (-1,-1), (3,-1), (-1,3), with
  attributes ``vertex`` (vec4, clip space, xy -1..1 over the viewport, z -1),
  ``uv0`` (0..1 over the viewport, y up) and ``normal`` (the far-corner ray
  with ``quad_normals``); ``Ogre/Compositor/StdQuad_vp``
  (``shaders/Common/StdQuad_vp.glsl``) passes ``out vec2 oUv0`` (geometry).
- Meshes: ``vertex``, ``normal``, ``uv0`` (``tangent``, ``colour`` default).
- Matrices on a quad: the ones moving its vertices are the identity, the
  camera's view and projection are the camera's (autoparams).
- G-buffer specialisation: ``#define COMPOSITOR_MRT_MASK <bits>`` after
  ``#version`` for scene programs rendering into an MRT of which some
  surfaces are unused (scenedraws).
- Textures are stored bottom row first as GL does; readback flips, so
  arrays have the top row first. Image files are uploaded in file order
  (texel row y is file row y), as OGRE does (textures).
"""
