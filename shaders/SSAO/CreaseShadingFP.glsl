#version 330 core
// SSAO/CreaseShading_fp: ambient occlusive crease shading after Fox and
// Compton, "Ambient Occlusive Crease Shading" (2007/2008).
//
// What it computes: how much the neighbourhood of p rises above p's tangent
// plane, from normals and positions only. For each neighbour q_i (a pixel of
// a regular screen-space kernel) the crease term is the cosine between p's
// normal and the direction to q_i, less a minimum crease so that gently
// curved or tessellated surfaces stay open:
//   c_i = max(0, dot(n, normalize(q_i - p)) - cMinimumCrease)
//   O   = sum_i cBias * c_i * range(|q_i - p|)
//   A   = 1 - O / cAverager
// range() keeps neighbours within cRange world units and fades them out by
// 2 cRange (a distant surface seen next to p is not a crease).
// Kernel: regular, stippled, diamond shaped, screen space (no randomness, so
// no noise and no filter needed): the pixels (dx, dy) with |dx| + |dy| = 2m,
// m = 1..CREASE_RINGS, i.e. every other diamond ring of a checkerboard
// stipple; ring m has 8m pixels, so the default 2 rings give 8 + 16 = 24
// samples (seed Table 1), spaced cKernelSize pixels apart.
//
// Two forms of one estimator. Compiled as it is, the shader is the plain
// loop over the rings (CREASE_RINGS, a compile-time define, default 2). With
// SSAO_UNROLLED 1 (the program's preprocessor_defines, what the sample runs)
// the default 2 rings are written out (a loop that stays a loop costs 2x on
// llvmpipe), with no branch; each sample is one R32F fetch of surface 2 and
// about 30 operations. Both sum the same samples in the same order
// (tests/shaders/test_ssao_unrolled.py).
//
// Guards: background / invalid centre -> 1; bad normal -> toward the eye,
// normals facing away mirrored; neighbours off screen (the border reads 0),
// on background or with invalid depth are skipped; coincident neighbours (distance below the depth
// precision) are skipped instead of normalising a zero vector; cAverager <=
// 0 falls back to the sample count; kernel size clamped to [0, 64] pixels;
// output NaN -> 1, else clamped to [0, 1].

#ifndef SSAO_UNROLLED
#define SSAO_UNROLLED 0
#endif

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"


uniform float cMinimumCrease;        // 0..1, default 0.2
uniform float cRange;                // world units, 0..10, default 1
uniform float cBias;                 // 0..2, default 1
uniform float cAverager;             // 0..100, default 24
uniform float cKernelSize;           // pixels between kernel points, 0..10, default 3

out vec4 fragColour;

#ifndef CREASE_RINGS
#define CREASE_RINGS 2
#endif

// Per-pixel state (set once in main).
vec3 gP;
vec3 gN;
vec2 gUv;            // the pixel's texture coordinates
vec2 gStepUv;        // one kernel step (cKernelSize pixels) in texture coordinates
float gMinCrease;
float gInvRange;
float gEps2;         // (depth precision)^2: closer neighbours are the pixel itself

// The crease term of the kernel point (dx, dy) kernel steps away.
float creaseAt(vec2 o)
{
    vec2 uv = gUv + o * gStepUv;
    float zq = gbufferViewDepth(uv);
    vec3 delta = pixelCentreRay(uv) * zq - gP;
    float len2 = dot(delta, delta);
    float invLen = inversesqrt(len2);
    float crease = max(dot(gN, delta) * invLen - gMinCrease, 0.0);
    // 1 - smoothstep(range, 2 range, |delta|), written out so that a zero
    // range (smoothstep's edges equal: undefined) keeps nothing
    float tr = clamp(len2 * invLen * gInvRange - 1.0, 0.0, 1.0);
    float inRange = 1.0 - tr * tr * (3.0 - 2.0 * tr);
    // a neighbour: geometry (not background, off screen, NaN or Inf), not
    // the pixel itself
    bool ok = zq > 0.0 && len2 > gEps2 && len2 < 1.0e38;
    return ok ? crease * inRange : 0.0;
}

// Ring m of the stippled diamond: the 8m pixels with |dx| + |dy| = 2m, as
// k = 2m steps along one side and its three quarter turns.
#define QUAD(o) creaseAt(o) + creaseAt(vec2(-(o).y, (o).x)) + creaseAt(-(o)) + creaseAt(vec2((o).y, -(o).x))

void main()
{
    SurfacePoint s = surfacePoint();     // before any branch: it takes derivatives
    vec2 uv = s.uv;
    float z = s.z;
    vec3 p = s.p;
    if (!validDepth(z)) {
        fragColour = vec4(1.0);
        return;
    }
    gP = p;
    gN = facingNormal(s.stored, -normalize(p), s.face);
    gUv = uv;
    float spacing = clamp(isnan(cKernelSize) ? 3.0 : cKernelSize, 0.0, 64.0);
    gStepUv = spacing * gInvViewport;
    gMinCrease = clamp(isnan(cMinimumCrease) ? 0.2 : cMinimumCrease, 0.0, 1.0);
    float range = clamp(isnan(cRange) ? 1.0 : cRange, 0.0, 1.0e30);
    gInvRange = range > 0.0 ? 1.0 / range : 1.0e30;
    float eps = SSAO_DEPTH_EPSILON * length(p);
    gEps2 = eps * eps;
    float strength = isnan(cBias) ? 1.0 : cBias;

    float occlusion = 0.0;
#if SSAO_UNROLLED && CREASE_RINGS == 2
    // ring 1 (k = 2): (2, 0), (1, 1); ring 2 (k = 4): (4, 0), (3, 1), (2, 2), (1, 3)
    occlusion += QUAD(vec2(2.0, 0.0)) + QUAD(vec2(1.0, 1.0));
    occlusion += QUAD(vec2(4.0, 0.0)) + QUAD(vec2(3.0, 1.0)) + QUAD(vec2(2.0, 2.0))
               + QUAD(vec2(1.0, 3.0));
#else
    // ring m: k = 2m steps along one side, its three quarter turns by QUAD
    for (int m = 1; m <= CREASE_RINGS; ++m) {
        int k = 2 * m;
        for (int j = 0; j < k; ++j) {
            vec2 o = vec2(float(k - j), float(j));
            occlusion += QUAD(o);
        }
    }
#endif
    occlusion *= strength;
    int count = 4 * CREASE_RINGS * (CREASE_RINGS + 1);
    float averager = cAverager > 0.0 ? cAverager : float(count);
    float ao = saneAO(1.0 - occlusion / averager);
    fragColour = vec4(ao, ao, ao, 1.0);
}
