#version 330 core
// SSAO/UnsharpMask/GaussianBlurY_fp: vertical half of the separable
// Gaussian blur of the depth buffer (Luft et al. 2006); see GaussianBlurXFP.
//
// What it computes: the same normalised 19 taps (SSAOGaussianBlur.glsl)
// along y over the horizontal pass's result: the 2D Gaussian of the depth,
// exactly normalised (the symmetric support makes the weights separable),
// written as one float (PF_FLOAT32_R).
//
// Guards: taps whose mirror tap is off screen get weight 0 (symmetric
// support at the borders); the horizontal pass writes only finite positive
// depths (background as the far plane), so the taps are used as read.

#include "SSAOCommon.glsl"

uniform sampler2D sBlurX;            // the horizontal pass's blurred depth

out vec4 fragColour;

#define BLUR_AXIS 1

// The horizontal pass writes a finite positive depth everywhere (the far
// plane for background): no guard per tap.
float blurInputDepth(vec2 uv) { return textureLod(sBlurX, uv, 0.0).r; }

#include "SSAOGaussianBlur.glsl"

void main()
{
    setupCamera();
    fragColour = vec4(gaussianBlur(), 0.0, 0.0, 1.0);
}
