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
// Guards: background / invalid centre -> 1; bad normal -> toward the eye,
// normals facing away mirrored; the step length is at least one pixel and the
// projected radius is clamped to the screen diagonal (a radius below one
// pixel finds nothing within r and gives 1); the march stops off screen;
// background or invalid samples and samples farther than r are skipped;
// the horizon threshold adds the angle that depth quantisation can fake at
// that distance (SSAO_DEPTH_EPSILON); degenerate slice (n perpendicular to
// it) -> tangent angle 0; counts clamped (directions 1..32, steps 1..64,
// 0 = unset -> 4 and 7); output NaN -> 1, else clamped to [0, 1].

uniform sampler2D sNormalDepth;      // G-buffer surface 0
// 4x4: (0.5 + 0.5 cos a, 0.5 + 0.5 sin a, jitter), a in [0, pi/2)
uniform sampler2D sRand;

uniform vec4 cViewportSize;
uniform float cFov;
uniform float farClipDistance;

uniform float cSampleInScreenspace;
uniform float cSampleLengthScreenSpace;  // default 0.06
uniform float cSampleLengthWorldSpace;   // default 2
uniform float cAngleBias;                // radians, 0..pi/2, default 0.2
uniform float cNumDirections;            // default 4 (0 = unset)
uniform float cNumSteps;                 // default 7 (0 = unset)

out vec4 fragColour;

#define MAX_DIRECTIONS 32
#define MAX_STEPS 64
// Relative precision of the stored depth, for the margins that keep a
// surface from occluding itself: 1e-5 suits float32 G-buffers; define 2e-3
// for float16 ones (four half-ulps of an 11-bit significand), e.g. with
// preprocessor_defines SSAO_DEPTH_EPSILON=2e-3.
#ifndef SSAO_DEPTH_EPSILON
#define SSAO_DEPTH_EPSILON 1.0e-5
#endif
const float TWO_PI = 6.28318530718;
const float HALF_PI = 1.57079632679;

// ---- shared conventions (kept identical in every SSAO shader) -------------
vec2 gViewport;      // viewport size in pixels
vec2 gTanHalf;       // (tan(fovx/2), tan(fovy/2))
float gFar;          // far clip distance (depth w = distance / gFar)
float gFootprint;    // a pixel's size at distance 1 from the eye

void setupCamera()
{
    gViewport = max(cViewportSize.xy, vec2(1.0));
    float fovy = clamp(cFov, 1.0e-4, 3.1414);
    float ty = tan(0.5 * fovy);
    gTanHalf = vec2(ty * gViewport.x / gViewport.y, ty);
    gFar = (farClipDistance > 0.0 && !isinf(farClipDistance)) ? farClipDistance : 1.0;
    gFootprint = 2.0 * ty / gViewport.y;
}

bool validDepth(float w) { return !isnan(w) && w > 0.0 && w < 1.0e30; }

// Unnormalised view ray (z = -1) through a window position in pixels (y up).
vec3 viewRay(vec2 pixel)
{
    vec2 ndc = pixel / gViewport * 2.0 - 1.0;
    return vec3(ndc * gTanHalf, -1.0);
}

float saneAO(float a) { return isnan(a) ? 1.0 : clamp(a, 0.0, 1.0); }

// World-space radius for a fragment at view depth z (> 0).
float sampleRadius(float z)
{
    float r = cSampleInScreenspace > 0.5
        ? cSampleLengthScreenSpace * 2.0 * z * gTanHalf.y
        : cSampleLengthWorldSpace;
    return (isnan(r) || isinf(r)) ? 0.0 : min(r, 1.0e30);
}

// A usable unit normal facing the eye. toEye: unit vector from p to the eye;
// face: cross(dFdx(p), dFdy(p)), the normal of the surface through the 2x2
// pixel quad, which replaces a zero or non-finite stored normal (then the
// direction to the eye, if the quad straddles an edge or the background).
// A normal leaning away from the eye is mirrored onto the eye's side of the
// view plane (continuous, unlike a sign flip).
vec3 facingNormal(vec3 n, vec3 toEye, vec3 face)
{
    float len = length(n);
    if (!(len > 1.0e-6) || isinf(len) || any(isnan(n))) {
        float flen = length(face);
        if (!(flen > 0.0) || isinf(flen) || any(isnan(face)))
            return toEye;
        n = face / flen;
        return dot(n, toEye) < 0.0 ? -n : n;
    }
    n /= len;
    float nv = dot(n, toEye);
    return nv < 0.0 ? normalize(n - 2.0 * nv * toEye) : n;
}
// ---------------------------------------------------------------------------

