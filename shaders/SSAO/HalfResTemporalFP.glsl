#version 330 core
// SSAO/Post/Temporal/HalfRes_fp: the full-resolution temporal pass of
// temporally upsampled half-resolution GTAO (SSAOHalfPhase.glsl): the
// half-resolution pass evaluates, at frame f, one full-resolution pixel of
// every 2x2 block (the frame's phase), and this pass accumulates each
// pixel's own samples, so that a still camera converges to every pixel's
// own full-resolution samples at a quarter of the technique's pixels a
// frame. The model is SSAO/Post/Temporal (TemporalFP.glsl: its
// reprojection, plane test, ratio of sums and guards, unchanged); what
// differs:
//
// - A pixel takes a sample only on frames whose phase is its own: the
//   half-resolution texel of its block, which was computed at exactly this
//   pixel. On the other three frames it keeps its reprojected history,
//   N unchanged. N counts samples, not frames: cMaxFrames and
//   cMovingFrames cap samples (a still pixel reaches N = 8 at frame 32).
// - A pixel with no history (the first frame, a cut, a disocclusion, the
//   screen's edge) starts from an upsample of this frame's half-resolution
//   samples around it: the 2x2 low samples nearest to it, each at the
//   full-resolution pixel it was computed at, weighted bilinearly and by
//   the distance of its point from this pixel's tangent plane (rational,
//   1 / (1 + (d / (cPlaneTolerance z))^2): across a crease or silhouette a
//   low sample of the other surface gets little weight). The upsample
//   counts as cPriorWeight samples: the pixel's own samples replace it as
//   they come (with 0, the first own sample replaces it outright; with
//   w0 > 0, after k own samples it keeps w0 / (w0 + k) of the mean). Until
//   its first own sample a pixel's upsample is refreshed every frame (the
//   mean of its last value and this frame's, whose samples are another
//   phase's: neighbours from all four phases).
// - The ratio of sums (cRatioOfSums 1) weights the upsample's taps by
//   their open visibility too: it is the ratio of their sums.
//
// Writes (A, N, view depth, W) as SSAO/Post/Temporal does (its Copy and
// Resolve passes serve this one); N may be below 1 (only the upsample).
//
// Guards: TemporalFP.glsl's (history texels NaN, Inf, outside [0, 1], N_h
// outside [0, 1e6], W_h not in (0, 1e30) -> weight 0; q behind the eye, NaN
// or Inf -> restart; background -> (1, 0, 0, 1); cMaxFrames, cMovingFrames,
// cPlaneTolerance as there), and: upsample taps outside the half-resolution
// texture, on background, or NaN -> weight 0; no tap kept -> the block's
// own low sample (the nearest); cPriorWeight NaN or < 0 -> 0, clamped to
// 16; a pixel whose block lies beyond the half-resolution texture (an odd
// full-resolution size) never has a phase and keeps the upsample.

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
// a history of the upsample alone (N_h in [0, 1)) is a history too
#define HISTORY_MIN_COUNT 0.0
#include "SSAOReprojection.glsl"
#include "SSAOFrame.glsl"
#include "SSAOHalfPhase.glsl"

uniform sampler2D sOcclusionHalf;    // this frame's phase: (A, w) at half resolution
uniform float cMaxFrames;            // the cap on N (samples), default 32
uniform float cMovingFrames;         // the cap where the history moved, default 4
uniform float cPlaneTolerance;       // plane distance allowed, of the depth, default 0.01
uniform float cRatioOfSums;          // 1: samples weighted by the occlusion's .g
uniform float cPriorWeight;          // the upsample's weight, in samples

out vec4 fragColour;

// A sample's weight in the ratio of sums: its open visibility, or 1.
float sampleWeight(vec2 occ)
{
    return cRatioOfSums >= 0.5 && occ.y > 0.0 && occ.y < 1.0e30 ? occ.y : 1.0;
}

// One upsample tap: low sample t (half-resolution texel), computed at the
// full-resolution pixel 2 t + phase; (k, k w a, k w) with k its bilinear
// weight bl times its plane weight against p's plane (normal n).
vec3 upsampleTap(vec2 t, vec2 phase, float bl, vec3 p, vec3 n, float invTol, vec2 lowSize)
{
    vec2 occ = textureLod(sOcclusionHalf, (t + 0.5) / lowSize, 0.0).rg;
    vec2 px = 2.0 * t + phase + 0.5;
    float zt = gbufferViewDepth(px * gInvViewport);
    float d = dot(n, viewRay(px) * zt - p) * invTol;
    bool ok = t.x >= 0.0 && t.y >= 0.0 && t.x < lowSize.x && t.y < lowSize.y && validDepth(zt)
              && !isnan(occ.x);
    float k = ok ? bl / (1.0 + d * d) : 0.0;
    float w = sampleWeight(occ);
    return vec3(k, k * w * saneAO(occ.x), k * w);
}

