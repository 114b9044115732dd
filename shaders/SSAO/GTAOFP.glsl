#version 330 core
// SSAO/GTAO_fp: ground-truth ambient occlusion after Jimenez, Wu, Pesce and
// Jarabo, "Practical Realtime Strategies for Accurate Indirect Occlusion"
// (Activision, SIGGRAPH 2016 course), with the sampling and thin-occluder
// compensation of Intel's XeGTAO (Lukasz Ambrozy, Filip Strugar, 2021).
//
// What it computes: the cosine-weighted visibility
//   A(p) = (1/pi) integral over the hemisphere of V(w) max(n.w, 0) dw
// split into slices around the view vector V (SSAOSlices.glsl): for N_s
// slice angles phi in [0, pi), the horizon angles h0 <= n <= h1 of the depth
// field in the slice (h0 on the -d side, h1 on the +d side, measured from V),
// found by marching N_t steps per side within the radius r, and the paper's
// analytic inner integral with the normal projected into the slice (angle n,
// length |n_s|):
//   a(h) = (cos n + 2 h sin n - cos(2 h - n)) / 4,
//   A ~ sum over slices of |n_s| (a(h0) + a(h1))
//       / sum over the same slices of |n_s| (cos n + n sin n),
// with binary visibility within r, what ray casting within r gives for a
// height field. The paper divides by N_s instead: the open slice's
// |n_s| (cos n + n sin n) averages to 1 over all slice angles, but with a
// pixel's 2 slices it reads 0.9 to 1.1 on a slanted open plane, and the
// clamp to 1 turns that into a darkened dither on every slanted wall. The
// ratio reads exactly 1 wherever nothing occludes and tends to the same
// limit as the slice count grows (a ratio of two consistent estimates).
// Horizons are clamped to the hemisphere: h0 >= n - pi/2, h1 <= n + pi/2.
// Output A (1 = open) in .r, its open weight in .g (below, after the guards).
//
// Samples: step j of N_t at s = u (1 - q + q u) * R_px + 1.3 px along +-d,
// u = (j + jitter) / N_t, q = cSampleDistribution (1 is XeGTAO's quadratic
// spacing, dense near p where contact shadows are; 0 linear, which finds
// the horizon near r better; 1.3 px keeps p's own pixel out). Default 0.5:
// against the reference (EdgeAwareFilter, 200x150) it measured within 0.2
// dB of the better end on the Cornell box and the nave at r = 0.5, 1, 2,
// where either end loses up to 2.2 dB somewhere. A sample at distance
// |p->s| counts with weight w = clamp((r - dist) / (f r), 0, 1), f =
// cFalloffRange (a fraction of r; default 0.02, nearly the reference's
// binary visibility: against it 0.1 measured 0.1-0.9 dB worse on the
// Cornell box and the nave, 200x150, r = 0.5 and 2),
// and raises the horizon to mix(tangent, its own, w). Thin occluders
// (cThinOccluder, XeGTAO's compensation, 0 = off): dist is measured with
// the view-depth component of p->s stretched by (1 + c), so that samples
// far in front of or behind p fade sooner (a thin pole in front of a wall
// then leaves less halo, at the price of a lighter crease).
// Per-pixel slice rotation and step jitter from the 4x4 tile: the pixel's
// Bayer index b gives rotation (b + 1/2) / 16 of the slice spacing and
// jitter radicalInverse(b) + 1/32: a 4x4 box (BoxFilter, EdgeAwareFilter)
// averages 16 stratified (rotation, jitter) pairs, 16 N_s slices.
// cSequence = 1 draws slice k's pair from the shared sequence instead
// (SSAOSequence.glsl: R2 with a per-pixel offset), as every technique can.
// Default 2 slices x 2 sides x 8 steps = 32 samples (HemisphereMC's budget).
// (The two defaults above were measured with pixel-centre samples, before
// the next paragraph's.)
// Beyond the paper: a sample is the point of its pixel's plane on the exact
// ray of its offset (SSAOSlices.glsl slicePoint: in the slice, continuous on
// foreshortened floors), and where a step leaves r while the step before was
// within r on the same plane, the plane is followed to r and that point's
// horizon counts too (sideHorizon): the farthest point within r sets the
// horizon of binary visibility, which steps rarely hit. At the corner of
// tests/shaders/test_ssao_gtao.py these took the default from 0.06-0.15 too
// light to within 0.025.
//
// Guards: background, NaN or saturated centre depth -> 1; radius NaN, Inf,
// 0 or negative -> 1 (sampleRadius); the projected radius is clamped to the
// screen diagonal, and below a pixel every sample lies beyond r (open);
// off-screen samples read the border's 0, background, weight 0; a sample
// whose horizon is NaN (a zero-length p->s) is dropped; an open side keeps
// its exact end n +- pi/2 (no acos error on open surfaces); degenerate
// slices (normal perpendicular to the slice, grazing view) weigh |n_s| ~ 0;
// far-plane depths are geometry like any other, saturated float16 ones are
// not (SSAO_DEPTH_MAX); falloff range clamped to [1e-4, 1] of r, thin
// occluder to [0, 10]; counts clamped (slices 1..16, steps 1..32, 0 =
// unset -> the defaults), distribution to [0, 1]; output NaN -> 1, else
// clamped to [0, 1].
// Output (A, w, A, 1): w = sum over slices of |n_s| (cos n + n sin n), the
// denominator of the ratio above (N_s on average over slice angles on an open
// plane). One slice a pixel makes A one slice's ratio, and a filter that
// averages such ratios weighs a slice whose open visibility is small (a
// slanted surface seen along the slice) as much as a large one; weighting
// each tap by its w gives sum w A / sum w = sum vis / sum open over the
// window's slices, the ratio estimator over all of them (EdgeAwareFilter's
// cRatioOfSums; measured in docs/ssao.md "Slices or steps").

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#include "SSAOSequence.glsl"
#include "SSAOSlices.glsl"

