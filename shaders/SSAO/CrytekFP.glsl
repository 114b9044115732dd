#version 330 core
// SSAO/Crytek_fp: screen-space ambient occlusion after Kajalin, "Screen
// Space Ambient Occlusion", ShaderX7 (2009), Crytek's original technique.
//
// What it computes: the fraction of a sphere of radius r around the
// fragment's view-space point p that lies in front of the depth buffer
// (in empty space), estimated from n point samples s_i = p + l_i R u_i:
//   a = (1/n) sum_i A(s_i),   A = 1 if s_i is in front of the depth buffer,
//                                 0 if behind it (inside geometry), 1/2 on
//                                 it (a linear ramp over a thin band),
//                                 cDefaultAccessibility if the surface that
//                                 hides s_i is a distant occluder (closer to
//                                 the eye than the sphere), whose far side is
//                                 unknown to a depth buffer.
// The test is on depth (surface 2, one float per sample). Where a sample
// lies relative to the surface is measured against the tangent plane, with
// p's normal, through the surface point q the sample's pixel holds: exact on
// planes whatever the slope (the depth buffer knows the depth at pixel
// centres only), and the same verdict as a depth test elsewhere; the
// estimator itself is Kajalin's.
// Kernel: a regular one, "shells" of the 8 cube-corner directions, shell g
// turned by a fixed rotation so that n samples cover 8 * ceil(n/8) distinct
// directions (corner c and c ^ 1 are antipodes, so a partial shell stays as
// balanced as it can); each shell is centrally symmetric, so on a plane
// exactly half of every full shell lies behind the surface. The whole
// kernel is reflected per pixel by a random unit vector R (one fetch per
// fragment from a 4x4 wrap-addressed texture, i.e. interleaved over a 4x4
// tile).
// Sample lengths grow geometrically from s0 r to r (s0 = cOffsetScale):
//   closed form  l_i = r s0^(1 - (i+1)/n)                (default)
//   iterative    l_0 = r s0 q, l_(i+1) = l_i q, q = s0^(-1/n)
//                (Kajalin's scheme, l *= q per sample; select with
//                 cIterativeScaling = 1 to compare: same sequence, computed by
//                 repeated multiplication, which the seed suspected of
//                 numeric trouble for small s0 and large n)
// Kajalin's growth factor 1 + 2.4/n is the special case s0 = (1+2.4/n)^-n.
// Mapping to accessibility: a plane gives a = 1/2 and convex edges a > 1/2,
// so the output is piecewise linear through (0, 0), (1/2, 1 - h/2), (1, 1)
// with h = cEdgeHighlight: h = 0 gives min(2a, 1) (open plane = unoccluded),
// h = 1 gives a itself (planes half grey, convex edges highlighted).
//
// Two forms of one estimator. Compiled as it is, the shader is the plain
// loop: sample i in direction kernelDirection(i) at length l_i by exp2.
// With SSAO_UNROLLED 1 (the program's preprocessor_defines, what the sample
// runs) it is the llvmpipe-fast specialisation: the default 32 samples are
// written out (SAMPLE/SHELL macros) over the constant shell directions, their
// lengths by binary powers of q = s0^(-1/32) (q from five square roots; at
// most six products per sample, no exp2), each sample one R32F fetch and
// about 35 operations (one of them the ramp's reciprocal) with no branch;
// other counts and the iterative form add the loop, whose trip count is 0 by
// default (llvmpipe runs every side of every branch). Both give the same
// occlusion (tests/shaders/test_ssao_unrolled.py).
//
// Guards: background or non-finite centre depth -> 1; samples off screen
// (the border reads 0) or on background -> visible (nothing there known), so
// an antipodal pair cut by the screen's edge can only brighten, never darken,
// a plane; samples behind the eye -> visible; sample count clamped to
// 1..MAX_SAMPLES (0 = unset -> 32); s0 clamped to [1e-6, 1]; radius <= 0 or
// non-finite -> 1; zero random vector -> fixed axis; output NaN -> 1, else
// clamped to [0, 1].

#ifndef SSAO_UNROLLED
#define SSAO_UNROLLED 0
#endif

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"

uniform sampler2D sRotation;         // 4x4 unit vectors, 0.5 + 0.5 v, wrap

uniform float cOffsetScale;              // first sample length / r, default 0.01
uniform float cDefaultAccessibility;     // 0..1, default 0.5
uniform float cEdgeHighlight;            // 0..1, default 0
uniform float cSampleCount;              // 1..256, default 32 (0 = unset)
uniform float cIterativeScaling;         // > 0.5: Kajalin's iterative lengths

out vec4 fragColour;

