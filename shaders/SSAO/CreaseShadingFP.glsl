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
// Guards: background / invalid centre -> 1; bad normal -> toward the eye,
// normals facing away mirrored; neighbours off screen, on background or with
// invalid depth are skipped; coincident neighbours (distance below the depth
// precision) are skipped instead of normalising a zero vector; cAverager <=
// 0 falls back to the sample count; kernel size clamped to [0, 64] pixels;
// output NaN -> 1, else clamped to [0, 1].

uniform sampler2D sNormalDepth;      // G-buffer surface 0

uniform vec4 cViewportSize;
uniform float cFov;
uniform float farClipDistance;

uniform float cMinimumCrease;        // 0..1, default 0.2
uniform float cRange;                // world units, 0..10, default 1
uniform float cBias;                 // 0..2, default 1
uniform float cAverager;             // 0..100, default 24
uniform float cKernelSize;           // pixels between kernel points, 0..10, default 3

out vec4 fragColour;

// Rings of the diamond kernel: 8 m pixels per ring, 4 M (M + 1) in all
// (1: 8, 2: 24, 3: 48, 4: 80, 5: 120, 7: 224).
#ifndef CREASE_RINGS
#define CREASE_RINGS 2
#endif
// Relative precision of the stored depth, for the margins that keep a
// surface from occluding itself: 1e-5 suits float32 G-buffers; define 2e-3
// for float16 ones (four half-ulps of an 11-bit significand), e.g. with
// preprocessor_defines SSAO_DEPTH_EPSILON=2e-3.
#ifndef SSAO_DEPTH_EPSILON
#define SSAO_DEPTH_EPSILON 1.0e-5
#endif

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
    vec3 n = facingNormal(nd.xyz, -ray, face);
    float spacing = clamp(isnan(cKernelSize) ? 3.0 : cKernelSize, 0.0, 64.0);
    float minCrease = clamp(isnan(cMinimumCrease) ? 0.2 : cMinimumCrease, 0.0, 1.0);
    float range = clamp(isnan(cRange) ? 1.0 : cRange, 0.0, 1.0e30);
    float strength = isnan(cBias) ? 1.0 : cBias;
    float eps = SSAO_DEPTH_EPSILON * dist;
    float invRange = range > 0.0 ? 1.0 / range : 1.0e30;

    float occlusion = 0.0;
    // ring m: the pixels with |dx| + |dy| = k = 2m, walked as k steps along
    // one side and its three quarter turns (4k pixels, no division)
    for (int m = 1; m <= CREASE_RINGS; ++m) {
        int k = 2 * m;
        for (int j = 0; j < k; ++j) {
            ivec2 o = ivec2(k - j, j);
            ivec2 ring[4] = ivec2[4](o, ivec2(-o.y, o.x), -o, ivec2(o.y, -o.x));
            for (int quarter = 0; quarter < 4; ++quarter) {
                vec2 sp = gl_FragCoord.xy + vec2(ring[quarter]) * spacing;
                if (any(lessThan(sp, vec2(0.0))) || any(greaterThanEqual(sp, gViewport)))
                    continue;
                float wq = texelFetch(sNormalDepth, ivec2(sp), 0).w;
                if (!validDepth(wq))
                    continue;
                vec3 delta = normalize(viewRay(floor(sp) + 0.5)) * (wq * gFar) - p;
                float len2 = dot(delta, delta);
                if (!(len2 > eps * eps) || isinf(len2))
                    continue;
                float invLen = inversesqrt(len2);
                float crease = max(dot(n, delta) * invLen - minCrease, 0.0);
                // 1 - smoothstep(range, 2 range, |delta|), written out so that a
                // zero range (smoothstep's edges equal: undefined) keeps nothing
                float tr = clamp(len2 * invLen * invRange - 1.0, 0.0, 1.0);
                float inRange = 1.0 - tr * tr * (3.0 - 2.0 * tr);
                occlusion += strength * crease * inRange;
            }
        }
    }
    int count = 4 * CREASE_RINGS * (CREASE_RINGS + 1);
    float averager = cAverager > 0.0 ? cAverager : float(count);
    float ao = saneAO(1.0 - occlusion / averager);
    fragColour = vec4(ao, ao, ao, 1.0);
}
