#version 330 core
// SSAO/Post/EdgeAwareFilterSeparable_fp: EdgeAwareFilterFP.glsl's filter as
// two 1D passes (cDirection (1, 0), then (0, 1)), for its cost: the 2D
// filter read 25 taps x (depth, RGBA32F normal, occlusion) = 75 fetches a
// pixel, about 12 ms of GTAO's 39 ms frame (CPU time, Cornell 400x300; it
// reads 36 gathers now, see its header); two passes of 5 taps read 30 and
// write one float more. A row has no 2x2 quads to gather (a gather of 2
// used texels is dearer than a fetch of each), so the taps are fetched.
//
// What it computes, per pass: the 5 taps along cDirection with box weights
// (1/2, 1, 1, 1, 1/2) -- the two passes' product is the 2D filter's 5x5
// box with the outer ring at half weight and its corners at a quarter, so a
// 4x4-periodic pattern on one surface still averages out exactly -- each tap
// weighted by the 2D filter's edges against the pass's centre:
//   w_e = clamp(1.25 - dz / (k z_c), 0, 1)    (plane distance, k = cEdgeTolerance)
//   w_n = clamp(1.25 - (1 - n_c . n_s) / t, 0, 1)   (t = cNormalTolerance; 0: off)
//   w_r = clamp(1.25 - |p_s - p_c| / (q r), 0, 1)   (q = cRadiusTolerance; 0: off)
// and, with cGradientCorrection, the taps' weighted least-squares line
// a + b x read at the centre where an edge cuts the row (on a whole row it
// is the mean, so the pattern still cancels), kept within the taps' range.
// On a surface with no edge within 2 pixels the result equals the 2D
// filter's (the weights factor); across edges a diagonal tap is reached
// through the pixel beside the centre in the second pass, so its weight is
// the product of two edge tests, not one. The radius edge (the 2D filter's,
// r from the techniques' sample-length uniforms) is a distance, which does
// not factor: where the whole window lies within q r / 4 of the centre
// (full weight in both forms) the two are equal; where the window spans a
// large share of r -- walls at a grazing angle -- a diagonal tap's weight
// is the product of two 1D radius tests, not its own distance's.
//
// cRatioOfSums, as EdgeAwareFilterFP.glsl's (compiled in with
// SSAO_RATIO_OF_SUMS=1, RatioOfSums.material): the horizontal pass weights its
// taps by the occlusion's .g and writes, in its own .g (cOpenOutput 1), the
// row's open weight per unit of edge weight, sum w g / sum w; the vertical
// pass weighting its taps by that forms the ratio of the window's sums with
// this filter's own weights (its rows texture needs two channels:
// SSAO/Post/EdgeAwareFilter/Separable/RatioOfSums). On one-channel textures
// both passes weigh every tap 1: the sample's filter, to the compiler's rounding.
//
// Speed: the stored normals are compared unnormalised, with one
// inversesqrt for the decode's and the edge's two (as the 2D filter):
// the pass 0.89-0.92x its time before, pixels within 1e-6
// (tests/shaders/bench_edge_filter_costs.py --separable, CPU time).
//
// Guards: as EdgeAwareFilterFP.glsl: background centre -> its own
// occlusion; background, NaN or Inf taps and taps off screen (border 0)
// get weight 0; a zero or broken centre normal drops the normal test (and
// falls back to the depth difference for the plane distance); k NaN ->
// 0.02, clamped to [1e-4, 10]; a line too thin to fit (a determinant below
// 1e-3 of its scale) keeps the mean; q NaN or <= 0, or a radius that is
// zero, NaN or Inf -> no radius edge (q clamped to 1e6); a NaN occlusion
// tap gives 1; output clamped to [0, 1].

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#include "SSAOBilateral.glsl"
#include "SSAOEdgeAware.glsl"

uniform sampler2D sOcclusion;
uniform vec2 cDirection;             // (1, 0): the horizontal pass, (0, 1): the vertical
uniform float cEdgeTolerance;        // relative depth tolerance, default 0.02
uniform float cGradientCorrection;   // 0: the weighted mean, 1: the local linear fit
uniform float cNormalTolerance;      // 1 - cos of the normal edge, 0.1; 0: no normal test
uniform float cRadiusTolerance;      // of r: the world-distance edge, 0.5; 0: none
uniform float cRatioOfSums;          // with SSAO_RATIO_OF_SUMS, 1: taps weighted by the occlusion's .g
uniform float cOpenOutput;           // with SSAO_RATIO_OF_SUMS, 1: the open weight in .g (horizontal pass)

