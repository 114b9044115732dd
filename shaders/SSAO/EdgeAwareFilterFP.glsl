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
// cGradientCorrection (beyond XeGTAO; 0 = off, the material's 1): the
// local linear fit in place of the mean where an edge cuts the window
// (below). cNormalTolerance t (beyond XeGTAO; 0 = off, the material's
// 0.1): an edge where the stored normal turns,
//   w_n = clamp(1.25 - (1 - n_c . n_s) / t, 0, 1).
// The plane distance alone lets a crease through: within 2 pixels of the
// line where two planes meet, the other plane's taps lie close to the
// centre's tangent plane, and the filter averages the floor's dark crease
// pixels with the wall's (GTAO 16x32 on the Cornell box: +0.12 too light
// on the crease pixel, -0.06 beside it, against +-0.02 unfiltered). The
// normal edge alone is worse (the cut window's one-sided mean is too light
// at a crease: GTAO 2x8, Cornell box, r = 1, 400x300: 31.03 dB against
// 31.58); with the correction it is better everywhere measured: GTAO 2x8
// against the reference (400x300, 256 rays) on the Cornell box +0.81,
// +0.65, +0.16 dB at r = 0.5, 1, 2 and on the nave +0.59, +0.65, +0.40;
// t from 0.05 to 0.2 within 0.02 dB. The taps' normals are read as well.
//
// cRadiusTolerance q (beyond XeGTAO; 0 = off, the material's 0.5): an edge
// where the tap's surface point lies far from the centre's in world
// units, relative to the AO radius r (the techniques' own, from the same
// sample-length uniforms):
//   w_r = clamp(1.25 - |p_s - p_c| / (q r), 0, 1).
// Occlusion varies over the scale of r in the world, not over pixels: on a
// wall seen at a grazing angle a pixel spans a large share of r, and the
// profile across a crease there falls from 1 to 0.5 within 2 pixels (the
// Cornell box at r = 0.5, 400x300: 1.0, 0.93, 0.53 on the ceiling's last
// three rows before the back wall). The 5x5 window then mixes occlusion
// that differs by up to 0.4, and even the linear fit reads such a convex
// profile 0.13 too dark. The plane and normal edges let those taps through
// (same plane, same normal); their distance in units of r does not. On a
// wall seen face on the window spans far less than q r, and the box and
// its tile cancellation are untouched. Measured against the reference
// (400x300, 256 rays; tools/ao_gap_points.py, README issue 13): GTAO 8x16
// on the Cornell box +1.19, +0.26, -0.04 dB at r = 0.5, 1, 2 and on the
// nave +0.25, +0.12, +0.01; q from 0.35 to 1 within 0.3 dB of 0.5.
//
// cRatioOfSums (compiled in with SSAO_RATIO_OF_SUMS=1, RatioOfSums.material;
// 0 = off, its material's 1; nothing changes on a one-channel occlusion,
// which reads .g = 0 at the centre): each tap weighted by its occlusion's .g,
// GTAO's open visibility (GTAOFP.glsl's output, kept where the texture has
// two channels: SSAO/GTAO/EdgeAwareFilter/RatioOfSums), so that the filter
// forms sum w vis / sum w open over its taps' slices, not the mean of their
// ratios. With one slice a pixel a ratio is one direction's, and its open
// visibility varies with the direction on a slanted surface: the mean of
// ratios weighs a direction that sees little of the hemisphere as much as
// one that sees most of it. Measured against the reference (400x300, 256
// rays, docs/ssao.md "Slices or steps"): GTAO 1 x 8 to 1 x 16 +0.3 to +2.1
// dB on the Cornell box, 0.0 to +0.2 on the nave; at 2 slices within 0.16
// dB (the weight's variation with the slice angle is an even harmonic, which
// two slices a quarter turn apart cancel to first order), at 4 the same to
// 0.01 dB. With one slice the gradient correction costs 0.04 to 1.6 dB
// (a plane fitted to one-sided taps of one direction each extrapolates
// their spread): cGradientCorrection 0 there.
//
// Speed (llvmpipe; tests/shaders/bench_edge_filter_costs.py, CPU time,
// 400x300, GTAO 2x8): the pass 0.71-0.74x its time as 75 fetches a pixel,
// at the same picture (tests/shaders/test_ssao_edge_filter_golden.py: every
// pixel within 1e-6 of it; up to 9.5e-7 measured on the nave, through the
// gradient fit's rounding). The window is read as 9 quads of 2x2 texels,
// each one gather of depth, occlusion and the normal's two channels (36
// gathers; a gather of 4 used texels costs less than 2 fetches here), the
// centre's values from its quad; the stored normals are compared
// unnormalised, with one inversesqrt where the decode and the edge took one
// each (the decode's point has length 1/sqrt(3) to 1, never 0, so the
// broken normal is still told by its length). On a target of another size
// than the G-buffer's the taps' texels are not neighbours: there the
// G-buffer is fetched (SSAO_EDGE_FILTER_FETCH, SSAO/Post/EdgeAwareFilter/
// AnySize). What it costs now, by ablation: the centre, setup and write
// 0.16 of the pass, the taps' gathers and decode 0.53 (the normal's 0.38:
// nearly all the normal edge's cost), the fit's sums and range 0.11, the
// radius edge 0.07, the plane distance 0.04, the NaN guards nothing
// measurable. Measured and not kept: the radius edge from
// (z_s - z_c) r_c + z_s (o g, 0), shorter and more exact, moved pixels by
// more than 1e-6 (a grazing wall at r = 0.5) for no time; the fit's moments
// from per-column and per-row sums (0.97x) moved a nave pixel by 1.01e-6.
//
// Guards: background centre -> its own occlusion; background, NaN or Inf
// taps and taps off screen (border 0) get weight 0; a zero or broken centre
// normal falls back to the depth difference; k NaN -> 0.02, clamped to
// [1e-4, 10]; q NaN or <= 0, or a radius that is zero, NaN or Inf -> no
// radius edge (q clamped to 1e6); the centre has weight 1 so the sum
// never vanishes (with cRatioOfSums its open weight, which must be
// positive and finite, else no tap is weighted by it); a tap's open weight
// NaN, Inf or <= 0 -> weight 0; a NaN occlusion tap gives 1; output
// clamped to [0, 1].

