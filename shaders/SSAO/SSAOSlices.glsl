// SSAOSlices.glsl: the slices around the view vector that GTAO (Jimenez et
// al. 2016) and the visibility bitmask (Therrien et al. 2023) integrate over
// (include after SSAOCommon.glsl and SSAOSurface.glsl).
//
// A slice is the plane through the eye, p and a screen direction d: it holds
// the view vector V (p to the eye) and the view-space direction D of the
// screen line through p along d (made perpendicular to V). Angles in the
// slice are measured from V, positive towards D. The normal is projected
// into the slice (projN, length projLen, angle n): the cosine-weighted
// visibility of the slice is projLen * integral over theta in [h0, h1] of
// cos(theta - n) |sin theta| dtheta (the |sin| is the Jacobian of slicing
// the sphere around V), so that the average over slice angles in [0, pi)
// is the hemisphere's (1/pi) integral of V(w) max(n.w, 0) dw, which is 1
// when nothing occludes.
//
// A sample's elevation is measured against p's tangent plane, not as the
// angle of p->s from V: samples land on pixel centres, slightly off the
// slice, and a point of p's own (slanted) plane off the slice has another
// angle from V than the slice's tangent line, which reads as occlusion on
// every slanted wall. sliceVector() maps p->s to the vector of the slice
// with the same height above the tangent plane (its dot with n / projLen,
// exact for points in the slice) and the same run along the slice's tangent
// T: a point of the tangent plane maps onto T exactly, wherever it is.
//
// Guards: a screen direction parallel to V (only at fields of view near 180
// degrees) falls back to the image-plane direction; a normal perpendicular
// to the slice (projLen ~ 0) gives the slice weight 0 (its visibility is
// multiplied by projLen) and 1 / projLen^2 is 0 there; elevations lose the
// depth precision margin gSNoise (SSAO_DEPTH_EPSILON * |p|), so that a
// plane never occludes itself; NaN, background (0) and saturated depths are
// not samples (weight 0).

#ifndef SSAO_SLICES_GLSL
#define SSAO_SLICES_GLSL

const float SLICE_PI = 3.14159265;
const float SLICE_HALF_PI = 1.57079633;

// Per-pixel state (set once by setupSlices).
vec3 gSP;            // p, view space
vec3 gSV;            // unit vector towards the eye
vec3 gSN;            // unit normal, facing the eye
float gSNoise;       // depth precision margin at p, world units
float gSRadiusPx;    // the radius projected at p's depth, pixels

void setupSlices(vec3 p, vec3 n, float radiusPx)
{
    float dist = length(p);
    gSP = p;
    gSV = -p / dist;
    gSN = n;
    gSNoise = SSAO_DEPTH_EPSILON * dist;
    gSRadiusPx = radiusPx;
}

struct SliceFrame {
    vec2 dir;        // unit screen direction (pixels, y up)
    vec3 D;          // its view-space direction in the slice, perpendicular to V
    vec3 T;          // the tangent line of p's plane in the slice, towards +dir
    vec3 projN;      // n projected into the slice
    float projLen;   // |projN|
    float invLen2;   // 1 / projLen^2, 0 when projLen ~ 0
    float cosN, sinN;
    float n;         // angle of projN from V, positive towards D
};

// acos for x in [-1, 1]: sqrt(1 - |x|) times a cubic (Abramowitz and
// Stegun 4.4.45), |error| < 7e-5 rad; XeGTAO's first-order form errs by
// 9e-3, which shows as a grey veil on open walls at grazing slices. Where an
// open slice must read exactly 1, callers use the exact ends n +- pi/2.
float sliceAcos(float x)
{
    float ax = min(abs(x), 1.0);
    float r = sqrt(1.0 - ax) * (1.5707288 + ax * (-0.2121144 + ax * (0.0742610
                                                            - ax * 0.0187293)));
    return x >= 0.0 ? r : SLICE_PI - r;
}

SliceFrame sliceFrame(vec2 dir)
{
    SliceFrame f;
    f.dir = dir;
    vec3 img = vec3(dir * gRayScale, 0.0);
    vec3 D = img - gSV * dot(img, gSV);
    float dl2 = dot(D, D);
    float il2 = dot(img, img);
    D = dl2 > 1.0e-20 * il2 && dl2 > 0.0 ? D * inversesqrt(dl2) : vec3(dir, 0.0);
    f.D = D;
    vec3 axis = cross(D, gSV);
    vec3 pn = gSN - axis * dot(gSN, axis);
    float len = length(pn);
    bool ok = len > 1.0e-6;
    f.projN = pn;
    f.projLen = ok ? len : 0.0;
    f.invLen2 = ok ? 1.0 / (len * len) : 0.0;
    // n faces the eye, so cos n = (n . V) / projLen >= 0: n in [-pi/2, pi/2]
    f.cosN = ok ? clamp(dot(pn, gSV) / len, 0.0, 1.0) : 1.0;
    f.sinN = ok ? clamp(dot(pn, D) / len, -1.0, 1.0) : 0.0;
    f.n = (f.sinN >= 0.0 ? 1.0 : -1.0) * sliceAcos(f.cosN);
    f.T = f.cosN * D - f.sinN * gSV;
    return f;
}

// The view-space point the G-buffer holds in the pixel that a screen
// offset (pixels) from p lands in; .w = 1 when it is geometry, else 0.
vec4 slicePoint(vec2 offsetPx)
{
    vec2 cell = floor(gl_FragCoord.xy + offsetPx) + 0.5;
    float zq = textureLod(sDepth, cell * gInvViewport, 0.0).r;
    return vec4(viewRay(cell) * zq, validDepth(zq) ? 1.0 : 0.0);
}

// p->s mapped into the slice (see the header): run along T, height above
// p's tangent plane (less the precision margin) along projN / projLen; .w
// is the height. A sample at or below the tangent plane never occludes
// (callers give it weight 0): at grazing views a half-pixel off the slice is
// a long way across the plane, and such a point, mapped, could land on the
// other side of the slice's normal and read as a horizon.
vec4 sliceVector(SliceFrame f, vec3 delta)
{
    float height = (dot(delta, gSN) - gSNoise) * f.invLen2 * f.projLen;
    return vec4(f.T * dot(delta, f.T) + f.projN * (height * f.invLen2 * f.projLen), height);
}

#endif
