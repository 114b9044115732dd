#version 330 core
// SSAO/BackgroundMask_fp: marks the geometry in the target's depth buffer,
// so that the next full-screen pass of the target runs on geometry only.
//
// What it computes: colour 1 everywhere (accessibility 1: what a technique
// writes for background, and so what background keeps), and a depth of 1
// where G-buffer surface 2 holds geometry, 0 where it holds background. A
// full-screen quad is drawn at depth 0 (OGRE's quad, in front of
// everything), so a following quad with `depth_func less` passes where the
// mask is 1 and fails where it is 0: the rasteriser's early depth test
// rejects background before the fragment shader runs. On llvmpipe this is
// the only way to skip work: a shader's own return or discard still pays
// for the whole shader on every pixel of an 8-pixel group (measured: a pass
// with half its pixels failing the depth test takes 0.58x the time; with
// half of them returning early, 0.93x).
//
// Guards: NaN, Inf or non-positive depth is background (nothing to compute:
// the technique writes 1 there anyway).
//
// With SSAO_HALF_PHASE (a half-resolution target of temporally upsampled
// half resolution, SSAOHalfPhase.glsl) the mask is that of the
// full-resolution pixel the technique evaluates this frame: the block's
// texel the plain fetch reads is another pixel, background or not.

#include "SSAOCommon.glsl"
#include "SSAOSurfaceDepth.glsl"
#ifdef SSAO_HALF_PHASE
// the mask of the full-resolution pixel the technique evaluates this frame
#include "SSAOHalfPhase.glsl"
#endif

out vec4 fragColour;

void main()
{
#ifdef SSAO_HALF_PHASE
    float z = gbufferViewDepth(halfPhaseFragCoord(gl_FragCoord.xy) / gbufferSize());
#else
    float z = gbufferViewDepth(gl_FragCoord.xy * cViewportSize.zw);
#endif
    fragColour = vec4(1.0);
    gl_FragDepth = (z > 0.0 && z < 1.0e30) ? 1.0 : 0.0;
}
