// VisibilityBitmask.glsl: the body of SSAO/VisibilityBitmask_fp
// (VisibilityBitmaskFP.glsl) and of its back-face variant
// (VisibilityBitmaskBackFacesFP.glsl, which defines SSAO_BACKFACE_DEPTH and
// declares sBackDepth before including it): ambient occlusion with a visibility bitmask
// after Therrien, Levesque and Gilet, "Screen Space Indirect Lighting with
// Visibility Bitmask" (The Visual Computer, 2023), on GTAO's slices (Jimenez
// et al. 2016; SSAOSlices.glsl).
//
// What it computes: the same cosine-weighted visibility as SSAO/GTAO, but
// each slice keeps a 32-bit field of sectors instead of two horizon angles,
// so that light passes behind surfaces of finite thickness. A sample s (the
// G-buffer point of a step along +-d, within r of p) is a segment from its
// front point to the point a thickness t behind it along its view ray; the
// angles theta_f, theta_b of the two (from V, in the slice, positive towards
// D) bound the sectors it hides. Sectors are equal shares of the slice's
// cosine-weighted measure, not equal angles: the sector of angle theta is
// u(theta) = F(theta) / F_total with F the paper's inner integral from
// n - pi/2 (so each bit is 1/32 of the slice's visibility and a popcount
// is the hidden share):
//   A ~ sum over slices of |n_s| (cos n + n sin n) (1 - bits / 32)
//       / sum over the same slices of |n_s| (cos n + n sin n)
// (the ratio of SSAO/GTAO, exactly 1 where nothing occludes). With
// infinite thickness it is GTAO's horizon (every sector below the highest
// sample is hidden only if some sample covers it: the bit field fills in
// what the samples' segments cover, no more).
// cThickness: t as a fraction of r (default 1.5; 0 or less = infinite).
// The screen-space limit is best at t = 0.25r to r (evaluate --limit); the
// bitmask's 16 samples per slice leave gaps between their segments, which a
// thicker t closes: against the reference (EdgeAwareFilter, 200x150, the
// Cornell box and the nave at r = 0.5, 1, 2) 1.5 measured best of 0.5,
// 0.75, 1.5 and infinite at every point but one (0.05 dB).
// Back-face thickness (beyond the paper; SSAO_BACKFACE_DEPTH, with
// sBackDepth the view depth of the nearest back face per pixel, from
// SSAO/VisibilityBitmaskBackFaces' render_scene of back faces): where the
// sample's pixel has a back face behind its front face, the segment ends
// there, the real thickness of a closed object; elsewhere (open meshes, the
// room's walls) the constant t. And a segment hides the part of it within
// r of p (the reference's binary visibility within r), not the whole of it
// when its front point is within r: seen from above, the floor beside a
// box taller than r has every sample's front point on the box's top,
// beyond r, while the box's inside below the top lies within r (floor at
// 0.5r from the box: 0.20 too light before, within 0.03 of the closed form
// after; tests/shaders/test_ssao_bitmask_back_faces.py). On the Cornell box
// the sphere's contact shadow is that case (the sphere's lower half lies on
// long view-ray chords that enter it high up). Against the reference
// (EdgeAwareFilter, 400x300, 256 rays, 2x8 tile) it lifts the back-face
// variant from 30.53, 30.84, 27.15 dB to 37.84, 36.71, 30.06 on the
// Cornell box at r = 0.5, 1, 2, and from 25.67, 24.87, 22.75 to 27.43,
// 25.18, 22.95 on the nave: above the constant-thickness bitmask and the
// screen-space limit at all six. The constant-thickness technique keeps
// the whole segment: clipped, its invented slab behind samples beyond r
// hides what is open (Cornell r = 2: 28.23 -> 23.96 dB, shared sequence).
// Sampling as SSAO/GTAO: 2 slices x 2 sides x 8 steps, spacing between
// linear and quadratic (cSampleDistribution), slice rotation and step
// jitter over the 4x4 tile (or, cSequence = 1, the shared sequence of
// SSAOSequence.glsl, as SSAO/GTAO); sectors by rounding both ends (no bias either
// way on average).
//
// Guards: background, NaN or saturated centre -> 1; radius NaN, Inf, 0 or
// negative -> 1; the projected radius is clamped to the screen diagonal;
// samples beyond r, background, off screen (border 0), or at or below p's
// tangent plane (SSAOSlices.glsl) hide nothing; angles are clamped to the
// hemisphere [n - pi/2, n + pi/2]; a degenerate slice (|n_s| ~ 0) weighs
// 0; a back depth that is not behind the front (open meshes, NaN) is not
// used; a segment of zero length clips as a point and a NaN root hides
// nothing (the sector test below); thickness NaN -> 1.5, clamped to
// [0, 1e6] r and to 1e4 times the sample's distance from the eye (the
// back point's angle is then infinity's to 1e-4 rad, and no square
// overflows); counts clamped (slices 1..16, steps 1..32, 0 = unset);
// output NaN -> 1, else in [0, 1].

