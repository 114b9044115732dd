// SSAOFrame.glsl: the frame number of temporal techniques (cFrameIndex, set
// every frame by compositor_logic Temporal), one declaration for every
// include that needs it (the slices' spatio-temporal noise, the half
// resolution's phase, SSAOHalfPhase.glsl).
//
// Guards: NaN, negative, Inf or huge (>= 1e9, where a float no longer
// holds whole numbers apart) frame indices read as frame 0.

#ifndef SSAO_FRAME_GLSL
#define SSAO_FRAME_GLSL

uniform float cFrameIndex;       // the frame number (compositor_logic Temporal)

float frameNumber() { return cFrameIndex > 0.0 && cFrameIndex < 1.0e9 ? floor(cFrameIndex) : 0.0; }

#endif
