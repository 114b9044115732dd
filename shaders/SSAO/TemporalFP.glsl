#version 330 core
// SSAO/Post/Temporal_fp: temporal accumulation of the occlusion, with the
// history reprojected by last frame's camera (the temporal half of
// production GTAO's spatio-temporal denoising: Jimenez et al. 2016, XeGTAO).
//
// What it computes: this frame's accessibility a_t (sOcclusion) blended into
// the history h reprojected to this pixel,
//   A = h + (a_t - h) / N,   N = min(N_h + 1, cMaxFrames),
// so that while N grows (a still camera, no cap reached) A is exactly the
// mean of the N frames a pixel has seen; at the cap it is an exponential
// average of weight 1 / cMaxFrames. Where the history was read between
// texels (the camera moved) the cap is cMovingFrames (default 4): a
// bilinear read blurs, and a history kept for 32 frames and read again
// every frame blurred contact shadows away (a slow orbit of the Cornell box,
// 0.25 degrees a frame, frames 17-32: 31.43 dB with the cap at 32, 32.04 at
// 4, 31.41 for one frame alone; docs/ssao.md). Writes (A, N, view depth, W): the
// history of the next frame (SSAO/Post/Temporal copies it).
//
// Ratio of sums (cRatioOfSums 1): a frame's A is a ratio, one slice's
// visibility over its open visibility w (GTAO writes w in .g beside it,
// SSAO/GTAO/OpenWeight), and the mean of such ratios over frames weighs a
// slice whose open visibility is small as much as a large one: with one
// slice a frame, 32 frames converged 2.3 dB under 16 slices taken in one
// frame (Cornell r = 1, docs/ssao.md). So the history keeps the running means
// S of w A and W of w, blended alike, and A = S / W: over N frames the
// ratio of the slices' sums. With the option off, or where .g is not a
// positive finite weight (a one-channel occlusion reads 0), w = 1 and this
// is the plain mean above, bit for bit.
//
// Reprojection: p = this pixel's view-space point (its depth along its ray),
// q = cPreviousFromCurrent p (last frame's view space; compositor_logic
// Temporal sets the matrix), projected into last frame's pixels (the same
// projection: a change of it is a cut). The history is read at q with
// bilinear weights over its 4 nearest texels, each kept only if it holds a
// history (N_h >= 1, a finite A in [0, 1], a valid depth) and its point,
// rebuilt from its stored depth, lies on p's plane: |n_q . (h_p - q)| <
// cPlaneTolerance * depth (n_q the normal turned into last frame's view). A
// texel that saw another surface (a disocclusion: the wall a box uncovers)
// fails the plane test; the kept weights are renormalised, and where none is
// kept the pixel restarts (N = 1, A = a_t). A plane test, not a depth test:
// on a floor seen at a grazing angle the depth between neighbouring texels
// differs by far more than the plane distance does (zero on the plane).
// Within 1/1024 px of a texel centre the read snaps to it, so that a still
// camera reads its own texel alone (no drift of neighbours into the mean).
//
// Guards: cHistoryValid < 0.5 (the graph's first frame, a camera cut, or
// no compositor_logic) -> restart; background -> (1, 0, 0, 1): no history,
// and never a reprojection target; q behind the eye, NaN or Inf -> restart;
// off-screen taps (outside last frame's viewport) -> weight 0; history
// texels NaN, Inf, outside [0, 1], N_h < 1 or N_h > 1e6, W_h not in (0, 1e30)
// -> weight 0; a zero
// or NaN stored normal -> the direction to the eye (the plane test then
// tests depth along the ray); cMaxFrames NaN or < 1 -> 32, clamped to
// [1, 1e4]; cMovingFrames NaN or < 1 -> 4, at most cMaxFrames; cPlaneTolerance NaN or <= 0 -> 0.01; a_t NaN -> 1, clamped.

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#include "SSAOReprojection.glsl"

uniform sampler2D sOcclusion;        // this frame's accessibility (.r), its weight (.g)
uniform float cMaxFrames;            // the cap on N, default 32
uniform float cMovingFrames;         // the cap where the history moved, default 4
uniform float cPlaneTolerance;       // plane distance allowed, of the depth, default 0.01
uniform float cRatioOfSums;          // 1: frames weighted by the occlusion's .g (GTAO's open visibility)

out vec4 fragColour;

void main()
{
    setupCamera();
    vec2 uv = gl_FragCoord.xy * gInvViewport;
    float z = gbufferViewDepth(uv);
    vec2 occ = textureLod(sOcclusion, uv, 0.0).rg;
    float cur = saneAO(occ.x);
    float wCur = cRatioOfSums >= 0.5 && occ.y > 0.0 && occ.y < 1.0e30 ? occ.y : 1.0;
    if (!validDepth(z)) {
        fragColour = vec4(1.0, 0.0, 0.0, 1.0);
        return;
    }
    float cap = cMaxFrames >= 1.0 ? min(cMaxFrames, 1.0e4) : 32.0;
    float tolRel = cPlaneTolerance > 0.0 ? min(cPlaneTolerance, 1.0e3) : 0.01;

    vec3 p = viewRay(gl_FragCoord.xy) * z;
    vec3 n = gbufferNormal(uv);
    vec3 toEye = -p / length(p);
    n = dot(n, n) > 0.25 ? n : toEye;          // also false for NaN
    bool still;
    vec4 acc = reprojectedHistory(p, n, tolRel, still);
    bool kept = acc.x > 1.0e-3;
    float hN = kept ? acc.z / acc.x : 0.0;
    float hW = kept ? acc.w / acc.x : wCur;
    float hS = kept ? acc.y / acc.x : cur * wCur;
    // a history read between texels is a bilinear blend of them: read
    // again every frame it blurs, the more the longer it is kept (on a slow
    // orbit the mean of 32 frames fell to the single frame's accuracy)
    float moving = cMovingFrames >= 1.0 ? min(cMovingFrames, cap) : min(4.0, cap);
    float frames = min(hN + 1.0, still ? cap : moving);
    float S = hS + (cur * wCur - hS) / frames;
    float W = hW + (wCur - hW) / frames;
    float a = saneAO(S / W);
    fragColour = vec4(a, frames, z, W);
}
