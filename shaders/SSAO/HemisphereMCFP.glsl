#version 330 core
// SSAO/HemisphereMC_fp: Monte Carlo integration over the normal-aligned
// hemisphere, after Ritschel, Grosch and Seidel, "Approximating Dynamic
// Global Illumination in Image Space", I3D 2009 (the AO part of SSDO), with
// the sample distances of the seed document's eq. (1).
//
// What it computes: accessibility A(p) = (1/pi) * integral over the
// hemisphere of V(p, w) cos(theta) dw, where V is approximated by testing one
// point per direction against the depth buffer.
// Estimator: n directions w_i, cosine-distributed in the +z hemisphere of the
// tangent frame (so pdf = cos(theta)/pi and the estimator is the plain mean
// of V), placed at distances d_i = r ((i+1)/n)^e (e = cSampleLengthExponent;
// e = 1 is the seed's d_i = (i+1) r / n):
//   A = 1 - (1/n) sum_i O_i,
//   O_i = 1 if the surface seen through s_i = p + d_i w_i is in front of s_i
//         and above p's tangent plane, faded out when that surface lies
//         between r and 2r in front of the sample (a distant occluder does
//         not enclose the hemisphere), 0 otherwise.
// Interleaved sampling: one kernel of 32 cosine-distributed directions (row 0
// of ssao_hemisphere_kernels_32x16.png, compiled in as constants by
// SSAOKernels.glsl) turned about the normal by the pixel's angle in the 4x4
// tile (tileRotation): 16 evenly turned copies, which a 4x4 box filter
// averages into 512 directions. Counts other than 32 read rows i / 32 of the
// texture (up to 512 directions, turned the same way): the same directions
// for the first 32.
// Positions are rebuilt from the depth of surface 2 (no read of surface 1);
// the normal is surface 0's.
//
// Two forms of one estimator. Compiled as it is, the shader is the plain
// loop above: n directions read from the kernel texture, d_i by pow. With
// SSAO_UNROLLED 1 (the program's preprocessor_defines, what the sample
// runs) it is the llvmpipe-fast specialisation: the default 32 samples are a
// loop of constant length over the constant directions of row 0
// (SSAOKernels.glsl), unrolled and constant-folded, each one R32F fetch and
// about 30 operations with no branch (selects only); other settings add the
// general loop, whose trip count is 0 by default (llvmpipe runs every side
// of every branch, so an if cannot choose the fast path). Both give the same
// occlusion (tests/shaders/test_ssao_unrolled.py).
//
// Guards: background / NaN / Inf centre depth -> 1; zero or non-finite
// normal -> the normal of the pixel quad's surface (else the direction to
// the eye); a normal facing away is mirrored onto the eye's side; kernel
// directions are used as decoded (the generator keeps z >= 1/255); samples
// off screen, behind the eye, or on background / invalid depth are
// unoccluded; the occluder must stand above the tangent plane by a margin
// (depth quantisation and the sub-pixel mismatch between a sample and the
// pixel centre it reads would otherwise self-occlude slanted planes); radius
// <= 0 or non-finite -> 1; count clamped to 1..256 (0 = unset -> 32);
// exponent NaN -> 1, clamped to [0, 16]; march steps clamped to 0..16;
// output NaN -> 1, else clamped to [0, 1].
// Option (issue 13): cMarchSteps = M > 0 marches each direction at M points
// r (j+1)/M and counts it blocked if any point is (the reference's binary
// visibility within r; the seed's one point per direction at d_i tests
// occlusion within d_i only). It runs the general loop (M fetches per
// direction); the default M = 0 is the paper's form, unchanged.

#ifndef SSAO_UNROLLED
#define SSAO_UNROLLED 0
#endif

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#if SSAO_UNROLLED
#include "SSAOKernels.glsl"
#endif

uniform sampler2D sKernel;           // 32x16 hemisphere directions, 0.5 + 0.5 v

uniform float cSampleLengthExponent;     // 0..5, default 1
uniform float cSampleCount;              // 1..256, default 32 (0 = unset)
uniform float cMarchSteps;               // 0 = one point per direction (default), 1..16

out vec4 fragColour;

#define MAX_SAMPLES 256
#define KERNEL_SIZE 32
const float BIAS_OF_RADIUS = 0.02;

// Per-pixel state of the sample test (set once in main). Points are kept
// in "h-space", h(v) = (v.x gUvScale.x, v.y gUvScale.y, -v.z), the linear
// part of the projection: uv = h.xy / h.z + 0.5 and h.z is the view depth,
// so a sample costs 9 multiply-adds, one reciprocal and two more.
vec3 gH;             // h(p)
vec3 gHt, gHb, gHn;  // h of the turned tangent frame, scaled by the radius r
vec3 gPlane;         // n . (pixel-centre ray) = dot(floor(uv * size), gPlane.xy) + gPlane.z
float gPlaneLimit;   // n . p + margin: a surface at or below it does not occlude
float gTol;          // margin in depth
float gInvR;

