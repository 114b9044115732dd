#version 330 core
// SSAO/Post/CrossBilateralFilter (X and Y passes): a separable cross (joint)
// bilateral filter of the occlusion, after Tomasi and Manduchi, "Bilateral
// Filtering for Gray and Color Images", ICCV 1998, with the range term taken
// from the G-buffer instead of the filtered image (the "cross" part), as the
// seed's section 4 uses it.
//
// What it computes, along cDirection ((1, 0) for X, (0, 1) for Y):
//   A'(c) = sum_k w_s(k) w_p(k) A(c + k) / sum_k w_s(k) w_p(k),  k = -6..6
// (kernel width 13), with the spatial Gaussian w_s = exp(-k^2 / (2 sigma^2)),
// sigma = cSpatialSigma pixels (default 3), and the seed's photometric weight
//   w_p = 1 / (1 + dz)^alpha,   alpha = cPhotometricExponent (default 10)
// where dz (world units) is the distance of the tap's surface point from the
// centre's tangent plane, |n_c . (p_s - p_c)| (SSAOBilateral.glsl): zero on
// any plane, however slanted, and the depth step at an edge seen face on.
// Define SSAO_FILTER_DEPTH_DIFFERENCE for the plain |z_s - z_c| instead,
// SSAO_CBF_RADIUS (3 to 6, default 6) for a kernel of 2 r + 1 taps
// (SSAO/Post/CrossBilateralFilter7: r = 3, sigma 2).
// Run X then Y: the pair is the usual separable approximation of the 2D
// bilateral (exact for the spatial part, approximate for the range part).
// The 4x4 interleaving pattern on a plane is attenuated to 0.7% of its
// amplitude at frequency 1/4 and 1.2% at 1/2 by the 13 taps at sigma = 3 (an
// untruncated Gaussian's 1e-5 is cut short by the truncation); the 7-tap
// kernel at sigma 2 leaves 4.6% and 4.3%.
//
// Depths are G-buffer surface 2's (one float per tap), the centre's normal
// surface 0's. Speed (llvmpipe): 13 taps written out, each two R32F fetches,
// one fastLog2 and one fastExp2 (spatial and photometric weight folded),
// no branch.
//
// Guards: background centre -> its own value; background, NaN or Inf taps
// get weight 0, and so do taps outside the viewport (the depth's border
// reads 0; no branches); a tap whose weight is not a number gets weight 0; a NaN accessibility tap makes the result 1 (the
// techniques never write NaN); a zero or broken centre normal falls back to
// the depth difference; alpha clamped to [0, 64], sigma to [0.25, 64]
// (0 = unset -> 3); the centre tap has weight 1, so the sum never vanishes;
// output clamped to [0, 1].

#ifndef SSAO_CBF_RADIUS
#define SSAO_CBF_RADIUS 6
#endif

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#include "SSAOBilateral.glsl"

uniform sampler2D sAccessibility;    // occlusion (X pass) or the X pass's result (Y pass)
uniform vec2 cDirection;             // (1, 0) or (0, 1)
uniform float cSpatialSigma;         // pixels, default 3

out vec4 fragColour;

void main()
{
    setupCamera();
    vec2 uv0 = gl_FragCoord.xy * gInvViewport;
    float zc = gbufferViewDepth(uv0);
    float centreAO = textureLod(sAccessibility, uv0, 0.0).r;
    setupBilateral(zc, gbufferNormal(uv0));
    vec2 dir = abs(cDirection.y) > abs(cDirection.x) ? vec2(0.0, 1.0) : vec2(1.0, 0.0);
    float sigma = cSpatialSigma > 0.0 ? clamp(cSpatialSigma, 0.25, 64.0) : 3.0;
    // exp(-k^2 / (2 sigma^2)) = exp2(k^2 * spatial)
    float spatial = -1.44269504 / (2.0 * sigma * sigma);
    vec2 stepUv = dir * gInvViewport;
    float sum = 0.0;
    float wsum = 0.0;
#define TAP(k) { vec2 o = dir * k; vec2 uv = uv0 + k * stepUv; \
        float w = fastExp2(k * k * spatial + logPhotometric(o, gbufferViewDepth(uv))); \
        sum += w * textureLod(sAccessibility, uv, 0.0).r; wsum += w; }
    // in the order of the full kernel whatever the radius, so that the
    // default sums as it always has
#if SSAO_CBF_RADIUS >= 6
    TAP(-6.0)
#endif
#if SSAO_CBF_RADIUS >= 5
    TAP(-5.0)
#endif
#if SSAO_CBF_RADIUS >= 4
    TAP(-4.0)
#endif
    TAP(-3.0) TAP(-2.0) TAP(-1.0) TAP(0.0) TAP(1.0) TAP(2.0) TAP(3.0)
#if SSAO_CBF_RADIUS >= 4
    TAP(4.0)
#endif
#if SSAO_CBF_RADIUS >= 5
    TAP(5.0)
#endif
#if SSAO_CBF_RADIUS >= 6
    TAP(6.0)
#endif
#undef TAP
    // the centre tap has weight 1 when the centre is a surface
    float ao = validDepth(zc) ? sum / wsum : centreAO;
    ao = saneAO(ao);
    fragColour = vec4(ao, ao, ao, 1.0);
}
