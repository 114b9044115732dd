#version 330 core
// SSAO/Post/SmartBoxFilter_fp: the depth-aware 4x4 box filter (seed
// section 4, "smart box filter").
//
// What it computes: the centred 4x4 box of BoxFilterFP.glsl (5x5 taps,
// edge taps at half weight, so a 4x4-periodic pattern on one surface is
// removed), each tap also weighted by a photometric term so that the filter
// does not blur across depth discontinuities:
//   w = w_box * (1 + dz)^(-alpha),  alpha = cPhotometricExponent (default 10)
// dz (world units) is the distance of the tap's surface point from the
// centre's tangent plane, |n_c . (p_s - p_c)| (SSAOBilateral.glsl): zero on
// any plane, however slanted (a plain depth difference grows along slanted
// walls and stops the filter there), and the depth step at an edge seen face
// on. Define SSAO_FILTER_DEPTH_DIFFERENCE to use |z_s - z_c| instead (the
// seed's form). Depths are G-buffer surface 2's, the centre's normal surface
// 0's; both weights are folded into one fastExp2 per tap.
//
// Guards: background centre -> its own occlusion; background, NaN or Inf
// taps get weight 0, and so do taps outside the viewport (the depth's
// border reads 0; no branches); a tap whose weight is not a number gets
// weight 0; a NaN occlusion tap makes the result 1 (the
// techniques never write NaN); a zero or broken centre normal falls back to
// the depth difference; alpha clamped to [0, 64]; the centre has weight 1,
// so the sum never vanishes; output clamped to [0, 1].

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#include "SSAOBilateral.glsl"

uniform sampler2D sOcclusion;

out vec4 fragColour;

void main()
{
    setupCamera();
    vec2 uv0 = gl_FragCoord.xy * gInvViewport;
    float zc = gbufferViewDepth(uv0);
    float centreAO = textureLod(sOcclusion, uv0, 0.0).r;
    setupBilateral(zc, gbufferNormal(uv0));
    float sum = 0.0;
    float wsum = 0.0;
    // tap (dx, dy): box weight (1/2 at the ends, as log2) times the
    // photometric weight, one fastExp2
#define TAP(dx, dy, lbox) { vec2 o = vec2(dx, dy); vec2 uv = uv0 + o * gInvViewport; \
        float w = fastExp2(lbox + logPhotometric(o, gbufferViewDepth(uv))); \
        sum += w * textureLod(sOcclusion, uv, 0.0).r; wsum += w; }
#define ROW(dy, ly) TAP(-2.0, dy, ly - 1.0) TAP(-1.0, dy, ly) TAP(0.0, dy, ly) \
        TAP(1.0, dy, ly) TAP(2.0, dy, ly - 1.0)
    ROW(-2.0, -1.0) ROW(-1.0, 0.0) ROW(0.0, 0.0) ROW(1.0, 0.0) ROW(2.0, -1.0)
#undef ROW
#undef TAP
    // the centre tap has weight 1 when the centre is a surface
    float ao = validDepth(zc) ? sum / wsum : centreAO;
    ao = saneAO(ao);
    fragColour = vec4(ao, ao, ao, 1.0);
}
