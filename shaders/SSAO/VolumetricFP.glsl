#version 330 core
// SSAO/Volumetric_fp: volumetric ambient occlusion after Szirmay-Kalos,
// Umenhoffer, Toth, Szecsi and Sbert, "Volumetric Ambient Occlusion for
// Real-Time Rendering and Games", IEEE CG&A 30(1), 2010.
//
// What it computes: with their distance attenuation, ambient occlusion
// becomes the fraction of the tangent sphere -- radius R = r/2, centre
// c = p + R n, touching the surface at p -- that lies in empty space. The
// volume is integrated as line integrals, as in the paper: for disk points
// x_i of the unit disk perpendicular to the view direction d at c, the line
// through c + R (x_i.x T + x_i.y B) along d crosses the sphere in a chord of
// half length R h_i, h_i = sqrt(1 - |x_i|^2), centred on the disk; the part
// of the chord in front of the depth buffer is free:
//   A = sum_i w_i clamp(z_i - z0_i, 0, 2 R h_i dz) / sum_i w_i 2 R h_i dz
// where z_i is the view depth of the visible surface at the disk point's
// pixel, z0_i the depth of the chord's near end and dz = d.z the depth
// covered per unit length along d; w_i is the sample's weight (its share of
// the disk). Samples: 32 disk points made by k-means over many uniform disk
// points (seed Figure 1): row 0 of ssao_volumetric_disk_32x16.png, compiled
// in as constants (SSAOKernels.glsl) and turned about d by the pixel's angle
// in the 4x4 interleaving tile (tileRotation); counts other than 32 read rows
// i / 32 of the texture (up to 512 points), turned the same way.
// A surface at or below p's tangent plane never occludes (the sphere lies
// above that plane), which keeps open planes exactly unoccluded whatever the
// perspective; occluders more than r in front of p (in depth) fade out by 2r
// (a distant occluder in front of the sphere says nothing about its inside).
//
// Two forms of one estimator. Compiled as it is, the shader is the plain
// loop: n disk points and weights read from the kernel texture. With
// SSAO_UNROLLED 1 (the program's preprocessor_defines, what the sample
// runs) the default 32 samples are unrolled over the constants of row 0
// (SSAOKernels.glsl), each one R32F fetch and about 25 operations with no
// branch, and other counts add the general loop, whose trip count is 0 by
// default (llvmpipe runs every side of every branch). Both give the same
// accessibility (tests/shaders/test_ssao_unrolled.py).
//
// Guards: background / invalid centre -> 1; bad normal -> the pixel quad's
// surface normal (else toward the eye), normals facing away mirrored; samples
// off screen (the border reads 0), behind the eye or on background are free;
// a sphere that reaches behind the eye (c.z >= -R) -> 1; weights as decoded
// (mean 1/2; a zero weight only drops its sample), zero total chord -> 1;
// count clamped to 1..256 (0 = unset -> 32); output NaN -> 1, else clamped
// to [0, 1].

#ifndef SSAO_UNROLLED
#define SSAO_UNROLLED 0
#endif

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#if SSAO_UNROLLED
#include "SSAOKernels.glsl"
#endif

uniform sampler2D sKernel;           // 32x16: xy in the unit disk (0.5 + 0.5 v), a = weight / 2

uniform float cSampleCount;          // 1..256, default 32 (0 = unset)

out vec4 fragColour;

#define MAX_SAMPLES 256
#define KERNEL_SIZE 32
const float BIAS_OF_RADIUS = 0.02;

// Per-pixel state (set once in main); points in h-space as in HemisphereMC:
// h(v) = (v.xy gUvScale, -v.z), uv = h.xy / h.z + 0.5.
vec3 gHc;            // h(c)
vec3 gHt, gHb;       // h(R T), h(R B): the turned disk axes
float gInvRdz;       // 1 / (R dz): depth -> chord units
vec3 gPlane;         // n . (pixel-centre ray) = dot(floor(uv * size), gPlane.xy) + gPlane.z
float gPlaneLimit;   // n . p + margin
float gZp;           // p's depth
float gInvR;

