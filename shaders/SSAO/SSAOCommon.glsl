// SSAOCommon.glsl: the conventions every SSAO shader shares, included by
// name (an include line naming this file; the program loader resolves it
// through the resource group, tests/shaders' harness does the same). Never
// write an include directive inside a comment: moderngl expands those too.
//
// What it provides: the camera of the viewport (setupCamera), the pixel-centre
// view rays the G-buffer was rasterised along (viewRay, pixelCentreRay), the
// projection of a view-space point to texture coordinates (projectToUv), and
// the guards (validDepth, facingNormal, sampleRadius, saneAO), the tangent
// frame and the 4x4 interleaving rotation (tileRotation).
//
// G-buffer (docs/ssao.md; read only through SSAOSurface.glsl's decode API):
// surface 0 = view-space unit normal, octahedron-encoded; surface 2 =
// PF_FLOAT32_R view depth z = -p.z in world units. All cleared to 0, so a
// depth of 0 is background. Techniques read the normal of their own pixel
// from surface 0 and every depth from surface 2: one float per fetch, the
// cheapest format to sample on a software rasteriser (measured on llvmpipe:
// an R32F fetch costs about 0.6x an RGBA32F one). Depth units are bound with
// border addressing and a border of 0, so a sample off screen reads
// "background": no branch needed to test for it.
//
// Speed rules on llvmpipe (measured; docs/ssao.md "Speed"): textureLod with
// NEAREST filtering, not texelFetch (about half the cost); llvmpipe runs
// every side of every branch and every loop body at least once, and code
// inside a loop costs about 2x, so sample loops are of compile-time length
// and small enough for Mesa to unroll (or written out), with selects, not
// branches, and no pow/exp/trigonometry per sample or per pixel.
//
// Guards: a viewport of zero, NaN or Inf size falls back to 1x1, an unusable
// projection to a 45 degree field of view; depth is valid only when finite
// and > 0 (NaN fails every comparison); a zero, NaN or Inf normal is
// replaced by the pixel quad's surface normal, else the direction to the eye;
// a normal leaning away from the eye is mirrored onto the eye's side; radius
// NaN/Inf -> 0 (no occlusion), clamped at 1e30; every output goes through
// saneAO (NaN -> 1, clamped to [0, 1]).

#ifndef SSAO_COMMON_GLSL
#define SSAO_COMMON_GLSL

uniform vec4 cViewportSize;          // viewport_size (w, h, 1/w, 1/h)
uniform mat4 cProjection;            // projection_matrix (its diagonal gives tan(fov/2))
uniform float farClipDistance;       // far_clip_distance

// Relative precision of the stored depth, for the margins that keep a
// surface from occluding itself: 1e-5 suits float32 G-buffers; define 2e-3
// for float16 ones (four half-ulps of an 11-bit significand), e.g. with
// preprocessor_defines SSAO_DEPTH_EPSILON=2e-3.
#ifndef SSAO_DEPTH_EPSILON
#define SSAO_DEPTH_EPSILON 1.0e-5
#endif
// Depths at or above this are not depths but the format's saturation: a
// float16 target stores a depth beyond its range as 65504 (Mesa clamps),
// and read as a depth that is a flat wall which tilted normals see as
// occlusion (compositor stability, "float16 scale 1e4": HorizonBased and
// Volumetric invented occlusion). Define SSAO_DEPTH_MAX=65504.0 for float16
// G-buffers, with SSAO_DEPTH_EPSILON; such pixels then count as background.
#ifndef SSAO_DEPTH_MAX
#define SSAO_DEPTH_MAX 1.0e30
#endif

const float SSAO_PI = 3.14159265;

vec2 gViewport;      // viewport size in pixels
vec2 gInvViewport;   // 1 / gViewport
vec2 gTanHalf;       // (tan(fovx/2), tan(fovy/2))
vec2 gRayScale;      // viewRay(pixel).xy = pixel * gRayScale + gRayBias
vec2 gRayBias;
vec2 gUvScale;       // projectToUv: uv = (s.xy / -s.z) * gUvScale + 0.5
float gFar;          // far clip distance (gbufferDistance = distance / gFar)
float gFootprint;    // a pixel's size at view depth 1