// the G-buffer and occlusion read as 2x2 gathers (core from GLSL 4.00)
#extension GL_ARB_texture_gather : require
#extension GL_ARB_gpu_shader5 : require
#define SSAO_GBUFFER_GATHER
// 1: the G-buffer's taps fetched, not gathered, for a target of another size
// than the G-buffer's (SSAO/Post/EdgeAwareFilter/AnySize, at half resolution),
// where a tap's texel and its neighbour's are not neighbours
#ifndef SSAO_EDGE_FILTER_FETCH
#define SSAO_EDGE_FILTER_FETCH 0
#endif

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#include "SSAOBilateral.glsl"
#include "SSAOEdgeAware.glsl"

uniform sampler2D sOcclusion;
uniform float cEdgeTolerance;        // relative depth tolerance, default 0.02
uniform float cGradientCorrection;   // 0: the weighted mean, 1: the local linear fit (the material's)
uniform float cNormalTolerance;      // 1 - cos of the normal edge, 0.1; 0: no normal test
uniform float cRadiusTolerance;      // of r: the world-distance edge, 0.5; 0: none
uniform float cRatioOfSums;          // with SSAO_RATIO_OF_SUMS, 1: taps weighted by the occlusion's .g

out vec4 fragColour;

void main()
{
    setupCamera();
    // The 5x5 window as 2x2 quads of texels (x0, y0) .. (x0 + 1, y0 + 1),
    // each one gather of depth, occlusion and the normal's two channels at
    // the texels' shared corner: 9 x 4 gathers for 75 fetches, the same
    // texels (NEAREST, border and clamp addressing as a fetch reads them).
    // Components in textureGather's order: (x0, y0 + 1), (x0 + 1, y0 + 1),
    // (x0 + 1, y0), (x0, y0). The fetching form reads the G-buffer's texels
    // at the taps' own uv, as the filter did before its gathers.
    vec2 uv0 = gl_FragCoord.xy * gInvViewport;
    // the corner of the quad's texels
#define CORNER(x0, y0) ((gl_FragCoord.xy + vec2(x0 + 0.5, y0 + 0.5)) * gInvViewport)
#if SSAO_EDGE_FILTER_FETCH
#define GBUFFER_QUAD(x0, y0, z4, n4) vec4 z4; mat4x3 n4; { \
        vec2 t00 = uv0 + vec2(x0, y0) * gInvViewport; \
        vec2 t10 = uv0 + vec2(x0 + 1.0, y0) * gInvViewport; \
        vec2 t01 = uv0 + vec2(x0, y0 + 1.0) * gInvViewport; \
        vec2 t11 = uv0 + vec2(x0 + 1.0, y0 + 1.0) * gInvViewport; \
        z4 = vec4(gbufferViewDepth(t01), gbufferViewDepth(t11), gbufferViewDepth(t10), \
                  gbufferViewDepth(t00)); \
        n4 = mat4x3(gbufferNormalUnnormalised(t01), gbufferNormalUnnormalised(t11), \
                    gbufferNormalUnnormalised(t10), gbufferNormalUnnormalised(t00)); }