// The free length, in units of R, of the chord through disk point xy of
// half length h (weights applied by the caller).
float freeChord(vec2 xy, float h)
{
    vec3 hs = gHc + gHt * xy.x + gHb * xy.y;     // the disk point (its depth is hs.z)
    vec2 uv = hs.xy * (1.0 / hs.z) + 0.5;
    float zq = gbufferViewDepth(uv);
    // position of the surface along the chord, 0 = near end, 2h = far end
    float along = clamp((zq - hs.z) * gInvRdz + h, 0.0, 2.0 * h);
    vec2 cell = floor(uv * gViewport);
    float nq = (cell.x * gPlane.x + cell.y * gPlane.y + gPlane.z) * zq;
    // an occluder: geometry (not background or off screen) above p's
    // tangent plane; faded out when far in front of p (every disk point is in
    // front of the eye: main returns 1 for a sphere that reaches behind it)
    bool occluder = zq > 0.0 && nq > gPlaneLimit;
    float range = clamp(2.0 - (gZp - zq) * gInvR, 0.0, 1.0);
    return 2.0 * h - (occluder ? (2.0 * h - along) * range : 0.0);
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
    vec3 n = facingNormal(s.stored, -normalize(p), s.face);
    float R = 0.5 * r;
    vec3 c = p + n * R;
    float clen = length(c);
    if (!(-c.z > R)) {
        fragColour = vec4(1.0);                  // the sphere reaches behind the eye
        return;
    }
    vec3 d = c / clen;                           // view direction at the centre
    vec3 t, b;
    tangentFrame(-d, t, b);
    vec2 rot = tileRotation(gl_FragCoord.xy);
    vec3 hScale = vec3(gUvScale, -1.0);
    gHc = c * hScale;
    gHt = (t * rot.x + b * rot.y) * (R * hScale);
    gHb = (b * rot.x - t * rot.y) * (R * hScale);
    gInvRdz = 1.0 / (R * -d.z);
    float tol = BIAS_OF_RADIUS * r + SSAO_DEPTH_EPSILON * z;
    vec2 centre0 = 0.5 * gRayScale + gRayBias;   // pixel (0, 0)'s centre ray
    gPlane = vec3(n.xy * gRayScale, dot(n.xy, centre0) - n.z);
    gPlaneLimit = dot(n, p) + tol;
    gZp = z;
    gInvR = 1.0 / r;

    int count = cSampleCount > 0.5 ? clamp(int(cSampleCount + 0.5), 1, MAX_SAMPLES) : KERNEL_SIZE;
#if !SSAO_UNROLLED
    // A = sum_i w_i free_i / sum_i w_i 2 h_i, point i of the kernel texture
    float free_ = 0.0;
    float total = 0.0;
    for (int i = 0; i < count; ++i) {
        vec4 k = texelFetch(sKernel, ivec2(i & 31, (i >> 5) & 15), 0);
        vec2 xy = k.xy * 2.0 - 1.0;
        float h = sqrt(max(1.0 - dot(xy, xy), 0.0));
        free_ += k.w * freeChord(xy, h);
        total += k.w * 2.0 * h;
    }
#else
    // llvmpipe runs every side of every branch: the default count is
    // computed at the top level, unrolled over constants, always; other
    // counts add a loop whose trip count is 0 by default
    bool fast = count == KERNEL_SIZE;
    float free_ = 0.0;
    float total = 0.0;
    for (int i = 0; i < KERNEL_SIZE; ++i) {
        vec3 k = VOLUMETRIC_DISK[i];
        float h = sqrt(max(1.0 - dot(k.xy, k.xy), 0.0));
        free_ += k.z * freeChord(k.xy, h);
        total += k.z * 2.0 * h;
    }
    float otherFree = 0.0;
    float otherTotal = 0.0;
    int loops = fast ? 0 : count;
    for (int i = 0; i < loops; ++i) {
        vec4 k = texelFetch(sKernel, ivec2(i & 31, (i >> 5) & 15), 0);
        vec2 xy = k.xy * 2.0 - 1.0;
        float h = sqrt(max(1.0 - dot(xy, xy), 0.0));
        otherFree += k.w * freeChord(xy, h);
        otherTotal += k.w * 2.0 * h;
    }
    free_ = fast ? free_ : otherFree;
    total = fast ? total : otherTotal;
#endif
    float ao = saneAO(total > 0.0 ? free_ / total : 1.0);
    fragColour = vec4(ao, ao, ao, 1.0);
}