#pragma compositor specialize cSliceCount cStepsPerSide
uniform float cSliceCount;       // default 2 (0 = unset)
uniform float cStepsPerSide;     // default 8 (0 = unset)
uniform float cFalloffRange;     // fraction of r over which samples fade, default 0.02
uniform float cThinOccluder;     // XeGTAO's thin-occluder compensation, default 0
uniform float cSampleDistribution;  // 0 linear .. 1 quadratic step spacing, default 0.5
uniform float cSequence;         // 0: the paper's 4x4 tile (default), 1: the shared sequence

out vec4 fragColour;

#define MAX_SLICES 16
#define MAX_STEPS 32
#define DEFAULT_SLICES 2
#define DEFAULT_STEPS 8

float gFalloffMul, gFalloffAdd;  // w = clamp(dist * mul + add, 0, 1)
float gThin;                     // 1 + thin-occluder compensation
float gJitter;
float gQuad;                     // cSampleDistribution, guarded

float gBoundary;                 // r (1 - falloff range): where weights reach 1

// The horizon cosine a view-space offset from p raises (weighted by its
// falloff) on a side whose open horizon has cosine lowCos.
float horizonOf(SliceFrame f, vec3 delta, float valid, float lowCos)
{
    vec2 ch = sliceCosine(f, delta);
    float cosH = ch.x;
    float dist = length(vec3(delta.xy, delta.z * gThin));
    float w = clamp(dist * gFalloffMul + gFalloffAdd, 0.0, 1.0) * valid;
    w = ch.y > 0.0 ? w : 0.0;
    w = isnan(cosH) ? 0.0 : w;
    return mix(lowCos, isnan(cosH) ? lowCos : cosH, w);
}

