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
// The test is on depth (surface 0, w). Normals (same fetches) only refine
// it: the normal of the texel a sample reads gives where the surface lies
// within that pixel (surfaceDistanceOnRay), and p's normal extends p's
// surface past the screen's edge; the estimator itself is Kajalin's.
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
// Guards: background or non-finite centre depth -> 1; samples off screen or
// behind the eye -> judged against p's tangent plane (the surface is assumed
// to continue; cDefaultAccessibility when p's normal is unusable); background,
// NaN or Inf sample depth -> 1 (nothing there); sample count clamped to
// 1..MAX_SAMPLES (0 = unset -> 32); s0 clamped to [1e-6, 1]; radius <= 0 or
// non-finite -> 1; zero random vector -> fixed axis; output NaN -> 1, else
// clamped to [0, 1].

uniform sampler2D sNormalDepth;      // G-buffer surface 0: normal xyz, depth w
uniform sampler2D sRotation;         // 4x4 unit vectors, 0.5 + 0.5 v, wrap

uniform vec4 cViewportSize;          // viewport_size (w, h, 1/w, 1/h)
uniform float cFov;                  // fov: vertical, radians
uniform float farClipDistance;       // far_clip_distance

uniform float cSampleInScreenspace;      // > 0.5: radius is a fraction of the screen height
uniform float cSampleLengthScreenSpace;  // 0..1, default 0.06
uniform float cSampleLengthWorldSpace;   // world units, default 2
uniform float cOffsetScale;              // first sample length / r, default 0.01
uniform float cDefaultAccessibility;     // 0..1, default 0.5
uniform float cEdgeHighlight;            // 0..1, default 0
uniform float cSampleCount;              // 1..256, default 32 (0 = unset)
uniform float cIterativeScaling;         // > 0.5: Kajalin's iterative lengths

out vec4 fragColour;

#define MAX_SAMPLES 256
// Relative precision of the stored depth, for the margins that keep a
// surface from occluding itself: 1e-5 suits float32 G-buffers; define 2e-3
// for float16 ones (four half-ulps of an 11-bit significand), e.g. with
// preprocessor_defines SSAO_DEPTH_EPSILON=2e-3.
#ifndef SSAO_DEPTH_EPSILON
#define SSAO_DEPTH_EPSILON 1.0e-5
#endif
// Half width of the band, as a fraction of a sample's length, in which a
// sample counts as on the surface (curvature between pixel centres); depth
// quantisation adds SSAO_DEPTH_EPSILON. The band is symmetric (see main).
const float BIAS_OF_LENGTH = 0.01;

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
// ---------------------------------------------------------------------------

// Distance of the visible surface along the unit ray e through a sample
// that falls in a pixel with G-buffer texel g and unit centre ray u. The
// depth buffer holds the distance at the pixel centre only; across a pixel
// it changes with the surface's slope (tan(slope) pixel footprints per pixel
// on a slanted or off-axis plane), which would misclassify short samples.
// The texel's normal (same fetch) gives the surface's tangent plane, which
// is intersected with e: exact for planes. The correction is bounded by 16
// footprints (half a pixel on a plane 88 degrees from facing the eye), so
// that a curved surface's tangent cannot extrapolate far. A texel with a
// zero or NaN normal borrows fallbackNormal (p's); a ray along the plane, or
// a correction that is not a number, keeps the centre's depth, as the
// original depth-only tests do.
float surfaceDistanceOnRay(vec4 g, vec3 u, vec3 e, vec3 fallbackNormal)
{
    float dq = g.w * gFar;
    vec3 nq = dot(g.xyz, g.xyz) > 1.0e-12 ? g.xyz : fallbackNormal;
    float ne = dot(nq, e);
    float corr = dq * dot(nq, u - e) / ne;          // (plane distance along e) - dq
    float bound = 16.0 * dq * gFootprint;
    return dq + ((abs(ne) > 1.0e-3 && !isnan(corr)) ? clamp(corr, -bound, bound) : 0.0);
}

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