out vec4 fragColour;

void main()
{
    setupCamera();
    vec2 uv0 = gl_FragCoord.xy * gInvViewport;
    float zc = gbufferViewDepth(uv0);
    vec2 centreOcc = textureLod(sOcclusion, uv0, 0.0).rg;
    float centreAO = centreOcc.x;
    bool ros = ratioOfSums(cRatioOfSums, centreOcc.y);
    float esum = 0.0;                // the edge weights alone, for the open weight written
    vec3 ncRaw = gbufferNormal(uv0);
    setupBilateral(zc, ncRaw);
    EdgeCentre ec = edgeCentre(zc, ncRaw, cNormalTolerance, cRadiusTolerance, cEdgeTolerance);
    vec3 nc = ec.nc, pc = ec.pc;
    bool useNormals = ec.useNormals, useRadius = ec.useRadius;
    float invNTol = ec.invNTol, invQR = ec.invQR, invTol = ec.invTol;
    vec2 dir = cDirection;
    float sum = 0.0, wsum = 0.0, mx = 0.0, mxx = 0.0, ax = 0.0;
    float lo = 1.0e30, hi = -1.0e30;
    // tap t along dir with box weight wb; the normal and radius terms are
    // selects (not branches) with a factor of 1 where they are off
#define TAP(t, wb) { vec2 o = dir * (t); vec2 uv = uv0 + o * gInvViewport; \
        float zs = gbufferViewDepth(uv); \
        float dz = abs(zs * (gBilateral.x + o.x * gBilateral.y + o.y * gBilateral.z) \
                       - gCentreNP); \
        float w = validDepth(zs) ? wb * clamp(1.25 - dz * invTol, 0.0, 1.0) : 0.0; \
        vec3 ns = gbufferNormalUnnormalised(uv); \
        float n2 = dot(ns, ns); \
        float wn = clamp(1.25 - (1.0 - dot(nc, ns) * inversesqrt(n2)) * invNTol, 0.0, 1.0); \
        w *= (useNormals && n2 > 0.1 && !isnan(wn)) ? wn : 1.0; \
        float wr = clamp(1.25 - length(viewRay(gl_FragCoord.xy + o) * zs - pc) * invQR, \
                         0.0, 1.0); \
        w *= useRadius ? (isnan(wr) ? 0.0 : wr) : 1.0; \
        w = isnan(w) ? 0.0 : w; \
        vec2 ag = textureLod(sOcclusion, uv, 0.0).rg; float a = ag.x; \
        esum += w; w *= OPEN_WEIGHT(ag.y); \
        a = isnan(a) ? 1.0 : a; \
        sum += w * a; wsum += w; mx += w * (t); mxx += w * (t) * (t); ax += w * a * (t); \
        lo = w > 0.0 ? min(lo, a) : lo; hi = w > 0.0 ? max(hi, a) : hi; }
    TAP(-2.0, 0.5) TAP(-1.0, 1.0) TAP(0.0, 1.0) TAP(1.0, 1.0) TAP(2.0, 0.5)
#undef TAP
    bool ok = validDepth(zc) && wsum > 0.0;
    float ao = ok ? sum / wsum : centreAO;
    // the line through the taps read at x = 0 (Cramer's rule on the 2x2
    // normal equations); on a whole row mx = 0 and it is the mean
    float gc = clamp(isnan(cGradientCorrection) ? 0.0 : cGradientCorrection, 0.0, 1.0);
    float det = wsum * mxx - mx * mx;
    float fit = (sum * mxx - ax * mx) / det;
    bool fits = ok && det > 1.0e-3 * wsum * mxx && mxx > 0.0 && !isnan(fit) && !isinf(fit);
    ao = fits ? mix(ao, clamp(fit, lo, hi), gc) : ao;
    ao = saneAO(ao);
    // .g: the taps' open weight per unit of edge weight, so that a vertical
    // pass weighting its taps by it forms the ratio of the sums over the
    // window with this filter's own weights (sum over rows of w_y / W_y times
    // each row's sums, W_y = the row's edge weights); 0 without the option.
    // The vertical pass writes the filters' (A, A, A, 1).
#if SSAO_RATIO_OF_SUMS
    float open = ros && esum > 0.0 ? wsum / esum : 0.0;
    open = isnan(open) || isinf(open) ? 0.0 : open;
    fragColour = vec4(ao, cOpenOutput > 0.5 ? open : ao, ao, 1.0);
#else
    fragColour = vec4(ao, ao, ao, 1.0);
#endif
}