#else
#define GBUFFER_QUAD(x0, y0, z4, n4) vec4 z4 = gbufferViewDepthGather(CORNER(x0, y0)); \
        mat4x3 n4 = gbufferNormalsGather(CORNER(x0, y0));
#endif
#define GATHER(x0, y0) GBUFFER_QUAD(x0, y0, z4, n4) \
        vec4 a4 = textureGather(sOcclusion, CORNER(x0, y0)); \
        vec4 g4 = OPEN_GATHER(CORNER(x0, y0));
    // the centre is texel (0, 0) of the quad at offset (0, 0): its values
    // are those the centre's own fetches would read
    GBUFFER_QUAD(0.0, 0.0, zc4, nc4)
    vec4 ac4 = textureGather(sOcclusion, CORNER(0.0, 0.0));
    vec4 gc4 = OPEN_GATHER(CORNER(0.0, 0.0));
    float zc = zc4.w;
    float centreAO = ac4.w;
    bool ros = ratioOfSums(cRatioOfSums, gc4.w);
    // gbufferNormal's unit normal (zero where the stored pair is broken)
    float mc2 = dot(nc4[3], nc4[3]);
    vec3 ncRaw = mc2 > 0.0 ? nc4[3] * inversesqrt(mc2) : vec3(0.0);
    setupBilateral(zc, ncRaw);
    EdgeCentre ec = edgeCentre(zc, ncRaw, cNormalTolerance, cRadiusTolerance, cEdgeTolerance);
    vec3 nc = ec.nc, pc = ec.pc;
    bool useNormals = ec.useNormals, useRadius = ec.useRadius;
    float invNTol = ec.invNTol, invQR = ec.invQR, invTol = ec.invTol;
    float sum = 0.0;
    float wsum = 0.0;
    // first and second moments of the taps' offsets, and of the occlusion
    // times the offsets: the weighted least-squares plane a + b x + c y
    float mx = 0.0, my = 0.0, mxx = 0.0, myy = 0.0, mxy = 0.0, ax = 0.0, ay = 0.0;
    float lo = 1.0e30, hi = -1.0e30;
    // tap (dx, dy): its depth zs, unnormalised normal ns and occlusion a
    // (from the quads' gathers below); the box weight folds to a constant
#define TAP(dx, dy, zs, ns, a, g) { const vec2 o = vec2(dx, dy); \
        float wb = (abs(o.x) > 1.5 ? 0.5 : 1.0) * (abs(o.y) > 1.5 ? 0.5 : 1.0); \
        float dz = abs(zs * (gBilateral.x + o.x * gBilateral.y + o.y * gBilateral.z) \
                       - gCentreNP); \
        float w = validDepth(zs) ? wb * clamp(1.25 - dz * invTol, 0.0, 1.0) : 0.0; \
        w = isnan(w) ? 0.0 : w; \
        if (useRadius) { float wr = clamp(1.25 - length(viewRay(gl_FragCoord.xy + o) * zs - pc) \
                                          * invQR, 0.0, 1.0); \
            w *= isnan(wr) ? 0.0 : wr; } \
        if (useNormals) { float n2 = dot(ns, ns); \
            float wn = clamp(1.25 - (1.0 - dot(nc, ns) * inversesqrt(n2)) * invNTol, 0.0, 1.0); \
            w *= (n2 > 0.1 && !isnan(wn)) ? wn : 1.0; } \
        w *= OPEN_WEIGHT(g); \
        sum += w * a; wsum += w; \
        mx += w * o.x; my += w * o.y; mxx += w * o.x * o.x; myy += w * o.y * o.y; \
        mxy += w * o.x * o.y; ax += w * a * o.x; ay += w * a * o.y; \
        lo = w > 0.0 ? min(lo, a) : lo; hi = w > 0.0 ? max(hi, a) : hi; }