#ifndef SSAO_VISIBILITY_BITMASK_GLSL
#define SSAO_VISIBILITY_BITMASK_GLSL

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#include "SSAOSlices.glsl"

#pragma compositor specialize cSliceCount cStepsPerSide
uniform float cSliceCount;           // default 2 (0 = unset)
uniform float cStepsPerSide;         // default 8 (0 = unset)
uniform float cThickness;            // fraction of r, default 1.5; <= 0: infinite
uniform float cSampleDistribution;   // 0 linear .. 1 quadratic step spacing, default 0.5
uniform float cSequence;             // 0: the paper's 4x4 tile (default), 1: the shared sequence

out vec4 fragColour;

#define MAX_SLICES 16
#define MAX_STEPS 32
#define DEFAULT_SLICES 2
#define DEFAULT_STEPS 8

float gR;            // r
float gThick;        // thickness, world units
float gQuad;
float gJitter;

// The slice's signed angle of a vector of the slice (mapped by sliceVector).
float sliceAngle(SliceFrame f, vec4 h)
{
    float c = dot(h.xyz, gSV) * inversesqrt(dot(h.xyz, h.xyz));
    float a = (dot(h.xyz, f.D) >= 0.0 ? 1.0 : -1.0) * sliceAcos(clamp(c, -1.0, 1.0));
    return clamp(a, f.n - SLICE_HALF_PI, f.n + SLICE_HALF_PI);
}

// The sector (0..32) of angle a: 32 F(a) / F_total.
float sector(SliceFrame f, float a, float f0, float invTotal)
{
    float fa = f0 + (a >= 0.0 ? innerArc(f, a) : -innerArc(f, a));
    return clamp(fa * invTotal, 0.0, 1.0) * 32.0;
}

// The number of set bits (GLSL 3.30 has no bitCount): the classic SWAR
// reduction, 12 integer operations.
uint popCount(uint x)
{
    x = x - ((x >> 1) & 0x55555555u);
    x = (x & 0x33333333u) + ((x >> 2) & 0x33333333u);
    x = (x + (x >> 4)) & 0x0F0F0F0Fu;
    return (x * 0x01010101u) >> 24;
}

// The bits of sectors lo..hi (0..32, rounded: no bias either way on average).
uint sectorBits(float a, float b)
{
    uint lo = uint(round(min(a, b)));
    uint hi = uint(round(max(a, b)));
    uint count = hi - lo;
    return count >= 32u ? 0xFFFFFFFFu : ((1u << count) - 1u) << lo;
}

// The state of one side's march: the previous step's point (p->s), its
// normal, its front sector, and whether it hid anything (geometry within r).
struct SideMarch {
    vec3 prevD;
    vec3 prevN;
    float prevU;
    bool prevIn;
};

