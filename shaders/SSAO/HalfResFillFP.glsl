#version 330 core
// SSAO/Post/Temporal/HalfRes/Fill_fp: the output of temporally upsampled
// half resolution, a cheap filter of its accumulation (HalfResTemporalFP.glsl's
// (A, N, view depth, W)) over the pixel's 3x3 neighbourhood: the ratio of
// the taps' sums, each tap weighted by
//   tent (4 at the centre, 2 beside, 1 at the corners) x its samples N (a
//   tap with the upsample alone, N < 1, counts cFillPrior) x its open
//   weight W x 1 / (1 + (d / (cPlaneTolerance z))^2),
// d the tap's distance from the pixel's tangent plane (its point rebuilt
// from its stored depth). Weighting by N is what a temporally upsampled
// picture needs: a pixel that has just restarted, or whose phase has not
// come yet, takes its neighbours' samples, and one with many samples
// counts for them. The history is untouched (this is the display only),
// so the accumulation still converges to each pixel's own samples.
// cFillCentre > 0 multiplies the centre's weight by 1 + cFillCentre N^2,
// so that the display converges to the pixel's own samples too: measured
// worse at every N (docs/ssao.md, "Temporally upsampled half resolution"),
// default 0. Reads the accumulation's depth: no G-buffer depth fetch per tap.
//
// Guards: background -> 1; taps on background, NaN or W not in (0, 1e30)
// -> weight 0 (off screen, clamp addressing repeats the edge: taps of the
// window again); no weight left -> the pixel's own A; cFillPrior and cFillCentre NaN or negative -> 0; cPlaneTolerance
// as HalfResTemporalFP.glsl's.

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"

uniform sampler2D sAccum;            // (A, N, view depth, W)
uniform float cFillCentre;           // the centre's extra weight per own sample squared, default 0
uniform float cFillPrior;            // a tap with only the upsample counts this many samples, default 1
uniform float cPlaneTolerance;       // of the depth

out vec4 fragColour;

float gPrior;        // cFillPrior, guarded
vec2 gFrag;          // this pixel's centre
// the plane distance of a tap at offset o with depth zt, over the tolerance:
// zt (n . viewRay(frag + o)) - n . p, the ray's dot linear in o
float gNRay, gNx, gNy, gNp;

// One tap at offset o (pixels) with weight k: (w A, w).
vec2 tap(vec2 o, float k)
{
    vec4 h = textureLod(sAccum, (gFrag + o) * gInvViewport, 0.0);
    // the accumulation pass guards what it writes; W > 0 also fails NaN.
    // Off screen, clamp addressing repeats the edge's texels: taps of the
    // window, weighted twice (no test per tap)
    bool ok = validDepth(h.b) && h.a > 0.0 && h.a < 1.0e30;
    float d = h.b * (gNRay + o.x * gNx + o.y * gNy) - gNp;
    float c = h.g >= 1.0 ? h.g : gPrior;
    float w = ok ? k * c * h.a / (1.0 + d * d) : 0.0;
    return vec2(w * h.r, w);
}

void main()
{
    setupCamera();
    vec2 uv = gl_FragCoord.xy * gInvViewport;
    vec4 c = textureLod(sAccum, uv, 0.0);
    float z = c.b;
    if (!validDepth(z)) {
        fragColour = vec4(1.0);
        return;
    }
    gFrag = gl_FragCoord.xy;
    vec3 ray = viewRay(gFrag);
    vec3 p = ray * z;
    vec3 n = gbufferNormal(uv);
    n = dot(n, n) > 0.25 ? n : -p / length(p);
    float tolRel = cPlaneTolerance > 0.0 ? min(cPlaneTolerance, 1.0e3) : 0.01;
    float invTol = 1.0 / (tolRel * z);
    gNRay = dot(n, ray) * invTol;
    gNx = n.x * gRayScale.x * invTol;
    gNy = n.y * gRayScale.y * invTol;
    gNp = dot(n, p) * invTol;
    gPrior = cFillPrior > 0.0 ? cFillPrior : 0.0;
    // the centre from its own fetch: on its plane (d = 0)
    float centre = 4.0 * (1.0 + (cFillCentre > 0.0 ? cFillCentre : 0.0) * c.g * c.g);
    float wc = c.a > 0.0 && c.a < 1.0e30 ? centre * (c.g >= 1.0 ? c.g : gPrior) * c.a : 0.0;
    // written out (a loop's body costs about 2x on llvmpipe, SSAOCommon.glsl)
    vec2 sum = vec2(wc * c.r, wc)
             + tap(vec2(-1.0, 0.0), 2.0) + tap(vec2(1.0, 0.0), 2.0)
             + tap(vec2(0.0, -1.0), 2.0) + tap(vec2(0.0, 1.0), 2.0)
             + tap(vec2(-1.0, -1.0), 1.0) + tap(vec2(1.0, -1.0), 1.0)
             + tap(vec2(-1.0, 1.0), 1.0) + tap(vec2(1.0, 1.0), 1.0);
    float a = sum.y > 1.0e-12 ? sum.x / sum.y : c.r;
    fragColour = vec4(saneAO(a));
}
