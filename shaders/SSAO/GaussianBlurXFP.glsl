#version 330 core
// SSAO/UnsharpMask/GaussianBlurX_fp: horizontal half of the separable
// Gaussian blur of the depth buffer for unsharp masking (Luft, Colditz and
// Deussen, "Image Enhancement by Unsharp Masking the Depth Buffer",
// SIGGRAPH 2006); the vertical half runs in UnsharpMaskFP.glsl, which uses
// it where it computes it (see there for the whole technique).
//
// What it computes: the normalised 19-tap Gaussian (SSAOGaussianBlur.glsl)
// along x of the view depth z = -p.z of surface 2 (the paper's linear depth
// buffer), written as one float (PF_FLOAT32_R). Background pixels (z == 0,
// no geometry) count as the far plane, as in a depth buffer, instead of
// pulling the blur towards 0.
//
// Guards: taps whose mirror tap is off screen get weight 0 (the support
// stays symmetric at the borders); NaN / Inf / background depth is read as
// the far plane, so the output is always finite; kernel width bias clamped
// to [0, 16] (0 = all taps on the pixel: no blur, no darkening).

#include "SSAOCommon.glsl"
#include "SSAOSurfaceDepth.glsl"

out vec4 fragColour;

#define BLUR_AXIS 0

float blurInputDepth(vec2 uv)
{
    float z = gbufferViewDepth(uv);
    return validDepth(z) ? z : gFar;
}

#include "SSAOGaussianBlur.glsl"

void main()
{
    setupCamera();
    fragColour = vec4(gaussianBlur(), 0.0, 0.0, 1.0);
}
