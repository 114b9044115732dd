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
//         and above p's tangent plane, weighted by a range check that fades
//         occluders farther than r from p (distant occluders do not enclose
//         the hemisphere), 0 otherwise.
// Interleaved sampling: the 32x16 kernel texture holds a different set of 32
// directions for each of the 16 pixels of a 4x4 tile (row = tile pixel),
// one fetch per sample; counts above 32 continue in the next rows, so up to
// 512 distinct directions exist per pixel. A 4x4 box filter removes the tile.
// Positions are rebuilt from the depth of surface 0 (no read of surface 1).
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
// output NaN -> 1, else clamped to [0, 1].

uniform sampler2D sNormalDepth;      // G-buffer surface 0: normal xyz, depth w
uniform sampler2D sKernel;           // 32x16 hemisphere directions, 0.5 + 0.5 v

uniform vec4 cViewportSize;          // viewport_size
uniform float cFov;                  // fov (vertical, radians)
uniform float farClipDistance;       // far_clip_distance

uniform float cSampleInScreenspace;
uniform float cSampleLengthScreenSpace;  // fraction of screen height, default 0.06
uniform float cSampleLengthWorldSpace;   // world units, default 2
uniform float cSampleLengthExponent;     // 0..5, default 1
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
    vec3 dir = normalize(viewRay(gl_FragCoord.xy));
    float dist = nd.w * gFar;
    vec3 p = dir * dist;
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
    vec3 n = facingNormal(nd.xyz, -dir, face);
    vec3 t, b;
    tangentFrame(n, t, b);
    mat3 tbn = mat3(t, b, n);
    float tol = BIAS_OF_RADIUS * r + SSAO_DEPTH_EPSILON * dist;
    float r2 = r * r;

    int n_samples = cSampleCount > 0.5 ? clamp(int(cSampleCount + 0.5), 1, MAX_SAMPLES) : 32;
    float e = clamp(isnan(cSampleLengthExponent) ? 1.0 : cSampleLengthExponent, 0.0, 16.0);
    bool linear = e == 1.0;                          // the seed's d_i: no pow per sample
    float step_ = 1.0 / float(n_samples);
    int tile = (pix.x & 3) + 4 * (pix.y & 3);
    vec2 projScale = 0.5 * gViewport / gTanHalf;     // view (x/-z, y/-z) -> pixels
    vec2 projCentre = 0.5 * gViewport;

    float occlusion = 0.0;
    for (int i = 0; i < MAX_SAMPLES; ++i) {
        if (i >= n_samples)
            break;
        // cosine-distributed, z >= 1/255 by construction (media/textures
        // README); 8-bit quantisation leaves |k| within 1% of 1, which only
        // scales the distance: no renormalisation
        vec3 k = texelFetch(sKernel, ivec2(i & 31, (tile + (i >> 5)) & 15), 0).xyz * 2.0 - 1.0;
        float ti = float(i + 1) * step_;
        float d = r * (linear ? ti : pow(ti, e));
        vec3 s = p + (tbn * k) * d;
        if (!(s.z < 0.0))
            continue;                                // behind the eye
        vec2 sp = s.xy * (projScale / -s.z) + projCentre;
        if (any(lessThan(sp, vec2(0.0))) || any(greaterThanEqual(sp, gViewport)))
            continue;                                // off screen: no occluder known
        vec4 g = texelFetch(sNormalDepth, ivec2(sp), 0);
        if (!validDepth(g.w))
            continue;                                // background: nothing there
        vec3 u = normalize(viewRay(floor(sp) + 0.5));
        vec3 q = u * (g.w * gFar);                   // the visible surface there
        // a surface that does not rise above p's tangent plane cannot
        // occlude p's hemisphere (p's own plane, read off the sample's ray)
        if (dot(n, q - p) <= tol)
            continue;
        float dq = g.w * gFar;
        vec3 pq = q - p;
        if (dq + tol < length(s)) {
            // hidden: fade occluders farther than r from p (range check)
            occlusion += 1.0 - smoothstep(r2, 4.0 * r2, dot(pq, pq));
        }
    }
    float ao = saneAO(1.0 - occlusion * step_);
    fragColour = vec4(ao, ao, ao, 1.0);
}