// O_i for tangent-space direction k at distance f r (f in (0, 1]).
float occlusionAt(vec3 k, float f)
{
    vec3 h = gH + gHt * (k.x * f) + gHb * (k.y * f) + gHn * (k.z * f);
    vec2 uv = h.xy * (1.0 / h.z) + 0.5;
    // off screen: the border reads 0, background, i.e. no occluder known
    float zq = gbufferViewDepth(uv);
    // the visible surface there, q = (pixel-centre ray) * zq, occludes when
    // it is in front of the sample and above p's tangent plane
    // (n . q > n . p + margin); a sample behind the eye has h.z < 0 and
    // fails gap > 0
    vec2 cell = floor(uv * gViewport);
    float nq = (cell.x * gPlane.x + cell.y * gPlane.y + gPlane.z) * zq;
    float gap = h.z - zq;
    bool occludes = zq > 0.0 && nq > gPlaneLimit && gap > gTol;
    // range check: a surface between r and 2r in front of the sample fades out
    return occludes ? clamp(2.0 - gap * gInvR, 0.0, 1.0) : 0.0;
}

void main()
{
    SurfacePoint s = surfacePoint();     // before any branch: it takes derivatives
    float z = s.z;
    vec3 p = s.p;
    if (!validDepth(z)) {
        fragColour = vec4(1.0);
        return;
    }
    float r = sampleRadius(z);
    if (!(r > 0.0)) {
        fragColour = vec4(1.0);
        return;
    }
    vec3 n = facingNormal(s.stored, -normalize(p), s.face);
    vec3 t, b;
    tangentFrame(n, t, b);
    vec2 rot = tileRotation(gl_FragCoord.xy);
    vec3 hScale = vec3(gUvScale, -1.0);
    gH = p * hScale;
    gHt = (t * rot.x + b * rot.y) * (r * hScale);
    gHb = (b * rot.x - t * rot.y) * (r * hScale);
    gHn = n * (r * hScale);
    gTol = BIAS_OF_RADIUS * r + SSAO_DEPTH_EPSILON * z;
    gInvR = 1.0 / r;
    vec2 centre0 = 0.5 * gRayScale + gRayBias;   // pixel (0, 0)'s centre ray
    gPlane = vec3(n.xy * gRayScale, dot(n.xy, centre0) - n.z);
    gPlaneLimit = dot(n, p) + gTol;

    int count = cSampleCount > 0.5 ? clamp(int(cSampleCount + 0.5), 1, MAX_SAMPLES) : KERNEL_SIZE;
    float e = clamp(isnan(cSampleLengthExponent) ? 1.0 : cSampleLengthExponent, 0.0, 16.0);
    int march = cMarchSteps > 0.5 ? clamp(int(cMarchSteps + 0.5), 1, 16) : 0;
#if !SSAO_UNROLLED
    // A = 1 - (1/n) sum_i O_i, direction i of the kernel texture at d_i
    float occlusion = 0.0;
    for (int i = 0; i < count; ++i) {
        vec3 k = texelFetch(sKernel, ivec2(i & 31, (i >> 5) & 15), 0).xyz * 2.0 - 1.0;
        float o = march == 0 ? occlusionAt(k, pow(float(i + 1) / float(count), e)) : 0.0;
        // marching (cMarchSteps): the direction is blocked if any of its
        // points at r (j+1)/M is, the reference's visibility within r
        // instead of one point's at d_i
        for (int j = 0; j < march; ++j)
            o = max(o, occlusionAt(k, float(j + 1) / float(march)));
        occlusion += o;
    }
#else
    // llvmpipe runs every side of every branch, so the default (32 samples,
    // e = 1) is computed at the top level, unrolled over constants, always;
    // other settings add a loop whose trip count is 0 by default.
    bool fast = count == KERNEL_SIZE && e == 1.0 && march == 0;
    float occlusion = 0.0;
    for (int i = 0; i < KERNEL_SIZE; ++i)
        occlusion += occlusionAt(HEMISPHERE_KERNEL[i], float(i + 1) / float(KERNEL_SIZE));
    float other = 0.0;
    int loops = fast ? 0 : count;
    float step_ = 1.0 / float(count);
    for (int i = 0; i < loops; ++i) {
        vec3 k = texelFetch(sKernel, ivec2(i & 31, (i >> 5) & 15), 0).xyz * 2.0 - 1.0;
        // d_i = r ((i+1)/n)^e, to 1e-3 (fastExp2, fastLog2)
        float o = march == 0 ? occlusionAt(k, fastExp2(e * fastLog2(float(i + 1) * step_)))
                             : 0.0;
        // marching (cMarchSteps): the direction is blocked if any of its
        // points at r (j+1)/M is, the reference's visibility within r
        // instead of one point's at d_i
        for (int j = 0; j < march; ++j)
            o = max(o, occlusionAt(k, float(j + 1) / float(march)));
        other += o;
    }
    occlusion = fast ? occlusion : other;
#endif
    float ao = saneAO(1.0 - occlusion / float(count));
    fragColour = vec4(ao, ao, ao, 1.0);
}
