#version 330 core
// SSAO/GBuffer_fp: writes the SSAO sample's G-buffer (three float surfaces).
//
//   surface 0: view-space unit normal (xyz), linear depth (w) =
//              length(view-space position) / far_clip_distance
//   surface 1: view-space position (xyz), w = 1
//   surface 2: view depth z = -p.z, world units (PF_FLOAT32_R): what the
//              techniques and filters sample, one float per fetch
//
// The target is cleared to (0, 0, 0, 0), so w == 0 (surfaces 0 and 1) and
// z == 0 (surface 2) mark "no geometry"; every written w and z is > 0
// (guarded below).
//
// COMPOSITOR_MRT_MASK (bit i = surface i is read by some later pass) is
// inserted by the executor after #version when a surface is unused; the work
// of an unused surface is skipped and the surface gets a constant, so the
// executor may also leave it unattached. Undefined = every surface is used.
//
// Guards:
// - The normal must face the viewer, which is what every technique assumes
//   (they integrate over the hemisphere on the viewer's side). Meshes come
//   from arbitrary files: normals may be zero, or flipped relative to the
//   winding, and the pass draws both faces (cull_hardware none) so open
//   meshes work. The geometric face normal from screen-space derivatives
//   decides the visible side: an interpolated normal pointing into the back
//   half-space of the face is negated (a flipped normal), one that is zero or
//   not finite is replaced by the face normal. Interpolated normals at
//   silhouettes may still lean slightly away from the eye; they are mirrored
//   onto the eye's side of the view plane, which changes them continuously.
// - Depth w is kept strictly positive (a fragment at the eye would otherwise
//   read as background) and the position is written as given.

#ifndef COMPOSITOR_MRT_MASK
#define COMPOSITOR_MRT_MASK 7
#endif

in vec3 oViewPos;
in vec3 oViewNormal;

uniform float farClipDistance;      // far_clip_distance

layout(location = 0) out vec4 oNormalDepth;
layout(location = 1) out vec4 oPosition;
layout(location = 2) out float oViewDepth;

// Smallest depth written: keeps geometry distinguishable from the cleared
// background (w == 0) even for a fragment at the eye; far below any real
// depth (float32 normals: 1.2e-38 is the smallest normal number).
const float MIN_DEPTH = 1.0e-30;

// Branch-free (llvmpipe runs both sides of every branch): NaN fails every
// comparison and takes the fallback; the mirror keeps unit length.
vec3 viewerFacingNormal(vec3 p)
{
    float p2 = dot(p, p);
    // Direction to the eye; a fragment at the eye looks down the view axis.
    vec3 toEye = (p2 > 0.0 && p2 < 1.0e38) ? -p * inversesqrt(p2) : vec3(0.0, 0.0, 1.0);

    // Face normal from the derivatives of the interpolated position: exact
    // for the triangle covering the pixel quad, oriented towards the eye.
    vec3 face = cross(dFdx(p), dFdy(p));
    float f2 = dot(face, face);
    face = (f2 > 0.0 && f2 < 1.0e38) ? face * inversesqrt(f2) : toEye;
    face = dot(face, toEye) < 0.0 ? -face : face;

    // a zero or non-finite normal is replaced by the face normal
    vec3 n = oViewNormal;
    float n2 = dot(n, n);
    n = (n2 > 1.0e-38 && n2 < 1.0e38) ? n * inversesqrt(n2) : face;
    n = dot(n, face) < 0.0 ? -n : n;              // flipped normal: wrong side of the face
    float nv = dot(n, toEye);
    return nv < 0.0 ? n - 2.0 * nv * toEye : n;   // silhouette lean: mirror onto the eye side
}

void main()
{
    vec3 p = oViewPos;
#if (COMPOSITOR_MRT_MASK & 1)
    float far = farClipDistance > 0.0 ? farClipDistance : 1.0;
    float depth = max(length(p) / far, MIN_DEPTH);
    oNormalDepth = vec4(viewerFacingNormal(p), depth);
#else
    oNormalDepth = vec4(0.0);
#endif
#if (COMPOSITOR_MRT_MASK & 2)
    oPosition = vec4(p, 1.0);
#else
    oPosition = vec4(0.0);
#endif
#if (COMPOSITOR_MRT_MASK & 4)
    // in front of the eye for every fragment GL keeps (-p.z >= near > 0);
    // the floor keeps a degenerate one distinguishable from background
    oViewDepth = max(-p.z, MIN_DEPTH);
#else
    oViewDepth = 0.0;
#endif
}
