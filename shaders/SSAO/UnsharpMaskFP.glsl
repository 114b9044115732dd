#version 330 core
// SSAO/UnsharpMask_fp: depth darkening by unsharp masking the depth buffer,
// after Luft, Colditz and Deussen, "Image Enhancement by Unsharp Masking the
// Depth Buffer", SIGGRAPH 2006.
//
// What it computes: the spatial importance function dD = G*D - D, the
// difference between the Gaussian-blurred depth (19 x 19 taps, separable:
// GaussianBlurXFP.glsl blurs along x, this pass along y,
// SSAOGaussianBlur.glsl) and the depth itself. Where dD < 0 the pixel lies
// behind its neighbourhood (behind the silhouette of a closer object, in a
// concave corner): the paper's depth darkening
//   A = 1 + lambda * min(dD, 0)
// darkens it; dD > 0 (in front of the neighbourhood) is left alone.
// D is the view-space depth z = -p.z of surface 2 (a plane's z is
// 1 / (affine function of the pixel), convex, so a plane's blur never lies
// in front of it and a plane is never darkened; the Euclidean distance is
// not convex everywhere). dD is measured relative to the pixel's depth,
// dD = (G*D - D) / D, so the look depends neither on the far clip distance
// nor on the scene's scale; lambda = cLambda (0..10, default 5).
// Not an ambient-occlusion estimate: a drop shadow from depth discontinuities
// (seed 5.1), with false occlusion from distant occluders.
//
// Speed (llvmpipe): the vertical half of the blur runs here, in the pass
// that needs its result, instead of in a pass of its own that writes it to
// a texture for this one to read: the same sums, one full-screen pass (and
// one texture) fewer. The linear-sampling trick (two taps in one bilinear
// fetch) does not pay on llvmpipe: 10 bilinear R32F fetches cost more than
// 19 nearest ones (tests/shaders/bench_fetch_costs.py, docs/ssao.md).
//
// Guards: background / NaN / Inf depth -> 1; a blur that is not a positive
// finite depth -> 1; |dD| below the depth precision (SSAO_DEPTH_EPSILON)
// counts as 0; lambda NaN -> 0; output clamped to [0, 1]. The blur's own
// guards are SSAOGaussianBlur.glsl's; the horizontal pass writes a finite
// positive depth everywhere (the far plane for background), so its taps are
// used as read.

#include "SSAOCommon.glsl"
#include "SSAOSurfaceDepth.glsl"

uniform sampler2D sBlurX;            // the horizontal pass's blurred depth (one float)
uniform float cLambda;               // 0..10, default 5

out vec4 fragColour;

#define BLUR_AXIS 1

float blurInputDepth(vec2 uv) { return textureLod(sBlurX, uv, 0.0).r; }

#include "SSAOGaussianBlur.glsl"

void main()
{
    setupCamera();
    vec2 uv = gl_FragCoord.xy * gInvViewport;
    float z = gbufferViewDepth(uv);
    float blurred = gaussianBlur();
    float lambda = isnan(cLambda) ? 0.0 : cLambda;
    // relative difference, less the float rounding of a 19x19 weighted sum,
    // so that a flat neighbourhood reads exactly 0
    float dD = (blurred - z) / z + SSAO_DEPTH_EPSILON;
    float ao = (validDepth(z) && validDepth(blurred)) ? 1.0 + lambda * min(dD, 0.0) : 1.0;
    ao = saneAO(ao);
    fragColour = vec4(ao, ao, ao, 1.0);
}