#define MAX_SAMPLES 256
#define KERNEL_SIZE 32
// Half width of the band, as a fraction of a sample's length, in which a
// sample counts as on the surface (curvature between pixel centres); depth
// quantisation adds SSAO_DEPTH_EPSILON. The band is symmetric (see sampleA).
const float BIAS_OF_LENGTH = 0.01;

// Shell g of the kernel is the cube-corner set turned by a fixed rotation:
// the golden angle about z, then g * 0.6 rad about x, so shells do not line up.
mat3 shellRotation(int g)
{
    float a = float(g) * 2.39996323;
    float b = float(g) * 0.6;
    float ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b);
    mat3 rz = mat3(ca, sa, 0.0, -sa, ca, 0.0, 0.0, 0.0, 1.0);
    mat3 rx = mat3(1.0, 0.0, 0.0, 0.0, cb, sb, 0.0, -sb, cb);
    return rx * rz;
}

// Unit direction of sample i: corner (i & 7) of shell i / 8; corners c and
// c ^ 1 are antipodes.
vec3 kernelDirection(int i)
{
    int c = i & 7;
    vec3 corner = vec3(1.0, (c & 4) != 0 ? -1.0 : 1.0, (c & 2) != 0 ? -1.0 : 1.0);
    corner = (c & 1) != 0 ? -corner : corner;
    return shellRotation(i >> 3) * (corner * 0.57735027);
}

// Per-pixel state (set once in main); points in h-space as in HemisphereMC:
// h(v) = (v.xy gUvScale, -v.z), uv = h.xy / h.z + 0.5.
vec3 gH;             // h(p)
vec3 gPl;            // the pixel's random reflection plane (unit)
vec3 gHpl;           // h(gPl)
vec3 gN;             // p's unit normal
float gNp;           // n . p
float gNpl;          // n . pl
vec3 gPlane;         // n . (pixel-centre ray) = dot(floor(uv * size), gPlane.xy) + gPlane.z
float gDistantZ;     // depth in front of which an occluder is distant: z_p - r
float gInvR;
float gDepthTol;
float gDefaultA;

// A(s) for kernel direction dir (unit, unreflected) at length l.
float sampleA(vec3 dir, float l)
{
    // reflect about the pixel's plane: dir - 2 (pl . dir) pl, in h-space
    float k = -2.0 * dot(gPl, dir);
    vec3 hdir = dir * vec3(gUvScale, -1.0);
    vec3 h = gH + (hdir + gHpl * k) * l;
    vec2 uv = h.xy * (1.0 / h.z) + 0.5;
    float zq = gbufferViewDepth(uv);
    // signed distance of the sample above the tangent plane (normal n) through
    // the visible surface q at its pixel: > 0 in front of the surface
    vec2 cell = floor(uv * gViewport);
    float nq = (cell.x * gPlane.x + cell.y * gPlane.y + gPlane.z) * zq;
    float above = gNp + (dot(gN, dir) + k * gNpl) * l - nq;
    // visible in front of the surface, hidden behind it, with a linear ramp
    // over +-band where the two cannot be told apart: a sample on the
    // surface counts 1/2, so a sample and its antipode on a plane sum to 1
    float visible = clamp(0.5 + above * (0.5 / (BIAS_OF_LENGTH * l + gDepthTol)), 0.0, 1.0);
    // hidden: by local geometry, or by a distant occluder in front of the
    // whole sphere, whose thickness the depth buffer cannot tell
    float distant = clamp((gDistantZ - zq) * gInvR, 0.0, 1.0);
    float a = visible + (1.0 - visible) * distant * gDefaultA;
    // nothing known there (background, off screen) or behind the eye: visible
    return (zq > 0.0 && h.z > 0.0) ? a : 1.0;
}

#if SSAO_UNROLLED
// q^k for 1 <= k < 64 from the powers q^(2^b): at most six products (a
// constant k folds the selection away; scalars, not an array, so that the
// compiler sees through it).
vec3 gQLow;          // q, q^2, q^4
vec3 gQHigh;         // q^8, q^16, q^32

float powBinary(int k)
{
    return ((k & 1) != 0 ? gQLow.x : 1.0) * ((k & 2) != 0 ? gQLow.y : 1.0)
         * ((k & 4) != 0 ? gQLow.z : 1.0) * ((k & 8) != 0 ? gQHigh.x : 1.0)
         * ((k & 16) != 0 ? gQHigh.y : 1.0) * ((k & 32) != 0 ? gQHigh.z : 1.0);
}