void main()
{
    setupCamera();
    ivec2 pix = ivec2(gl_FragCoord.xy);
    vec4 nd = texelFetch(sNormalDepth, pix, 0);
    vec3 ray = normalize(viewRay(gl_FragCoord.xy));
    float dist = nd.w * gFar;
    vec3 p = ray * dist;
    // derivatives must be taken before any non-uniform branch
    vec3 face = cross(dFdx(p), dFdy(p));
    if (!validDepth(nd.w)) {
        fragColour = vec4(1.0);
        return;
    }
    vec3 v = -ray;                                   // unit, towards the eye
    float r = sampleRadius(-p.z);
    if (!(r > 0.0) || isinf(dist)) {
        fragColour = vec4(1.0);
        return;
    }
    vec3 n = facingNormal(nd.xyz, v, face);

    // projected radius in pixels: focal length in pixels / view depth
    float focalPx = 0.5 * gViewport.y / gTanHalf.y;
    float radiusPx = min(r * focalPx / max(-p.z, 1.0e-30), length(gViewport));
    int nd_dirs = cNumDirections > 0.5 ? clamp(int(cNumDirections + 0.5), 1, MAX_DIRECTIONS) : 4;
    int ns = cNumSteps > 0.5 ? clamp(int(cNumSteps + 0.5), 1, MAX_STEPS) : 7;
    float stepPx = max(radiusPx / float(ns), 1.0);
    float bias = clamp(isnan(cAngleBias) ? 0.2 : cAngleBias, 0.0, HALF_PI);
    float r2 = r * r;
    float depthNoise = SSAO_DEPTH_EPSILON * dist;

    // The texture's rotation a lies in [0, pi/2), one period of 4 directions;
    // stretch it to the period 2 pi / N_d of the direction set in use, so that
    // fewer directions are still turned uniformly.
    vec3 rnd = texelFetch(sRand, pix & 3, 0).xyz;
    vec2 cs = rnd.xy * 2.0 - 1.0;
    float a = (dot(cs, cs) > 1.0e-6) ? atan(cs.y, cs.x) : 0.0;
    a = clamp(a, 0.0, HALF_PI) * 4.0 / float(nd_dirs);
    vec2 rot = vec2(cos(a), sin(a));
    float jitter = clamp(rnd.z, 0.0, 1.0);

    // directions turn by 2 pi / N_d: rotate incrementally, no trig per direction
    vec2 turn = vec2(cos(TWO_PI / float(nd_dirs)), sin(TWO_PI / float(nd_dirs)));
    float cosBias = cos(bias), sinBias = sin(bias);
    float invR2 = 1.0 / r2;
    float nv = dot(n, v);

    float occlusion = 0.0;
    vec2 d2 = rot;
    for (int k = 0; k < MAX_DIRECTIONS; ++k) {
        if (k >= nd_dirs)
            break;
        vec2 dirK = d2;
        d2 = vec2(d2.x * turn.x - d2.y * turn.y, d2.x * turn.y + d2.y * turn.x);

        // the slice: D is the image-plane direction made perpendicular to v
        vec3 img = vec3(dirK, 0.0);
        vec3 D = img - v * dot(img, v);
        float dlen = length(D);
        D = dlen > 1.0e-6 ? D / dlen : img;
        float nD = dot(n, D);
        float tlen = sqrt(nv * nv + nD * nD);       // |n projected into the slice|
        float invTlen = tlen > 1.0e-6 ? 1.0 / tlen : 0.0;
        float sinT = -nD * invTlen;
        float cosT = sqrt(max(1.0 - sinT * sinT, 0.0));
        // t + bias at or past the zenith: no horizon can rise above it
        if (cosT * cosBias - sinT * sinBias <= 0.0)
            continue;
        float sinPrev = sinT * cosBias + cosT * sinBias;      // sin(t + bias)

        float ao = 0.0;
        for (int j = 0; j < MAX_STEPS; ++j) {
            if (j >= ns)
                break;
            // distance of step j in pixels, jittered; the first may fall in
            // p's own pixel (H = 0, skipped below)
            vec2 sp = gl_FragCoord.xy + dirK * ((float(j) + 1.0 - jitter) * stepPx);
            if (any(lessThan(sp, vec2(0.0))) || any(greaterThanEqual(sp, gViewport)))
                break;
            ivec2 spi = ivec2(sp);
            float wq = texelFetch(sNormalDepth, spi, 0).w;
            if (!validDepth(wq))
                continue;
            vec3 H = normalize(viewRay(vec2(spi) + 0.5)) * (wq * gFar) - p;
            float h2 = dot(H, H);
            if (!(h2 < r2) || !(h2 > 0.0))
                continue;
            float invH = inversesqrt(h2);
            // Elevation of H in the slice, h = t + beta, from its angle beta
            // above the tangent line: sin(beta) = (H.n / |H|) / |n in slice|.
            // Steps land on pixel centres, slightly off the slice; measured
            // this way a step on p's own plane gives beta = 0 exactly, where
            // dot(H, v) / |H| would read a slanted plane's off-slice point as
            // raised above its tangent (false occlusion on slanted walls).
            float sinB = clamp(dot(H, n) * invH * invTlen, -1.0, 1.0);
            float cosB = sqrt(max(1.0 - sinB * sinB, 0.0));
            float sinH = (sinT >= 0.0 && sinB > cosT) ? 1.0     // t + beta past the zenith
                                                      : sinT * cosB + cosT * sinB;
            // depth quantisation can fake this much elevation at this distance
            if (sinH > sinPrev + depthNoise * invH) {
                ao += (1.0 - h2 * invR2) * (sinH - sinPrev);
                sinPrev = sinH;
            }
        }
        occlusion += ao;
    }
    float result = saneAO(1.0 - occlusion / float(nd_dirs));
    fragColour = vec4(result, result, result, 1.0);
}
