#version 330 core
// SSAO/Volumetric_fp: volumetric ambient occlusion after Szirmay-Kalos,
// Umenhoffer, Toth, Szecsi and Sbert, "Volumetric Ambient Occlusion for
// Real-Time Rendering and Games", IEEE CG&A 30(1), 2010.
//
// What it computes: with their distance attenuation, ambient occlusion
// becomes the fraction of the tangent sphere -- radius R = r/2, centre
// c = p + R n, touching the surface at p -- that lies in empty space. The
// volume is integrated as line integrals: for disk points x_i in the unit
// disk perpendicular to the view direction at c, the eye ray through
// c + R (x_i.x T + x_i.y B) crosses the sphere in a chord [t0, t1]; the part
// of the chord in front of the depth buffer is free:
//   A = sum_i w_i clamp(d_i - t0, 0, t1 - t0) / sum_i w_i (t1 - t0)
// where d_i is the distance of the visible surface along that ray and w_i
// the sample's weight (its share of the disk, from the kernel texture).
// The chord is intersected exactly along the perspective ray (not the
// orthographic half chord sqrt(1 - x^2 - y^2)), so an open plane is exactly
// unoccluded. Samples: 32 disk points per pixel from a 32x16 texture made by
// k-means over many uniform disk points (seed Figure 1), row = pixel of the
// 4x4 interleaving tile, one fetch per sample; counts above 32 continue in
// the next rows (up to 512 distinct points).
//
// Guards: background / invalid centre -> 1; bad normal -> the pixel quad's
// surface normal (else toward the eye), normals facing away mirrored; samples
// off screen, behind the eye, or on background / invalid depth are free; a
// surface below p's tangent plane (the plane itself, read at a pixel centre
// that is off the sample's ray by up to half a pixel) does not occlude the
// sphere, which lies above that plane; an occluder farther than r from p is
// faded out (a distant occluder in front of the sphere says nothing about the
// sphere's inside); the chord is computed without cancellation (|c|^2 - t^2
// loses everything when the sphere is tiny and far); zero weights fall back to
// the mean weight; zero total chord -> 1; count clamped to 1..256 (0 = unset
// -> 32); output NaN -> 1, else clamped to [0, 1].

uniform sampler2D sNormalDepth;      // G-buffer surface 0
uniform sampler2D sKernel;           // 32x16: xy in the unit disk (0.5 + 0.5 v), a = weight / 2

uniform vec4 cViewportSize;
uniform float cFov;
uniform float farClipDistance;

uniform float cSampleInScreenspace;
uniform float cSampleLengthScreenSpace;  // default 0.06
uniform float cSampleLengthWorldSpace;   // default 2
uniform float cSampleCount;              // 1..256, default 32 (0 = unset)

out vec4 fragColour;

#define MAX_SAMPLES 256
// Relative precision of the stored depth, for the margins that keep a
// surface from occluding itself: 1e-5 suits float32 G-buffers; define 2e-3
// for float16 ones (four half-ulps of an 11-bit significand), e.g. with
// preprocessor_defines SSAO_DEPTH_EPSILON=2e-3.
#ifndef SSAO_DEPTH_EPSILON
#define SSAO_DEPTH_EPSILON 1.0e-5
#endif
const float BIAS_OF_RADIUS = 0.02;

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

// Orthonormal tangent frame around unit n (Duff et al. 2017, branchless ONB).
void tangentFrame(vec3 n, out vec3 t, out vec3 b)
{
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    float c = n.x * n.y * a;
    t = vec3(1.0 + s * n.x * n.x * a, s * c, -s * n.x);
    b = vec3(c, s + n.y * n.y * a, -n.y);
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
    float r = sampleRadius(-p.z);
    if (!(r > 0.0) || isinf(dist)) {
        fragColour = vec4(1.0);
        return;
    }
    vec3 n = facingNormal(nd.xyz, -ray, face);
    float R = 0.5 * r;
    vec3 c = p + n * R;
    float clen = length(c);
    if (!(c.z < 0.0) || !(clen > R)) {
        fragColour = vec4(1.0);                  // the sphere holds the eye: no view of it
        return;
    }
    // disk perpendicular to the view direction at the sphere's centre
    vec3 t, b;
    tangentFrame(-c / clen, t, b);
    float tol = BIAS_OF_RADIUS * r + SSAO_DEPTH_EPSILON * dist;
    float R2 = R * R;
    float r2 = r * r;
    vec2 projScale = 0.5 * gViewport / gTanHalf;
    vec2 projCentre = 0.5 * gViewport;

    int n_samples = cSampleCount > 0.5 ? clamp(int(cSampleCount + 0.5), 1, MAX_SAMPLES) : 32;
    int tile = (pix.x & 3) + 4 * (pix.y & 3);

    float free_ = 0.0;
    float total = 0.0;
    for (int i = 0; i < MAX_SAMPLES; ++i) {
        if (i >= n_samples)
            break;
        vec4 k = texelFetch(sKernel, ivec2(i & 31, (tile + (i >> 5)) & 15), 0);
        // 8-bit rounding may put a point just outside the disk: its ray then
        // meets the sphere in a shorter chord or none, which the exact chord
        // below handles
        vec2 xy = k.xy * 2.0 - 1.0;
        // stored as weight / 2 (mean 1/2); the factor cancels in the ratio
        float weight = k.w > 0.0 ? k.w : 0.5;

        vec3 onDisk = c + R * (xy.x * t + xy.y * b);
        vec3 e = onDisk * inversesqrt(dot(onDisk, onDisk));  // eye ray through the point
        float tm = dot(c, e);                    // chord midpoint along the ray
        vec3 off = c - e * tm;                   // the centre's offset from the ray:
        float half_ = sqrt(max(R2 - dot(off, off), 0.0));    // no |c|^2 - tm^2 cancellation
        float chord = 2.0 * half_;
        if (!(chord > 0.0))
            continue;
        float full = weight * chord;
        total += full;
        if (!(e.z < 0.0)) {
            free_ += full;                       // behind the eye: unknown, taken as free
            continue;
        }
        vec2 sp = e.xy * (projScale / -e.z) + projCentre;
        if (any(lessThan(sp, vec2(0.0))) || any(greaterThanEqual(sp, gViewport))) {
            free_ += full;                       // off screen: unknown, taken as free
            continue;
        }
        vec4 g = texelFetch(sNormalDepth, ivec2(sp), 0);
        if (!validDepth(g.w)) {
            free_ += full;                       // background: nothing there
            continue;
        }
        vec3 u = normalize(viewRay(floor(sp) + 0.5));
        vec3 q = u * (g.w * gFar);
        // p's own plane or below: no occluder (the sphere lies above it)
        if (dot(n, q - p) <= tol) {
            free_ += full;
            continue;
        }
        float freeLen = clamp(g.w * gFar - (tm - half_), 0.0, chord);
        // distant occluders in front of the sphere fade out beyond r from p
        vec3 pq = q - p;
        float range = 1.0 - smoothstep(r2, 4.0 * r2, dot(pq, pq));
        free_ += weight * (chord - (chord - freeLen) * range);
    }
    float ao = total > 0.0 ? free_ / total : 1.0;
    ao = saneAO(ao);
    fragColour = vec4(ao, ao, ao, 1.0);
}