// One side's march: the highest horizon cosine of its steps. Where a step
// leaves r and the step before was within r on the same plane (normals
// alike, the two points coplanar), the plane between them is followed to
// where it leaves r, and that point counts too: the horizon of binary
// visibility within r is set by the occluder's farthest point within r,
// which steps rarely hit (on a floor seen at a grazing angle one step spans
// a tenth of r); between two samples of one plane the surface is known.
// The march's state between steps (one step is marchStep, so that the
// written-out march below and the loop share one body):
struct March {
    float hc;
    vec3 prevD;
    vec3 prevN;
    float prevIn;          // 1: the previous step was geometry within r
    vec3 edgeIn;           // the last pair of steps that left r on a plane
    vec3 edgeOut;
    float edgeOk;
};

March marchStart(float lowCos)
{
    return March(lowCos, vec3(0.0), vec3(0.0), 0.0, vec3(0.0), vec3(0.0), 0.0);
}

// The step at t in [0, 1) of the side's steps (r2: gBoundary squared).
void marchStep(SliceFrame f, float side, float lowCos, float r2, float t, inout March m)
{
    float s = t * (1.0 - gQuad + gQuad * t);
    vec3 ns;
    vec4 q = slicePoint(f.dir * (side * (s * gSRadiusPx + 1.3)), ns);
    vec3 d = q.xyz - gSP;
    m.hc = max(m.hc, horizonOf(f, d, q.w, lowCos));
    // the plane between the previous step and this one (the stored
    // normals are unit: |prevN . e| < 0.05 |e|, squared, no lengths)
    vec3 e = d - m.prevD;
    float en = dot(m.prevN, e);
    bool coplanar = en * en < 0.0025 * dot(e, e) && dot(m.prevN, ns) > 0.95;
    float dd = dot(d, d);
    bool leaves = m.prevIn > 0.0 && q.w > 0.0 && dd >= r2 && coplanar;
    // only the pair is kept: where the plane crosses r is solved once
    // after the march, not per step
    m.edgeIn = leaves ? m.prevD : m.edgeIn;
    m.edgeOut = leaves ? d : m.edgeOut;
    m.edgeOk = leaves ? 1.0 : m.edgeOk;
    m.prevIn = q.w > 0.0 && dd < r2 ? 1.0 : 0.0;
    m.prevD = d;
    m.prevN = ns;
}

float marchEnd(SliceFrame f, float lowCos, float r2, March m)
{
    // |edgeIn + lam e| = r: edgeIn lies within r and edgeOut beyond, so the
    // larger root lies in [0, 1] (clamped against rounding)
    vec3 e = m.edgeOut - m.edgeIn;
    float a = dot(e, e);
    float b = dot(m.edgeIn, e);
    float c = dot(m.edgeIn, m.edgeIn) - r2;
    float lam = clamp((-b + sqrt(max(b * b - a * c, 0.0))) / max(a, 1.0e-30), 0.0, 1.0);
    // one horizon for the side's last plane edge (one per step would double
    // the march's arithmetic for the rare step that leaves r on a plane)
    return max(m.hc, horizonOf(f, m.edgeIn + lam * e, m.edgeOk, lowCos));
}

float sideHorizon(SliceFrame f, float side, float lowCos, int steps)
{
    float r2 = gBoundary * gBoundary;
    float invSteps = 1.0 / float(steps);
    March m = marchStart(lowCos);
    for (int j = 0; j < steps; ++j) {
        marchStep(f, side, lowCos, r2, (float(j) + gJitter) * invSteps, m);
    }
    return marchEnd(f, lowCos, r2, m);
}