// The sectors one step hides: its segment (front point to the point a
// thickness behind it along its view ray), and where the step before lay
// on the same plane (normals alike, the two points coplanar), the surface
// between the two -- out to r if this step left it: the plane between two
// samples is known, and the farthest point within r sets the horizon of
// binary visibility (as in SSAO/GTAO's sideHorizon).
uint stepBits(SliceFrame f, float side, float s, float f0, float invTotal,
              inout SideMarch m)
{
    vec2 offsetPx = f.dir * (side * (s * gSRadiusPx + 1.3));
    vec3 ns;
    vec4 q = slicePoint(offsetPx, ns);
    vec3 delta = q.xyz - gSP;
    float dq = length(q.xyz);
    // the back point only matters by its angle: beyond 1e4 |q| behind the
    // front, infinity's angle is within 1e-4 rad, and squares stay finite
    float back = 1.0 + min(gThick, 1.0e4 * dq) / max(dq, 1.0e-30);
#ifdef SSAO_BACKFACE_DEPTH
    vec2 cell = floor(SSAO_FRAG_COORD + offsetPx) + 0.5;
    float zb = textureLod(sBackDepth, cell * gInvViewport, 0.0).r;
    float zf = -q.z;
    bool measured = validDepth(zb) && zb > zf * (1.0 + SSAO_DEPTH_EPSILON) && zf > 0.0;
    back = measured ? zb / zf : back;
#endif
    bool within = dot(delta, delta) < gR * gR;
#ifdef SSAO_BACKFACE_DEPTH
    // the part of the segment within r of p: front + [l0, l1] (back - front),
    // the roots of |delta + t u|^2 = r^2 (u its unit direction, t its
    // length) clamped to the segment; in lengths, not squared lengths of
    // the segment, so that a 1e4 |q| slab in a scene of 1e6 squares nothing
    // past float range
    vec3 seg = q.xyz * (back - 1.0);
    float len = length(seg);
    float sb = dot(delta, seg) / max(len, 1.0e-30);
    float disc = sb * sb - (dot(delta, delta) - gR * gR);
    float sq = sqrt(max(disc, 0.0));
    float l0 = clamp((-sb - sq) / max(len, 1.0e-30), 0.0, 1.0);
    float l1 = clamp((-sb + sq) / max(len, 1.0e-30), 0.0, 1.0);
    bool inside = within || (disc > 0.0 && l1 > l0);
    vec4 hf = sliceVector(f, delta + l0 * seg);
    vec4 hb = sliceVector(f, delta + l1 * seg);
#else
    bool inside = within;
    vec4 hf = sliceVector(f, delta);
    vec4 hb = sliceVector(f, q.xyz * back - gSP);
#endif
    float uf = sector(f, sliceAngle(f, hf), f0, invTotal);
    float ub = sector(f, sliceAngle(f, hb), f0, invTotal);
    // within r, geometry, and some part of the segment above the tangent plane
    bool hides = q.w > 0.0 && inside && max(hf.w, hb.w) > 0.0 && !isnan(uf + ub);
    uint bits = hides ? sectorBits(uf, ub) : 0u;

    vec3 e = delta - m.prevD;
    float a = dot(e, e);
    bool coplanar = abs(dot(m.prevN, e)) < 0.05 * sqrt(a) * length(m.prevN)
                    && dot(m.prevN, ns) > 0.95 * length(m.prevN) * length(ns);
    // leaving r: the plane's point at r between the two steps
    float b = dot(m.prevD, e);
    float c = dot(m.prevD, m.prevD) - gR * gR;
    float lam = clamp((-b + sqrt(max(b * b - a * c, 0.0))) / max(a, 1.0e-30), 0.0, 1.0);
    vec3 x = within ? delta : m.prevD + lam * e;
    vec4 hx = sliceVector(f, x);
    float ux = within ? uf : sector(f, sliceAngle(f, hx), f0, invTotal);
    bool between = m.prevIn && q.w > 0.0 && coplanar && hx.w > 0.0 && !isnan(ux);
    bits |= between ? sectorBits(m.prevU, ux) : 0u;

    m.prevD = delta;
    m.prevN = ns;
    m.prevU = uf;
    m.prevIn = hides && within && hf.w > 0.0;
    return bits;
}

