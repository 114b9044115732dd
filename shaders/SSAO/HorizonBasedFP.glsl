#version 330 core
// SSAO/HorizonBased_fp: horizon-based ambient occlusion after Bavoil and
// Sainz, "Image-Space Horizon-Based Ambient Occlusion", ShaderX7 (2009)
// (also Bavoil, Sainz and Dimitrov, SIGGRAPH 2008 talk).
//
// What it computes: for N_d directions theta in the image plane, the horizon
// angle h(theta) of the depth field seen from p, found by marching N_s steps
// along the direction, and the tangent angle t(theta) of p's tangent plane in
// the same slice; the occlusion is
//   AO = 1/(2 pi) * integral over theta of (sin h - sin t) W dtheta,
// estimated per direction as the sum of the increments sin h_j - sin h_(j-1)
// each time a step raises the horizon, weighted by the attenuation
// W(r_j) = 1 - (r_j / r)^2 of that step's distance (the paper's per-sample
// attenuation), and averaged over the directions. Output 1 - AO.
// Elevations are measured in the slice through the eye that contains the
// screen direction (spanned by the view vector v and the image-plane
// direction D); the tangent direction of the slice is T = (n.v) D - (n.D) v
// with elevation t, sin t = -(n.D) / |n in slice|; a step's elevation is
// h = t + beta with beta its angle above T (see the loop), which equals
// Bavoil and Sainz's dot(H, v) / |H| form for a step inside the slice.
// Angle bias (cAngleBias): the horizon starts at t + bias, so that steps
// closer to the tangent plane than the bias (depth quantisation, tessellation)
// do not count.
// Random per-pixel rotation of the directions and jitter of the first step
// from a 4x4 wrap-addressed (cos a, sin a, jitter) texture: one fetch per
// fragment, interleaved over the 4x4 tile.
// Default 4 directions x 7 steps = 28 samples (seed Table 1).
//
// One form, the plain nested loops: N_d directions turned by the pixel's
// angle, N_s steps each, each step one R32F fetch of surface 2. A written-out
// 4 x 7 form (SSAO_UNROLLED) measured slower on llvmpipe than these loops
// (plain/unrolled 0.77-0.78 at 800x600, tests/shaders/bench_ssao_forms.py
// before it was removed), so only the loops remain.
//
// Guards: background / invalid centre -> 1; bad normal -> toward the eye,
// normals facing away mirrored; the step length is at least one pixel and the
// projected radius is clamped to the screen diagonal (a radius below one
// pixel finds nothing within r and gives 1); off screen the border reads 0,
// background, so the march finds nothing there; background or invalid
// samples and samples farther than r are skipped;
// the horizon threshold adds the angle that depth quantisation can fake at
// that distance (SSAO_DEPTH_EPSILON); degenerate slice (n perpendicular to
// it) -> tangent angle 0; counts clamped (directions 1..32, steps 1..64,
// 0 = unset -> 4 and 7); output NaN -> 1, else clamped to [0, 1].

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"

// 4x4: (0.5 + 0.5 cos a, 0.5 + 0.5 sin a, jitter), a in [0, pi/2)
uniform sampler2D sRand;

uniform float cAngleBias;                // radians, 0..pi/2, default 0.2
uniform float cNumDirections;            // default 4 (0 = unset)
uniform float cNumSteps;                 // default 7 (0 = unset)

out vec4 fragColour;

#define MAX_DIRECTIONS 32
#define MAX_STEPS 64
#define DEFAULT_DIRECTIONS 4
#define DEFAULT_STEPS 7
const float TWO_PI = 6.28318530718;
const float HALF_PI = 1.57079632679;

// Per-pixel state (set once in main).
vec3 gP;             // p, view space
vec3 gN;             // its unit normal, facing the eye
vec3 gV;             // unit vector towards the eye
float gR2;           // r^2
float gInvR2;
float gDepthNoise;   // SSAO_DEPTH_EPSILON * distance of p
float gCosBias, gSinBias;
float gStepPx;       // step length in pixels
float gJitter;       // first step at (1 - jitter) steps

// One direction's slice: the tangent elevation (sin t, cos t), the start of
// the horizon sin(t + bias), 1 / |n in slice|; zero weight when t + bias is
// at or past the zenith (no horizon can rise above it).
struct Slice {
    float sinT, cosT, sinPrev, weight;
    vec3 nT;             // n / |n in slice|: sin(beta) = (H . nT) / |H|
    bool zenith;         // sin t >= 0: a steep enough step reaches the zenith
    vec2 cellStart;      // step j's pixel is floor(cellStart + j * cellStep)
    vec2 cellStep;
};

