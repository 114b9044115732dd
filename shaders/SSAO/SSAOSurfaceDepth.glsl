// SSAOSurfaceDepth.glsl: the depth half of the G-buffer's decode API
// (SSAOSurface.glsl has the rest and includes this; include after
// SSAOCommon.glsl). A shader that reads no normal includes this file alone,
// so it declares no normal sampler and its material binds (and the frame
// graph allocates) no normal surface for it. Call setupCamera() first; uv
// addresses a texel (NEAREST).

#ifndef SSAO_SURFACE_DEPTH_GLSL
#define SSAO_SURFACE_DEPTH_GLSL

uniform sampler2D sDepth;            // G-buffer surface 2: view depth -z, 0 = background

// View depth -z (world units) at uv; not validDepth() = background (0, or
// the border's 0 off screen on units with border addressing).
float gbufferViewDepth(vec2 uv) { return textureLod(sDepth, uv, 0.0).r; }

#ifdef SSAO_GBUFFER_GATHER
// gbufferViewDepth of the 2x2 texels around the texel corner uv, in
// textureGather's order ((x0, y1), (x1, y1), (x1, y0), (x0, y0)); off
// screen the border's 0 as a fetch reads it. uv is a corner of the
// G-buffer's own texel grid: a pass of the G-buffer's size only (at another
// size its taps' texels are not neighbours). Needs GL_ARB_texture_gather.
vec4 gbufferViewDepthGather(vec2 uv) { return textureGather(sDepth, uv); }
#endif

// The G-buffer's size in texels: a half-resolution pass reads the
// full-resolution G-buffer, whose texel centres are not its fragments'.
vec2 gbufferSize() { return vec2(textureSize(sDepth, 0)); }

// View-space position of the pixel uv falls in: its depth along the view
// ray through that pixel's centre (where the G-buffer was rasterised).
vec3 gbufferViewPosition(vec2 uv) { return pixelCentreRay(uv) * gbufferViewDepth(uv); }

// Distance to the eye over the far clip distance, length(p) / far (the
// OGRE sample's linear depth), rebuilt from the view depth; 0 on background.
float gbufferDistance(vec2 uv) { return length(gbufferViewPosition(uv)) / gFar; }

#endif