// Both counts compiled in (the executor's specialisation constants, as
// SSAO/GTAO's; docs/ssao.md): the counts constants, one or two slices
// written out (no slice loop; GTAO measured 3 written out dearer than a
// loop: code size), more in a loop of constant count; the steps written
// out too (VB_MAX_WRITTEN_STEPS; on the real scenes GTAO's written-out
// steps cost 0.76-0.83x their loop, docs/ssao.md). Clamped as the loop
// path clamps.
#if defined(COMPOSITOR_SPEC_cSliceCount_INT) && defined(COMPOSITOR_SPEC_cStepsPerSide_INT)
#if COMPOSITOR_SPEC_cSliceCount_INT < 1
#define VB_SLICES DEFAULT_SLICES
#elif COMPOSITOR_SPEC_cSliceCount_INT > MAX_SLICES
#define VB_SLICES MAX_SLICES
#else
#define VB_SLICES COMPOSITOR_SPEC_cSliceCount_INT
#endif
#if COMPOSITOR_SPEC_cStepsPerSide_INT < 1
#define VB_STEPS DEFAULT_STEPS
#elif COMPOSITOR_SPEC_cStepsPerSide_INT > MAX_STEPS
#define VB_STEPS MAX_STEPS
#else
#define VB_STEPS COMPOSITOR_SPEC_cStepsPerSide_INT
#endif
#define VB_COMPILED_COUNTS 1
#endif
#ifndef VB_MAX_WRITTEN_STEPS
#define VB_MAX_WRITTEN_STEPS 32
#endif

// (visibility, open visibility) of one slice.
vec2 sliceOf(float phi, int steps)
{
    SliceFrame f = sliceFrame(fastCosSin(phi).xy);
    float total = f.cosN + f.n * f.sinN;              // F_total, > 0 for |n| < pi/2
    float invTotal = total > 1.0e-6 ? 1.0 / total : 0.0;
    float f0 = innerArc(f, f.n - SLICE_HALF_PI);      // F(0): the share below theta = 0
    uint bits = 0u;
    SideMarch m0 = SideMarch(vec3(0.0), vec3(0.0), 0.0, false);
    SideMarch m1 = m0;
#if defined(VB_COMPILED_COUNTS) && VB_STEPS <= VB_MAX_WRITTEN_STEPS
    // the loop below with its count a constant, written out
#define VB_STEP(j) { float t = (float(j) + gJitter) / float(VB_STEPS); \
        float s = t * (1.0 - gQuad + gQuad * t); \
        bits |= stepBits(f, -1.0, s, f0, invTotal, m0); \
        bits |= stepBits(f, 1.0, s, f0, invTotal, m1); }
    VB_STEP(0)
#if VB_STEPS > 1
    VB_STEP(1)
#endif
#if VB_STEPS > 2
    VB_STEP(2)
#endif
#if VB_STEPS > 3
    VB_STEP(3)
#endif
#if VB_STEPS > 4
    VB_STEP(4)
#endif
#if VB_STEPS > 5
    VB_STEP(5)
#endif
#if VB_STEPS > 6
    VB_STEP(6)
#endif
#if VB_STEPS > 7
    VB_STEP(7)
#endif
#if VB_STEPS > 8
    VB_STEP(8)
#endif
#if VB_STEPS > 9
    VB_STEP(9)
#endif
#if VB_STEPS > 10
    VB_STEP(10)
#endif
#if VB_STEPS > 11
    VB_STEP(11)
#endif
#if VB_STEPS > 12
    VB_STEP(12)
#endif
#if VB_STEPS > 13
    VB_STEP(13)
#endif
#if VB_STEPS > 14
    VB_STEP(14)
#endif
#if VB_STEPS > 15
    VB_STEP(15)
#endif
#if VB_STEPS > 16
    VB_STEP(16)
#endif
#if VB_STEPS > 17
    VB_STEP(17)
#endif
#if VB_STEPS > 18
    VB_STEP(18)
#endif
#if VB_STEPS > 19
    VB_STEP(19)
#endif
#if VB_STEPS > 20
    VB_STEP(20)
#endif
#if VB_STEPS > 21
    VB_STEP(21)
#endif
#if VB_STEPS > 22
    VB_STEP(22)
