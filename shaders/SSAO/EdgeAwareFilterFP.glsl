#version 330 core
// SSAO/Post/EdgeAwareFilter_fp: the denoiser that suits GTAO: a spatial
// filter that stops at depth edges, after XeGTAO's (Intel, 2021), whose
// edges are depth differences relative to the pixel's own depth.
//
// What it computes: the centred 4x4 box of BoxFilterFP.glsl (5x5 taps, the
// outer ring at half weight, so that a 4x4-periodic pattern on one surface
// -- GTAO's slice rotation and step jitter -- averages out exactly), each tap
// weighted by XeGTAO's edge term
//   w_e = clamp(1.25 - dz / (k z_c), 0, 1),   k = cEdgeTolerance (0.02)
// with dz the distance of the tap's surface point from the centre's tangent
// plane (SSAOBilateral.glsl's plane distance: zero on any plane, however
// slanted) and z_c the centre's view depth. Relative to the depth, the
// edge test is scale-free: the same tolerance holds for a scene in
// millimetres and one in kilometres, near and far (the smart box filter's
// (1 + dz)^-alpha is in world units). A tap within a quarter of the
// tolerance keeps full weight, one beyond 1.25 k z_c none: GTAO's result is
// averaged on each surface and never across an edge.
//
// Guards: background centre -> its own occlusion; background, NaN or Inf
// taps and taps off screen (border 0) get weight 0; a zero or broken centre
// normal falls back to the depth difference; k NaN -> 0.02, clamped to
// [1e-4, 10]; the centre has weight 1 so the sum never vanishes; a NaN
// occlusion tap gives 1; output clamped to [0, 1].

#include "SSAOCommon.glsl"
#include "SSAOBilateral.glsl"

uniform sampler2D sOcclusion;
uniform sampler2D sNormalDepth;      // G-buffer surface 0: the centre's normal
uniform sampler2D sDepth;            // G-buffer surface 2: view depth -z (border 0)
uniform float cEdgeTolerance;        // relative depth tolerance, default 0.02

out vec4 fragColour;

void main()
{
    setupCamera();
    vec2 uv0 = gl_FragCoord.xy * gInvViewport;
    float zc = textureLod(sDepth, uv0, 0.0).r;
    float centreAO = textureLod(sOcclusion, uv0, 0.0).r;
    setupBilateral(zc, textureLod(sNormalDepth, uv0, 0.0).xyz);
    float k = clamp(isnan(cEdgeTolerance) ? 0.02 : cEdgeTolerance, 1.0e-4, 10.0);
    float invTol = 1.0 / (k * max(zc, 1.0e-30));
    float sum = 0.0;
    float wsum = 0.0;
    // tap (dx, dy) with box weight wb: the plane distance of its point, the
    // edge weight, and the tap
#define TAP(dx, dy, wb) { vec2 o = vec2(dx, dy); vec2 uv = uv0 + o * gInvViewport; \
        float zs = textureLod(sDepth, uv, 0.0).r; \
        float dz = abs(zs * (gBilateral.x + o.x * gBilateral.y + o.y * gBilateral.z) \
                       - gCentreNP); \
        float w = validDepth(zs) ? wb * clamp(1.25 - dz * invTol, 0.0, 1.0) : 0.0; \
        w = isnan(w) ? 0.0 : w; \
        sum += w * textureLod(sOcclusion, uv, 0.0).r; wsum += w; }
#define ROW(dy, wy) TAP(-2.0, dy, 0.5 * wy) TAP(-1.0, dy, wy) TAP(0.0, dy, wy) \
        TAP(1.0, dy, wy) TAP(2.0, dy, 0.5 * wy)
    ROW(-2.0, 0.5) ROW(-1.0, 1.0) ROW(0.0, 1.0) ROW(1.0, 1.0) ROW(2.0, 0.5)
#undef ROW
#undef TAP
    float ao = validDepth(zc) && wsum > 0.0 ? sum / wsum : centreAO;
    ao = saneAO(ao);
    fragColour = vec4(ao, ao, ao, 1.0);
}
