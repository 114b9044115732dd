// SSAOHalfPhase.glsl: temporally upsampled half resolution (include after
// SSAOCommon.glsl and SSAOSurfaceDepth.glsl). A half-resolution pass's
// fragment (x, y) stands for the 2x2 block of full-resolution pixels
// (2x, 2y) .. (2x + 1, 2y + 1) and, at frame f, evaluates one of them
// exactly: (2x + i, 2y + j), (i, j) the frame's phase. Over 4 frames every
// pixel of every block is evaluated once, and a full-resolution temporal
// pass (HalfResTemporalFP.glsl) accumulates each pixel's own samples: the
// production way to spend a quarter of the pixels a frame without a
// quarter of the resolution.
//
// The phase follows f mod 4 in an N-rooks order, (0, 0), (1, 1), (1, 0),
// (0, 1): two consecutive frames cover both rows and both columns of the
// block, so that a moving camera, whose history is short, still sees
// samples spread over the block. All blocks share the phase (one
// uniform, no per-pixel table): the temporal pass knows from the frame
// alone which pixels got a sample.
//
// A pixel's k-th sample is taken at frame 4k + phase: halfPhaseSample()
// is that k, the frame number its spatio-temporal noise advances by, so
// that the pixel's successive samples see the slices full-resolution GTAO
// sees on its frames 0, 1, 2, ... (SSAOSlices.glsl setupSliceNoise).

#ifndef SSAO_HALF_PHASE_GLSL
#define SSAO_HALF_PHASE_GLSL

#include "SSAOFrame.glsl"

// (i, j) of frame f's phase, each 0 or 1.
vec2 halfPhaseOffset(float frame)
{
    float s = mod(frame, 4.0);
    return vec2(s > 0.5 && s < 2.5 ? 1.0 : 0.0, s > 0.5 && (s < 1.5 || s > 2.5) ? 1.0 : 0.0);
}

// The index of the sample a pixel takes at frame f (its own phase's frame).
float halfPhaseSample(float frame) { return floor(frame * 0.25); }

// The full-resolution pixel centre the half-resolution fragment at
// fragCoord evaluates this frame.
vec2 halfPhaseFragCoord(vec2 fragCoord)
{
    return 2.0 * floor(fragCoord) + halfPhaseOffset(frameNumber()) + 0.5;
}

#endif