// Both counts compiled in (the executor's specialisation constants, from the
// material's param_named or a slider; docs/architecture.md): the counts are
// constants and the preprocessor writes out what pays (below). A fast copy
// cannot stay beside the loops instead: llvmpipe runs both sides of a
// branch (docs/ssao.md). Without the defines (OGRE, or a value no literal
// holds) the run-time loops above run. The counts are clamped as the loop
// path clamps them.
#if defined(COMPOSITOR_SPEC_cSliceCount_INT) && defined(COMPOSITOR_SPEC_cStepsPerSide_INT)
#if COMPOSITOR_SPEC_cSliceCount_INT < 1
#define GTAO_SLICES DEFAULT_SLICES
#elif COMPOSITOR_SPEC_cSliceCount_INT > MAX_SLICES
#define GTAO_SLICES MAX_SLICES
#else
#define GTAO_SLICES COMPOSITOR_SPEC_cSliceCount_INT
#endif
#if COMPOSITOR_SPEC_cStepsPerSide_INT < 1
#define GTAO_STEPS DEFAULT_STEPS
#elif COMPOSITOR_SPEC_cStepsPerSide_INT > MAX_STEPS
#define GTAO_STEPS MAX_STEPS
#else
#define GTAO_STEPS COMPOSITOR_SPEC_cStepsPerSide_INT
#endif
#define GTAO_WRITTEN_OUT 1
// What is written out, measured (docs/ssao.md, "GTAO's cost on llvmpipe";
// tests/shaders/bench_gtao_costs.py --forms): up to 2 slices (no slice
// loop: 1 x 8 0.87x the loop path, 2 x 8 0.98x), more in a loop of
// constant count (3 written-out slices cost 1.07-1.13x: code size); the
// steps written out (on the Cornell box, the nave and the cathedral the
// whole frame 0.76-0.83x a loop of constant count, 0.74x the run-time
// loops; only bench_gtao_costs.py's analytic room with a sphere reads them
// 1.10-1.30x dearer, so the real scenes decide).
#ifndef GTAO_MAX_WRITTEN_SLICES
#define GTAO_MAX_WRITTEN_SLICES 2
#endif
#ifndef GTAO_MAX_WRITTEN_STEPS
#define GTAO_MAX_WRITTEN_STEPS 32
#endif

float sideHorizonFixed(SliceFrame f, float side, float lowCos)
{
    float r2 = gBoundary * gBoundary;
    March m = marchStart(lowCos);
#if GTAO_STEPS > GTAO_MAX_WRITTEN_STEPS
    for (int j = 0; j < GTAO_STEPS; ++j) {
        marchStep(f, side, lowCos, r2, (float(j) + gJitter) * (1.0 / float(GTAO_STEPS)), m);
    }
#else
#define GTAO_INV_STEPS (1.0 / float(GTAO_STEPS))
#define GTAO_STEP(j) marchStep(f, side, lowCos, r2, (float(j) + gJitter) * GTAO_INV_STEPS, m)
    GTAO_STEP(0);
#if GTAO_STEPS > 1
    GTAO_STEP(1);
#endif
#if GTAO_STEPS > 2
    GTAO_STEP(2);
#endif
#if GTAO_STEPS > 3
    GTAO_STEP(3);
#endif
#if GTAO_STEPS > 4
    GTAO_STEP(4);
#endif
#if GTAO_STEPS > 5
    GTAO_STEP(5);
#endif
#if GTAO_STEPS > 6
    GTAO_STEP(6);
#endif
#if GTAO_STEPS > 7
    GTAO_STEP(7);
#endif
#if GTAO_STEPS > 8
    GTAO_STEP(8);
#endif
#if GTAO_STEPS > 9
    GTAO_STEP(9);
#endif
#if GTAO_STEPS > 10
    GTAO_STEP(10);
#endif
#if GTAO_STEPS > 11
    GTAO_STEP(11);
#endif
#if GTAO_STEPS > 12
    GTAO_STEP(12);
#endif
#if GTAO_STEPS > 13
    GTAO_STEP(13);
#endif
#if GTAO_STEPS > 14
    GTAO_STEP(14);
#endif
#if GTAO_STEPS > 15
    GTAO_STEP(15);
#endif
#if GTAO_STEPS > 16
    GTAO_STEP(16);
#endif
#if GTAO_STEPS > 17
    GTAO_STEP(17);
#endif
#if GTAO_STEPS > 18
    GTAO_STEP(18);
#endif
#if GTAO_STEPS > 19
    GTAO_STEP(19);
#endif
#if GTAO_STEPS > 20
    GTAO_STEP(20);
#endif
#if GTAO_STEPS > 21
    GTAO_STEP(21);
#endif
#if GTAO_STEPS > 22
    GTAO_STEP(22);
#endif
#if GTAO_STEPS > 23
    GTAO_STEP(23);
#endif
#if GTAO_STEPS > 24
    GTAO_STEP(24);
#endif
#if GTAO_STEPS > 25
    GTAO_STEP(25);
#endif
#if GTAO_STEPS > 26
    GTAO_STEP(26);
#endif
#if GTAO_STEPS > 27
    GTAO_STEP(27);
#endif
#if GTAO_STEPS > 28
    GTAO_STEP(28);
#endif
#if GTAO_STEPS > 29
    GTAO_STEP(29);
#endif
#if GTAO_STEPS > 30
    GTAO_STEP(30);
#endif
#if GTAO_STEPS > 31
    GTAO_STEP(31);
#endif
#undef GTAO_STEP
#endif
    return marchEnd(f, lowCos, r2, m);
}
#endif