// The 32-sample path, written out: Mesa unrolls only loops of at most about
// 26 instructions per iteration, and a loop that stays a loop costs 2x here.
#define SAMPLE(i) sum += sampleA(kernelDirection(i), base * powBinary((i) + 1));
#define SHELL(g) SAMPLE(8 * g) SAMPLE(8 * g + 1) SAMPLE(8 * g + 2) SAMPLE(8 * g + 3) \
                 SAMPLE(8 * g + 4) SAMPLE(8 * g + 5) SAMPLE(8 * g + 6) SAMPLE(8 * g + 7)
#endif

void main()
{
    SurfacePoint s = surfacePoint();     // before any branch: it takes derivatives
    float z = s.z;
    vec3 p = s.p;
    float r = sampleRadius(z);
    if (!validDepth(z) || !(r > 0.0)) {
        fragColour = vec4(1.0);
        return;
    }
    vec3 n = facingNormal(s.stored, -normalize(p), s.face);
    vec3 plane = textureLod(sRotation, (vec2(ivec2(gl_FragCoord.xy) & 3) + 0.5) * 0.25, 0.0).xyz
                 * 2.0 - 1.0;
    float plen = length(plane);
    plane = plen > 1.0e-3 ? plane / plen : vec3(0.0, 0.0, 1.0);

    vec3 hScale = vec3(gUvScale, -1.0);
    gH = p * hScale;
    gPl = plane;
    gHpl = plane * hScale;
    gN = n;
    gNp = dot(n, p);
    gNpl = dot(n, plane);
    vec2 centre0 = 0.5 * gRayScale + gRayBias;   // pixel (0, 0)'s centre ray
    gPlane = vec3(n.xy * gRayScale, dot(n.xy, centre0) - n.z);
    gDistantZ = z - r;
    gInvR = 1.0 / r;
    gDepthTol = SSAO_DEPTH_EPSILON * z;
    gDefaultA = clamp(isnan(cDefaultAccessibility) ? 0.5 : cDefaultAccessibility, 0.0, 1.0);

    int count = cSampleCount > 0.5 ? clamp(int(cSampleCount + 0.5), 1, MAX_SAMPLES) : KERNEL_SIZE;
    float s0 = clamp(isnan(cOffsetScale) ? 0.01 : cOffsetScale, 1.0e-6, 1.0);
    bool iterative = cIterativeScaling > 0.5;
#if !SSAO_UNROLLED
    // a = (1/n) sum_i A(p + l_i R u_i): closed-form lengths l_i = r s0^(1 - (i+1)/n),
    // or Kajalin's iterative l_(i+1) = l_i q, q = s0^(-1/n)
    float logS0 = log2(s0);
    float q = exp2(-logS0 / float(count));
    float len = r * s0;
    float sum = 0.0;
    for (int i = 0; i < count; ++i) {
        len *= q;
        float l = iterative ? len : r * exp2(logS0 * (1.0 - float(i + 1) / float(count)));
        sum += sampleA(kernelDirection(i), l);
    }
    float a = sum / float(count);
#else
    // llvmpipe runs every side of every branch: the default (32 samples,
    // closed-form lengths) is computed at the top level, unrolled over the
    // constant directions, always; other settings add a loop whose trip
    // count is 0 by default
    bool fast = count == KERNEL_SIZE && !iterative;

    // l_i = r s0 q^(i+1), q = s0^(-1/32): q by five square roots (exact to
    // rounding, no log2/exp2 per pixel), q^(i+1) by binary powers
    float root = sqrt(sqrt(sqrt(sqrt(sqrt(s0)))));
    float q = 1.0 / root;
    float q2 = q * q;
    float q4 = q2 * q2;
    float q8 = q4 * q4;
    float q16 = q8 * q8;
    gQLow = vec3(q, q2, q4);
    gQHigh = vec3(q8, q16, q16 * q16);
    float base = r * s0;
    float sum = 0.0;
    SHELL(0) SHELL(1) SHELL(2) SHELL(3)

    // other counts, and Kajalin's iterative lengths l *= q: a loop
    float other = 0.0;
    int loops = fast ? 0 : count;
    float len = base;
    for (int i = 0; i < loops; ++i) {
        float logS0 = log2(s0);
        float qn = exp2(-logS0 / float(count));
        len *= qn;
        float l = iterative ? len : r * exp2(logS0 * (1.0 - float(i + 1) / float(count)));
        other += sampleA(kernelDirection(i), l);
    }
    float a = (fast ? sum : other) / float(count);
#endif

    float hl = clamp(isnan(cEdgeHighlight) ? 0.0 : cEdgeHighlight, 0.0, 1.0);
    float mid = 1.0 - 0.5 * hl;
    float ao = a <= 0.5 ? 2.0 * a * mid : mid + (a - 0.5) * 2.0 * (1.0 - mid);
    ao = saneAO(ao);
    fragColour = vec4(ao, ao, ao, 1.0);
}