// Everything here runs per pixel (a software rasteriser has no per-draw
// constants), so it avoids trigonometry: tan(fov/2) comes from the
// projection matrix, 1/size from viewport_size.
void setupCameraFor(vec4 vp)
{
    bool vpOk = vp.x >= 1.0 && vp.y >= 1.0 && vp.x < 1.0e30 && vp.y < 1.0e30 && vp.z > 0.0
                && vp.w > 0.0;
    gViewport = vpOk ? vp.xy : vec2(1.0);
    gInvViewport = vpOk ? vp.zw : vec2(1.0);
    // P[0][0] = 1 / tan(fovx/2), P[1][1] = 1 / tan(fovy/2) (gluPerspective)
    vec2 pd = vec2(cProjection[0][0], cProjection[1][1]);
    bool pOk = pd.x > 0.0 && pd.y > 0.0 && pd.x < 1.0e30 && pd.y < 1.0e30;
    gTanHalf = pOk ? 1.0 / pd : vec2(gViewport.x * gInvViewport.y, 1.0) * 0.41421356;
    gRayScale = 2.0 * gTanHalf * gInvViewport;
    gRayBias = -gTanHalf;
    gUvScale = 0.5 / gTanHalf;
    gFar = (farClipDistance > 0.0 && !isinf(farClipDistance)) ? farClipDistance : 1.0;
    gFootprint = gRayScale.y;
}

// The camera of this pass's viewport; setupCameraFor takes another one (a
// half-resolution pass that evaluates full-resolution pixels,
// SSAOHalfPhase.glsl, works in the G-buffer's).
void setupCamera() { setupCameraFor(cViewportSize); }

// A depth of surface 2 that is geometry: finite and > 0 (background is 0),
// below the format's saturation (SSAO_DEPTH_MAX).
bool validDepth(float z) { return z > 0.0 && z < SSAO_DEPTH_MAX; }

// Unnormalised view ray (z = -1) through a window position in pixels (y up):
// p = viewRay(pixel centre) * z is the point the G-buffer holds there.
vec3 viewRay(vec2 pixel) { return vec3(pixel * gRayScale + gRayBias, -1.0); }

// Texture coordinates of view-space point s (in front of the eye).
vec2 projectToUv(vec3 s) { return s.xy * (gUvScale / -s.z) + 0.5; }

// The view ray through the centre of the pixel that texture coordinate uv
// falls in (NEAREST sampling reads that pixel's depth).
vec3 pixelCentreRay(vec2 uv) { return viewRay(floor(uv * gViewport) + 0.5); }

float saneAO(float a) { return isnan(a) ? 1.0 : clamp(a, 0.0, 1.0); }

uniform float cSampleInScreenspace;      // > 0.5: the radius is a fraction of the screen height
uniform float cSampleLengthScreenSpace;  // fraction of the screen height, default 0.06
uniform float cSampleLengthWorldSpace;   // world units, default 2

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
// view plane (continuous, unlike a sign flip; the mirror keeps unit length).
// Branch-free: NaN fails every comparison, so it takes the fallback.
vec3 facingNormal(vec3 n, vec3 toEye, vec3 face)
{
    float f2 = dot(face, face);
    vec3 f = (f2 > 0.0 && f2 < 1.0e38) ? face * inversesqrt(f2) : toEye;
    f = dot(f, toEye) < 0.0 ? -f : f;
    float n2 = dot(n, n);
    n = (n2 > 1.0e-12 && n2 < 1.0e38) ? n * inversesqrt(n2) : f;
    float nv = dot(n, toEye);
    return nv < 0.0 ? n - 2.0 * nv * toEye : n;
}

// ---- cheap transcendental functions --------------------------------------
// llvmpipe's log2, exp2, sin, cos and atan cost 13-30 operations each per
// pixel (a software rasteriser has no special-function unit); where a few
// 1e-4 of accuracy do, these use the float's exponent bits and short
// polynomials (least-squares fits, errors stated).