#define LL(x0, y0) TAP(x0, y0, z4.w, n4[3], a4.w, g4.w)
#define LR(x0, y0) TAP(x0 + 1.0, y0, z4.z, n4[2], a4.z, g4.z)
#define UL(x0, y0) TAP(x0, y0 + 1.0, z4.x, n4[0], a4.x, g4.x)
#define UR(x0, y0) TAP(x0 + 1.0, y0 + 1.0, z4.y, n4[1], a4.y, g4.y)
    // the window's last column and row use half of their quads
    { GATHER(-2.0, -2.0) LL(-2.0, -2.0) LR(-2.0, -2.0) UL(-2.0, -2.0) UR(-2.0, -2.0) }
    { GATHER(0.0, -2.0) LL(0.0, -2.0) LR(0.0, -2.0) UL(0.0, -2.0) UR(0.0, -2.0) }
    { GATHER(2.0, -2.0) LL(2.0, -2.0) UL(2.0, -2.0) }
    { GATHER(-2.0, 0.0) LL(-2.0, 0.0) LR(-2.0, 0.0) UL(-2.0, 0.0) UR(-2.0, 0.0) }
    { vec4 z4 = zc4, a4 = ac4, g4 = gc4; mat4x3 n4 = nc4; LL(0.0, 0.0) LR(0.0, 0.0) UL(0.0, 0.0) UR(0.0, 0.0) }
    { GATHER(2.0, 0.0) LL(2.0, 0.0) UL(2.0, 0.0) }
    { GATHER(-2.0, 2.0) LL(-2.0, 2.0) LR(-2.0, 2.0) }
    { GATHER(0.0, 2.0) LL(0.0, 2.0) LR(0.0, 2.0) }
    { GATHER(2.0, 2.0) LL(2.0, 2.0) }
#undef UR
#undef UL
#undef LR
#undef LL
#undef GATHER
#undef GBUFFER_QUAD
#undef CORNER
#undef TAP
    float ao = validDepth(zc) && wsum > 0.0 ? sum / wsum : centreAO;
    // Gradient correction: where an edge cuts the window, the taps left lie
    // on one side of the centre, and their mean is the occlusion some way
    // off it -- at a crease, where occlusion falls towards the edge, too
    // light. The weighted least-squares plane through the taps, read at the
    // centre, removes that first-order bias; on a whole window (symmetric
    // moments) it is the mean exactly, so the 4x4 pattern still averages
    // out. Solved by Cramer's rule; a window too thin for a plane (a
    // determinant below 1e-3 of its scale) keeps the mean, and the fit is
    // kept within the taps' own range (no extrapolated overshoot).
    float gc = clamp(isnan(cGradientCorrection) ? 0.0 : cGradientCorrection, 0.0, 1.0);
    if (gc > 0.0 && validDepth(zc) && wsum > 0.0) {
        float c00 = mxx * myy - mxy * mxy;
        float c01 = mxy * my - mx * myy;
        float c02 = mx * mxy - mxx * my;
        float det = wsum * c00 + mx * c01 + my * c02;
        float scale = wsum * mxx * myy;
        float fit = (sum * c00 + ax * c01 + ay * c02) / det;
        bool ok = det > 1.0e-3 * scale && scale > 0.0 && !isnan(fit) && !isinf(fit);
        ao = ok ? mix(ao, clamp(fit, lo, hi), gc) : ao;
    }
    ao = saneAO(ao);
    fragColour = vec4(ao, ao, ao, 1.0);
}