void main()
{
    setupCamera();
    vec2 uv = gl_FragCoord.xy * gInvViewport;
    float z = gbufferViewDepth(uv);
    if (!validDepth(z)) {
        fragColour = vec4(1.0, 0.0, 0.0, 1.0);
        return;
    }
    float cap = cMaxFrames >= 1.0 ? min(cMaxFrames, 1.0e4) : 32.0;
    float tolRel = cPlaneTolerance > 0.0 ? min(cPlaneTolerance, 1.0e3) : 0.01;
    float prior = cPriorWeight > 0.0 ? min(cPriorWeight, 16.0) : 0.0;

    vec3 p = viewRay(gl_FragCoord.xy) * z;
    vec3 n = gbufferNormal(uv);
    vec3 toEye = -p / length(p);
    n = dot(n, n) > 0.25 ? n : toEye;          // also false for NaN

    // this frame's phase, and the pixel's own sample if the phase is its own
    vec2 phase = halfPhaseOffset(frameNumber());
    vec2 lowSize = vec2(textureSize(sOcclusionHalf, 0));
    vec2 px = floor(gl_FragCoord.xy);
    vec2 block = floor(px * 0.5);
    bool own = all(equal(px - 2.0 * block, phase)) && block.x < lowSize.x && block.y < lowSize.y;
    vec2 occ = textureLod(sOcclusionHalf, (block + 0.5) / lowSize, 0.0).rg;
    float cur = saneAO(occ.x);
    float wCur = sampleWeight(occ);

    // the history, reprojected (TemporalFP.glsl)
    bool still;
    vec4 acc = reprojectedHistory(p, n, tolRel, still);

    // the upsample: the low samples around the pixel, at their own pixels
    // (low sample t sits at 2 t + phase: the pixel's place among them)
    bool kept = acc.x > 1.0e-3;
    float hN = kept ? acc.z / acc.x : prior;
    // only where it is used (no history, or only the upsample so far): a
    // branch that whole groups of a still camera's pixels skip, 0.96x the
    // frame (CPU, Cornell, 400x300) against the upsample on every pixel
    vec3 up = vec3(0.0);
    if (!kept || hN < prior + 0.5) {
        vec2 lowPos = (px - phase) * 0.5;
        vec2 lb = floor(lowPos);
        vec2 lf = lowPos - lb;
        float invTol = 1.0 / (tolRel * z);
        up = upsampleTap(lb, phase, (1.0 - lf.x) * (1.0 - lf.y), p, n, invTol, lowSize)
           + upsampleTap(lb + vec2(1.0, 0.0), phase, lf.x * (1.0 - lf.y), p, n, invTol, lowSize)
           + upsampleTap(lb + vec2(0.0, 1.0), phase, (1.0 - lf.x) * lf.y, p, n, invTol, lowSize)
           + upsampleTap(lb + vec2(1.0, 1.0), phase, lf.x * lf.y, p, n, invTol, lowSize);
    }
    bool upOk = up.x > 1.0e-6;
    // no tap on this surface: the block's own low sample, the nearest
    float sUp = upOk ? up.y / up.x : wCur * cur;
    float wUp = upOk ? up.z / up.x : wCur;

    float hW = kept ? acc.w / acc.x : wUp;
    float hS = kept ? acc.y / acc.x : sUp;
    // still only the upsample (no own sample yet): refresh it with this
    // frame's, another phase's neighbours
    bool priorOnly = kept && hN < prior + 0.5;
    hS = priorOnly ? 0.5 * (hS + sUp) : hS;
    hW = priorOnly ? 0.5 * (hW + wUp) : hW;

    float moving = cMovingFrames >= 1.0 ? min(cMovingFrames, cap) : min(4.0, cap);
    float frames = min(hN + 1.0, still ? cap : moving);
    float S = own ? hS + (cur * wCur - hS) / frames : hS;
    float W = own ? hW + (wCur - hW) / frames : hW;
    float N = own ? frames : hN;
    float a = saneAO(S / W);
    fragColour = vec4(a, N, z, W);
}