#endif
#if VB_STEPS > 23
    VB_STEP(23)
#endif
#if VB_STEPS > 24
    VB_STEP(24)
#endif
#if VB_STEPS > 25
    VB_STEP(25)
#endif
#if VB_STEPS > 26
    VB_STEP(26)
#endif
#if VB_STEPS > 27
    VB_STEP(27)
#endif
#if VB_STEPS > 28
    VB_STEP(28)
#endif
#if VB_STEPS > 29
    VB_STEP(29)
#endif
#if VB_STEPS > 30
    VB_STEP(30)
#endif
#if VB_STEPS > 31
    VB_STEP(31)
#endif
#undef VB_STEP
#else
    for (int j = 0; j < steps; ++j) {
        float t = (float(j) + gJitter) / float(steps);
        float s = t * (1.0 - gQuad + gQuad * t);
        bits |= stepBits(f, -1.0, s, f0, invTotal, m0);
        bits |= stepBits(f, 1.0, s, f0, invTotal, m1);
    }
#endif
    float open = openVisibility(f);
    return vec2(open * (1.0 - float(popCount(bits)) * (1.0 / 32.0)), open);
}

// Slice k of slices spacing apart: (visibility, open visibility).
vec2 bitmaskSlice(int k, float spacing, int steps)
{
    vec2 noise = sliceNoise(k);
    gJitter = noise.y;
    return sliceOf((float(k) + noise.x) * spacing, steps);
}


void main()
{
    SurfacePoint sp = surfacePoint();    // before any branch: it takes derivatives
    float r;
    vec3 v, n;
    if (!shadingPoint(sp, r, v, n)) {
        fragColour = vec4(1.0);
        return;
    }
    float z = sp.z;
    float radiusPx = min(r / (z * gFootprint), length(gViewport));
    setupSlices(sp.p, n, radiusPx);
    gR = r;
    float th = isnan(cThickness) ? 1.5 : cThickness;
    gThick = th > 0.0 ? min(th, 1.0e6) * r : 1.0e30;
    gQuad = clamp(isnan(cSampleDistribution) ? 0.5 : cSampleDistribution, 0.0, 1.0);
    setupSliceNoise(cSequence);

    vec2 sum = vec2(0.0);
#ifdef VB_COMPILED_COUNTS
#if VB_SLICES > 2
    for (int k = 0; k < VB_SLICES; ++k) {
        sum += bitmaskSlice(k, SLICE_PI / float(VB_SLICES), VB_STEPS);
    }
#else
    sum += bitmaskSlice(0, SLICE_PI / float(VB_SLICES), VB_STEPS);
#if VB_SLICES > 1
    sum += bitmaskSlice(1, SLICE_PI / float(VB_SLICES), VB_STEPS);
#endif
#endif
#else
    int nSlices = cSliceCount > 0.5 ? clamp(int(cSliceCount + 0.5), 1, MAX_SLICES)
                                    : DEFAULT_SLICES;
    int nSteps = cStepsPerSide > 0.5 ? clamp(int(cStepsPerSide + 0.5), 1, MAX_STEPS)
                                     : DEFAULT_STEPS;

    // One run-time loop for any count the executor did not compile in, as
    // SSAO/GTAO: an unrolled copy with the default counts ran
    // unconditionally beside these loops, so every other count paid for both
    // (1 x 8 cost 1.39x the default 2 x 8).
    for (int k = 0; k < nSlices; ++k) {
        sum += bitmaskSlice(k, SLICE_PI / float(nSlices), nSteps);
    }
#endif
    float result = saneAO(sum.y > 1.0e-6 ? sum.x / sum.y : 1.0);
    // (A, w, A, 1) as GTAO writes it: w, the slices' open visibility, is the
    // weight a ratio-of-sums pass gives this pixel's ratio (one slice a frame
    // accumulated over frames; a one-channel occlusion keeps A)
    float w = sum.y > 0.0 && sum.y < 1.0e30 ? sum.y : 0.0;
    fragColour = vec4(result, w, result, 1.0);
}

#endif