void main()
{
    setupCamera();
    ivec2 pix = ivec2(gl_FragCoord.xy);
    vec4 centreTexel = texelFetch(sNormalDepth, pix, 0);
    float w = centreTexel.w;
    vec3 ray = normalize(viewRay(gl_FragCoord.xy));
    float dist = w * gFar;                       // distance of p from the eye
    vec3 p = ray * dist;
    // derivatives must be taken before any non-uniform branch
    vec3 face = cross(dFdx(p), dFdy(p));
    if (!validDepth(w)) {
        fragColour = vec4(1.0);
        return;
    }
    float r = sampleRadius(-p.z);
    if (!(r > 0.0) || isinf(dist)) {
        fragColour = vec4(1.0);
        return;
    }
    float depthTol = SSAO_DEPTH_EPSILON * dist;
    float invR = 1.0 / r;
    // p's tangent plane, to extrapolate the surface past the screen's edge:
    // the stored normal, else the normal of the pixel quad's surface
    vec3 np_ = centreTexel.xyz;
    float nplen = length(np_);
    bool npOk = nplen > 1.0e-6 && !isinf(nplen) && !any(isnan(np_));
    if (!npOk) {
        np_ = face;
        nplen = length(np_);
        npOk = nplen > 0.0 && !isinf(nplen) && !any(isnan(np_));
    }
    np_ = npOk ? np_ / nplen : vec3(0.0);

    vec3 plane = texelFetch(sRotation, pix & 3, 0).xyz * 2.0 - 1.0;
    float plen = length(plane);
    plane = plen > 1.0e-3 ? plane / plen : vec3(0.0, 0.0, 1.0);
    mat3 reflection = mat3(1.0) - 2.0 * outerProduct(plane, plane);

    int n = cSampleCount > 0.5 ? clamp(int(cSampleCount + 0.5), 1, MAX_SAMPLES) : 32;
    float s0 = clamp(isnan(cOffsetScale) ? 0.01 : cOffsetScale, 1.0e-6, 1.0);
    float logS0 = log2(s0);
    float q = exp2(-logS0 / float(n));
    bool iterative = cIterativeScaling > 0.5;
    float len = r * s0;                           // iterative state
    float defaultA = clamp(isnan(cDefaultAccessibility) ? 0.5 : cDefaultAccessibility, 0.0, 1.0);
    vec2 projScale = 0.5 * gViewport / gTanHalf;
    vec2 projCentre = 0.5 * gViewport;

    float sum = 0.0;
    for (int shell = 0; shell < MAX_SAMPLES / 8; ++shell) {
        if (8 * shell >= n)
            break;
        // the shell's four corner directions (the other four are their
        // antipodes), turned and then reflected: one matrix per shell
        mat3 m = reflection * shellRotation(shell);
        vec3 base[4] = vec3[4](m * vec3(1.0, 1.0, 1.0), m * vec3(1.0, 1.0, -1.0),
                               m * vec3(1.0, -1.0, 1.0), m * vec3(1.0, -1.0, -1.0));
        for (int c = 0; c < 8; ++c) {
            int i = 8 * shell + c;
            if (i >= n)
                break;
            len *= q;
            float l = iterative ? len : r * exp2(logS0 * (1.0 - float(i + 1) / float(n)));
            vec3 offset = ((c & 1) != 0 ? -base[c >> 1] : base[c >> 1]) * (0.57735027 * l);
            vec3 s = p + offset;
            float halfInvBand = 0.5 / (BIAS_OF_LENGTH * l + depthTol);   // ramp slope
            vec2 sp = s.xy * (projScale / -s.z) + projCentre;
            bool offScreen = any(lessThan(sp, vec2(0.0))) || any(greaterThanEqual(sp, gViewport));
            if (!(s.z < 0.0) || offScreen) {
                // Off screen (or behind the eye): assume p's surface
                // continues, so the sample is free when above p's tangent
                // plane. A constant (the default accessibility) would
                // unbalance the kernel's antipodal pairs and darken planes
                // along the screen's border.
                sum += npOk ? clamp(0.5 + dot(np_, offset) * halfInvBand, 0.0, 1.0) : defaultA;
                continue;
            }
            vec4 g = texelFetch(sNormalDepth, ivec2(sp), 0);
            if (!validDepth(g.w)) {
                sum += 1.0;                       // background: empty space
                continue;
            }
            float invDs = inversesqrt(dot(s, s));
            vec3 u = normalize(viewRay(floor(sp) + 0.5));
            float dq = surfaceDistanceOnRay(g, u, s * invDs, np_);
            // Visible when in front of the surface, hidden behind it, with a
            // linear ramp over +-band where the two cannot be told apart: a
            // sample on the surface counts 1/2, so a sample and its antipode
            // on a plane still sum to 1 (a one-sided margin would push a
            // plane's a above 1/2). The band scales with the sample: a band
            // of the radius would swallow the short samples, which are most
            // of the kernel.
            float visible = clamp(0.5 + (dq - dot(s, s) * invDs) * halfInvBand, 0.0, 1.0);
            // Hidden: by local geometry, or by a distant occluder in front of
            // the whole sphere whose thickness the depth buffer cannot tell.
            float distant = clamp((dist - r - dq) * invR, 0.0, 1.0);
            sum += visible + (1.0 - visible) * distant * defaultA;
        }
    }
    float a = sum / float(n);
    float h = clamp(isnan(cEdgeHighlight) ? 0.0 : cEdgeHighlight, 0.0, 1.0);
    float mid = 1.0 - 0.5 * h;
    float ao = a <= 0.5 ? 2.0 * a * mid : mid + (a - 0.5) * 2.0 * (1.0 - mid);
    ao = saneAO(ao);
    fragColour = vec4(ao, ao, ao, 1.0);
}
