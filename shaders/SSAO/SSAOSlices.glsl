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

#include "SSAOSequence.glsl"
#include "SSAOFrame.glsl"

// the pixel the fragment evaluates (SSAOSurface.glsl; gl_FragCoord without it)
#ifndef SSAO_FRAG_COORD
#define SSAO_FRAG_COORD gl_FragCoord.xy
#endif

const float SLICE_PI = 3.14159265;
const float SLICE_HALF_PI = 1.57079633;

// Per-pixel state (set once by setupSlices).
vec3 gSP;            // p, view space
vec3 gSV;            // unit vector towards the eye
vec3 gSN;            // unit normal, facing the eye
float gSNoise;       // depth precision margin at p, world units
float gSRadiusPx;    // the radius projected at p's depth, pixels
vec2 gSTexels;       // the G-buffer's size in texels
vec2 gSTexelPx;      // one texel in this viewport's pixels (1 at full resolution)

void setupSlices(vec3 p, vec3 n, float radiusPx)
{
    float dist = length(p);
    gSP = p;
    gSV = -p / dist;
    gSN = n;
    gSNoise = SSAO_DEPTH_EPSILON * dist;
    gSRadiusPx = radiusPx;
    gSTexels = gbufferSize();
    gSTexelPx = gViewport / gSTexels;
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

// The surface point a screen offset (pixels) from p sees; .w = 1 when it is
// geometry, else 0. Not the G-buffer's point at the centre of the pixel the
// offset lands in, but the point of that pixel's plane (its point and
// stored normal) on the exact view ray of the offset: the sample then lies
// in the slice, and on a plane it moves continuously with the offset
// instead of in pixel steps. That matters where a surface is foreshortened:
// a floor seen at a grazing angle holds r in a few rows of pixels, and the
// pixel centres' horizon stops up to a row short of r (GTAO read 0.03-0.15
// too light at a crease, tests/shaders/test_ssao_gtao.py). Planes seen
// within 3 degrees of edge-on, zero or broken normals, and extrapolations
// leaving (0.5, 2) times the pixel's depth keep the pixel's point.
vec4 slicePoint(vec2 offsetPx, out vec3 ns)
{
    vec2 pos = SSAO_FRAG_COORD + offsetPx;
    vec2 uv = (floor(pos) + 0.5) * gInvViewport;
    float zq = gbufferViewDepth(uv);
    ns = gbufferNormal(uv);
    // the fetched texel's centre, in this viewport's pixels: the pixel centre
    // at full resolution; at half resolution the G-buffer texel the fetch
    // picked, whose ray its depth belongs to
    vec2 cell = (floor(uv * gSTexels) + 0.5) * gSTexelPx;
    vec3 s = viewRay(cell) * zq;
    vec3 ray = viewRay(pos);
    float denom = dot(ns, ray);
    float n2 = dot(ns, ns);
    float lam = dot(ns, s) / denom;
    // within 3 degrees of edge-on: |denom| < sin(3 deg) |ns| |ray|, squared
    // (no square root per step)
    bool plane = n2 > 0.5 && n2 < 2.0 && denom * denom > 0.0027353 * n2 * dot(ray, ray)
                 && lam > 0.5 * zq && lam < 2.0 * zq;
    return vec4(plane ? ray * lam : s, validDepth(zq) ? 1.0 : 0.0);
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

// sliceVector's cosine from V without the vector: T and projN / projLen are
// an orthonormal pair of the slice (T = cos n D - sin n V, projN / projLen
// = cos n V + sin n D), so p->s mapped is (run, height) in that pair and
// its cosine from V is (height cos n - run sin n) / |(run, height)|: two
// dot products instead of sliceVector's four and a vec3 built per sample.
// .y is the height (sliceVector's .w); .x the cosine, NaN for a zero
// offset (callers drop it), 0 where projLen ~ 0 (sliceVector's too).
vec2 sliceCosine(SliceFrame f, vec3 delta)
{
    float run = dot(delta, f.T);
    float height = (dot(delta, gSN) - gSNoise) * f.invLen2 * f.projLen;
    return vec2((height * f.cosN - run * f.sinN) * inversesqrt(run * run + height * height),
                height);
}

// The paper's inner integral: integral from 0 to h of cos(theta - n)
// |sin theta| dtheta (for h < 0 the integral from h to 0), one closed form
// for both signs: (cos n + 2 h sin n - cos(2 h - n)) / 4.
float innerArc(SliceFrame f, float h)
{
    return (f.cosN + 2.0 * h * f.sinN - fastCosSin(2.0 * h - f.n).x) * 0.25;
}

// The slice's visibility with nothing in it: |n_s| (cos n + n sin n),
// which averages to 1 over all slice angles but not over a pixel's few.
float openVisibility(SliceFrame f)
{
    return f.projLen * (f.cosN + f.n * f.sinN);
}

// The 4x4 Bayer index of the pixel (SSAOCommon.glsl's tile order).
const int SLICE_BAYER[16] = int[16](0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5);

// (slice rotation, step jitter) of the pixel, both in (0, 1): the Bayer
// index b gives rotation (b + 1/2) / 16 and its radical inverse (bits
// reversed) + 1/32 the jitter, so a 4x4 tile holds 16 stratified pairs (a
// Hammersley set) that a 4x4 box averages.
vec2 sliceTileNoise(int frame)
{
    // frame f XORs the index with f's 4 bits reversed: still a permutation
    // of the tile (a 4x4 box still averages all 16 pairs every frame), and
    // frames 0, 1, 2, 3 move a pixel's rotation by 1/2, 1/4, 3/4 of the
    // spacing: any 2^k consecutive frames from 0 are stratified. The cycle
    // is 16 frames: the tile has 16 pairs, no more.
    int rf = ((frame & 1) << 3) | ((frame & 2) << 1) | ((frame & 4) >> 1) | ((frame & 8) >> 3);
    int b = SLICE_BAYER[tileIndex(SSAO_FRAG_COORD)] ^ rf;
    int rb = ((b & 1) << 3) | ((b & 2) << 1) | ((b & 4) >> 1) | ((b & 8) >> 3);
    return vec2((float(b) + 0.5) * (1.0 / 16.0), float(rb) * (1.0 / 16.0) + (1.0 / 32.0));
}

// Where slices take their (rotation, jitter) from: the paper's 4x4 tile
// above (one pair for all of the pixel's slices, which the slices' even
// spacing stratifies), or, with cSequence >= 0.5, the shared sequence
// (SSAOSequence.glsl): the pixel's offset as the rotation of all its
// slices, and the y of point k as slice k's jitter. The rotation stays one
// for all slices: point k's own x would move each slice by up to a slice
// spacing and let two of them nearly coincide (measured 3 dB worse
// unfiltered on the Cornell box). NaN reads as the paper's.
//
// Spatio-temporal noise (cTemporalNoise >= 0.5, for a temporal accumulation
// such as SSAO/Post/Temporal): the pairs advance with cFrameIndex (set every
// frame by compositor_logic Temporal), so that N frames of a still pixel see
// N different rotations and jitters: the tile's index cycles through its 16
// values, the shared sequence's offset steps along R2 (seqFrameOffset). Off
// by default, and frame 0 is the still picture either way. NaN, negative or
// Inf frame indices read as frame 0.
uniform float cTemporalNoise;    // 0: the same noise every frame (default), 1: it advances

bool gSliceShared;
vec2 gSliceTile;     // the tile's pair
vec2 gSliceOffset;   // the pixel's offset of the shared sequence

void setupSliceNoise(float sequence)
{
    gSliceShared = sequence >= 0.5;
    float frame = cTemporalNoise >= 0.5 ? frameNumber() : 0.0;
#ifdef SSAO_HALF_PHASE
    // a pixel's samples come every 4th frame: its noise advances per sample
    frame = halfPhaseSample(frame);
#endif
    gSliceTile = sliceTileNoise(int(mod(frame, 16.0)));
    gSliceOffset = seqFrameOffset(seqPixelOffset(SSAO_FRAG_COORD), frame);
}

// (rotation, jitter) of slice k, both in [0, 1).
vec2 sliceNoise(int k)
{
    return gSliceShared ? vec2(gSliceOffset.x, seqPoint(k, gSliceOffset).y) : gSliceTile;
}

#endif