// log2(x) for finite x > 0 (normal floats): exponent plus a cubic of the
// mantissa, exact at powers of two, |error| < 1.1e-3; large for Inf and NaN.
float fastLog2(float x)
{
    int bits = floatBitsToInt(x);
    float e = float((bits >> 23) - 127);
    float t = intBitsToFloat((bits & 0x007FFFFF) | 0x3F800000) - 1.0;
    return e + t * (1.42086454 + t * (-0.57725065 + t * 0.15638611));
}

// 2^y for |y| <= 126 (relative error < 1.5e-4); 0 below -126 and for NaN,
// 2^126 above 126.
float fastExp2(float y)
{
    float yc = clamp(y, -126.0, 126.0);
    float yi = floor(yc);
    float f = yc - yi;
    float scale = intBitsToFloat((int(yi) + 127) << 23);
    float v = scale * (1.0 + f * (0.69592847 + f * (0.22494631 + f * 0.07912522)));
    return y >= -126.0 ? v : 0.0;
}

// (cos x, sin x) for finite x: reduced to [-pi, pi], folded to [-pi/2, pi/2],
// polynomials of degree 8 and 7 (|error| < 2.2e-6).
vec2 fastCosSin(float x)
{
    x -= 6.28318531 * floor(x * 0.159154943 + 0.5);          // [-pi, pi]
    float folded = x > 1.57079633 ? 3.14159265 - x : (x < -1.57079633 ? -3.14159265 - x : x);
    float cs = abs(x) > 1.57079633 ? -1.0 : 1.0;              // cos changes sign when folded
    float x2 = folded * folded;
    float s = folded * (1.0 + x2 * (-0.1666584 + x2 * (0.00831457 - x2 * 0.00018561)));
    float c = 1.0 + x2 * (-0.499999463 + x2 * (0.0416643972 + x2 * (-0.00138591878
                                                             + x2 * 2.32713525e-05)));
    return vec2(c * cs, s);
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

// Interleaved sampling over a 4x4 tile: the rotation (cos, sin) of tile pixel
// (x & 3, y & 3), by 2 pi (B + 1/2) / 16 with B the 4x4 Bayer index, so that
// the 16 pixels of a tile turn one kernel into 16 evenly spaced copies and
// neighbouring pixels differ by large angles. A 4x4 box removes the pattern.
// A constant table (folded at compile time): one lookup, no cos/sin per pixel.
#define SSAO_TILE_ANGLE(b) ((float(b) + 0.5) * (2.0 * SSAO_PI / 16.0))
#define SSAO_TILE_ROT(b) vec2(cos(SSAO_TILE_ANGLE(b)), sin(SSAO_TILE_ANGLE(b)))
const vec2 SSAO_TILE_ROTATION[16] = vec2[16](
    // row y = 0: Bayer 0 8 2 10
    SSAO_TILE_ROT(0), SSAO_TILE_ROT(8), SSAO_TILE_ROT(2), SSAO_TILE_ROT(10),
    // y = 1: 12 4 14 6
    SSAO_TILE_ROT(12), SSAO_TILE_ROT(4), SSAO_TILE_ROT(14), SSAO_TILE_ROT(6),
    // y = 2: 3 11 1 9
    SSAO_TILE_ROT(3), SSAO_TILE_ROT(11), SSAO_TILE_ROT(1), SSAO_TILE_ROT(9),
    // y = 3: 15 7 13 5
    SSAO_TILE_ROT(15), SSAO_TILE_ROT(7), SSAO_TILE_ROT(13), SSAO_TILE_ROT(5));

// Index of the pixel in its 4x4 tile, x + 4 y.
int tileIndex(vec2 fragCoord)
{
    ivec2 t = ivec2(fragCoord) & 3;
    return t.x + 4 * t.y;
}

vec2 tileRotation(vec2 fragCoord) { return SSAO_TILE_ROTATION[tileIndex(fragCoord)]; }

#endif