// The slice's visibility from its two horizon cosines.
float sliceVisibility(SliceFrame f, float cos0, float cos1, float low0, float low1)
{
    // open sides keep the exact ends; acos only where a sample raised them
    float h0 = cos0 > low0 ? -sliceAcos(cos0) : f.n - SLICE_HALF_PI;
    float h1 = cos1 > low1 ? sliceAcos(cos1) : f.n + SLICE_HALF_PI;
    h0 = f.n + max(h0 - f.n, -SLICE_HALF_PI);
    h1 = f.n + min(h1 - f.n, SLICE_HALF_PI);
    // the open slice less what each raised side hides, so that an open side
    // subtracts exactly 0 and an open point reads exactly 1 after the ratio
    float hidden0 = cos0 > low0 ? innerArc(f, f.n - SLICE_HALF_PI) - innerArc(f, h0) : 0.0;
    float hidden1 = cos1 > low1 ? innerArc(f, f.n + SLICE_HALF_PI) - innerArc(f, h1) : 0.0;
    return openVisibility(f) - f.projLen * (hidden0 + hidden1);
}

// Slice k of slices spacing apart: its visibility and its open visibility.
// steps: the run-time count (the written-out march has its own).
vec2 sliceSums(int k, float spacing, int steps)
{
    vec2 noise = sliceNoise(k);
    gJitter = noise.y;
    SliceFrame f = sliceFrame(fastCosSin((float(k) + noise.x) * spacing).xy);
    // open horizons: cos(n - pi/2) on the -d side, cos(n + pi/2) on +d
    float low0 = f.sinN, low1 = -f.sinN;
#ifdef GTAO_WRITTEN_OUT
    float c0 = sideHorizonFixed(f, -1.0, low0);
    float c1 = sideHorizonFixed(f, 1.0, low1);
#else
    float c0 = sideHorizon(f, -1.0, low0, steps);
    float c1 = sideHorizon(f, 1.0, low1, steps);
#endif
    return vec2(sliceVisibility(f, c0, c1, low0, low1), openVisibility(f));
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
    // p on the ray of the G-buffer texel its depth came from (at half
    // resolution not the fragment's centre: slicePoint places samples so;
    // with SSAO_HALF_PHASE the camera is the G-buffer's and the texel the
    // full-resolution pixel the fragment evaluates, SSAOHalfPhase.glsl)
    vec2 texels = gbufferSize();
    vec3 p = viewRay((floor(sp.uv * texels) + 0.5) * (gViewport / texels)) * z;
    setupSlices(p, n, radiusPx);

    float fr = clamp(isnan(cFalloffRange) ? 0.02 : cFalloffRange, 1.0e-4, 1.0);
    gFalloffMul = -1.0 / (fr * r);
    gFalloffAdd = 1.0 / fr;
    gBoundary = r * (1.0 - fr);
    gQuad = clamp(isnan(cSampleDistribution) ? 0.5 : cSampleDistribution, 0.0, 1.0);
    gThin = 1.0 + clamp(isnan(cThinOccluder) ? 0.0 : cThinOccluder, 0.0, 10.0);

    setupSliceNoise(cSequence);

    vec2 sum = vec2(0.0);
#ifdef GTAO_WRITTEN_OUT
#if GTAO_SLICES > GTAO_MAX_WRITTEN_SLICES
    // more slices than pay written out: a loop of constant count
    for (int k = 0; k < GTAO_SLICES; ++k) {
        sum += sliceSums(k, SLICE_PI / float(GTAO_SLICES), 0);
    }
#else
#define GTAO_SLICE(k) sum += sliceSums(k, SLICE_PI / float(GTAO_SLICES), 0)
    GTAO_SLICE(0);
#if GTAO_SLICES > 1
    GTAO_SLICE(1);
#endif
#if GTAO_SLICES > 2
    GTAO_SLICE(2);
#endif
#if GTAO_SLICES > 3
    GTAO_SLICE(3);
#endif
#if GTAO_SLICES > 4
    GTAO_SLICE(4);
#endif
#if GTAO_SLICES > 5
    GTAO_SLICE(5);
#endif
#if GTAO_SLICES > 6
    GTAO_SLICE(6);
#endif
#if GTAO_SLICES > 7
    GTAO_SLICE(7);
#endif
#if GTAO_SLICES > 8
    GTAO_SLICE(8);
#endif
#if GTAO_SLICES > 9
    GTAO_SLICE(9);
#endif
#if GTAO_SLICES > 10
    GTAO_SLICE(10);
#endif
#if GTAO_SLICES > 11
    GTAO_SLICE(11);
#endif
#if GTAO_SLICES > 12
    GTAO_SLICE(12);
#endif
#if GTAO_SLICES > 13
    GTAO_SLICE(13);
#endif
#if GTAO_SLICES > 14
    GTAO_SLICE(14);
#endif
#if GTAO_SLICES > 15
    GTAO_SLICE(15);
#endif
#undef GTAO_SLICE
#endif
#else
    int nSlices = cSliceCount > 0.5 ? clamp(int(cSliceCount + 0.5), 1, MAX_SLICES)
                                    : DEFAULT_SLICES;
    int nSteps = cStepsPerSide > 0.5 ? clamp(int(cStepsPerSide + 0.5), 1, MAX_STEPS)
                                     : DEFAULT_STEPS;
    // Run-time loops for any count the executor did not compile in: as an
    // unconditional fast path beside these loops, a copy with the default
    // counts made every other count pay for both (1 x 8 cost 1.9x its own
    // loops; docs/ssao.md)
    for (int k = 0; k < nSlices; ++k) {
        sum += sliceSums(k, SLICE_PI / float(nSlices), nSteps);
    }
#endif
    // the ratio to the same slices' open visibility (see the header)
    float result = saneAO(sum.y > 1.0e-6 ? sum.x / sum.y : 1.0);
    // .g: the slices' open visibility, the weight of this ratio in a
    // filter that forms the ratio of its taps' sums (EdgeAwareFilter's
    // cRatioOfSums; a one-channel occlusion texture drops it); 0 where the
    // ratio above fell back to 1 or the sum is not finite
    float open = sum.y > 1.0e-6 && sum.y < 1.0e30 ? sum.y : 0.0;
    fragColour = vec4(result, open, result, 1.0);
}