Slice slice(vec2 dir)
{
    Slice s;
    // the slice: D is the image-plane direction made perpendicular to v
    vec3 img = vec3(dir, 0.0);
    vec3 D = img - gV * dot(img, gV);
    float dlen = length(D);
    D = dlen > 1.0e-6 ? D / dlen : img;
    float nD = dot(gN, D);
    float nv = dot(gN, gV);
    float tlen = sqrt(nv * nv + nD * nD);        // |n projected into the slice|
    float invTlen = tlen > 1.0e-6 ? 1.0 / tlen : 0.0;
    s.sinT = -nD * invTlen;
    s.cosT = sqrt(max(1.0 - s.sinT * s.sinT, 0.0));
    s.weight = (s.cosT * gCosBias - s.sinT * gSinBias > 0.0) ? 1.0 : 0.0;
    s.sinPrev = s.sinT * gCosBias + s.cosT * gSinBias;     // sin(t + bias)
    s.nT = gN * invTlen;
    s.zenith = s.sinT >= 0.0;
    // the first step at (1 - jitter) steps; it may fall in p's own pixel
    // (H = 0, skipped)
    s.cellStep = dir * gStepPx;
    s.cellStart = gl_FragCoord.xy + dir * ((1.0 - gJitter) * gStepPx);
    return s;
}

// Step j (from 0) along the slice's direction: adds to ao the rise of the
// horizon it makes. About 45 operations with the fetch.
void marchStep(float j, Slice s, inout float sinPrev, inout float ao)
{
    // the pixel the step lands in, its centre's texture coordinates and view ray
    vec2 cell = floor(s.cellStart + j * s.cellStep) + 0.5;
    float zq = gbufferViewDepth(cell * gInvViewport);
    vec3 H = viewRay(cell) * zq - gP;
    float h2 = dot(H, H);
    float invH = inversesqrt(h2);
    // Elevation of H in the slice, h = t + beta, from its angle beta above
    // the tangent line: sin(beta) = (H.n / |H|) / |n in slice|. Steps land on
    // pixel centres, slightly off the slice; measured this way a step on p's
    // own plane gives beta = 0 exactly, where dot(H, v) / |H| would read a
    // slanted plane's off-slice point as raised above its tangent.
    float sinB = clamp(dot(H, s.nT) * invH, -1.0, 1.0);
    float cosB = sqrt(max(1.0 - sinB * sinB, 0.0));
    float sinH = (s.zenith && sinB > s.cosT) ? 1.0     // t + beta past the zenith
                                             : s.sinT * cosB + s.cosT * sinB;
    // geometry within r (not background, off screen or p's own pixel) that
    // raises the horizon by more than depth quantisation can fake
    bool rises = zq > 0.0 && h2 > 0.0 && h2 < gR2 && sinH > sinPrev + gDepthNoise * invH;
    ao += rises ? (1.0 - h2 * gInvR2) * (sinH - sinPrev) : 0.0;
    sinPrev = rises ? sinH : sinPrev;
}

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
    float dist = length(p);
    gP = p;
    gV = -p / dist;
    gN = facingNormal(s.stored, gV, s.face);
    gR2 = r * r;
    gInvR2 = 1.0 / gR2;
    gDepthNoise = SSAO_DEPTH_EPSILON * dist;
    float bias = clamp(isnan(cAngleBias) ? 0.2 : cAngleBias, 0.0, HALF_PI);
    vec2 cb = fastCosSin(bias);
    gCosBias = cb.x;
    gSinBias = cb.y;

    // projected radius in pixels: r / (pixel footprint at depth z), at most
    // the screen diagonal
    float radiusPx = min(r / (z * gFootprint), length(gViewport));
    int nDirs = cNumDirections > 0.5 ? clamp(int(cNumDirections + 0.5), 1, MAX_DIRECTIONS)
                                     : DEFAULT_DIRECTIONS;
    int nSteps = cNumSteps > 0.5 ? clamp(int(cNumSteps + 0.5), 1, MAX_STEPS) : DEFAULT_STEPS;

    // The texture's rotation a lies in [0, pi/2), one period of 4 directions:
    // the default 4 directions are a and its quarter turns. Other counts stretch a to the period 2 pi / N_d of their
    // direction set, so that fewer directions are still turned uniformly.
    // (Wrap addressing: texel (x & 3, y & 3) at uv = fragCoord / 4.)
    vec3 rnd = textureLod(sRand, gl_FragCoord.xy * 0.25, 0.0).xyz;
    vec2 cs = max(rnd.xy * 2.0 - 1.0, vec2(0.0));   // a in [0, pi/2]: the first quadrant
    float cl2 = dot(cs, cs);
    gJitter = clamp(rnd.z, 0.0, 1.0);

    // AO = (1/N_d) sum over directions of the horizon's rises, N_s steps each
    gStepPx = max(radiusPx / float(nSteps), 1.0);
    // (atan(0, 0) is undefined: a texel with no rotation turns by 0)
    float a = (cl2 > 1.0e-6 ? atan(cs.y, cs.x) : 0.0) * 4.0 / float(nDirs);
    float occlusion = 0.0;
    for (int k = 0; k < nDirs; ++k) {
        float angle = a + float(k) * (TWO_PI / float(nDirs));
        Slice s = slice(vec2(cos(angle), sin(angle)));
        float sinPrev = s.sinPrev;
        float ao = 0.0;
        for (int j = 0; j < nSteps; ++j)
            marchStep(float(j), s, sinPrev, ao);
        occlusion += ao * s.weight;
    }
    occlusion /= float(nDirs);
    float result = saneAO(1.0 - occlusion);
    fragColour = vec4(result, result, result, 1.0);
}
