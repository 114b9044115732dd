#version 330 core
// SSAO/GBuffer_fp: writes the SSAO sample's G-buffer.
//
//   surface 0: view-space unit normal, octahedron-encoded in two halves
//              (PF_FLOAT16_GR, SSAOOctahedral.glsl): 4 bytes a pixel instead
//              of the 16 of an RGBA32F normal (issue 14: the scene pass
//              measured 0.62-0.68x on the Cornell box, docs/ssao.md)
//   surface 1: view-space position (xyz), w = 1: for users' scripts of the
//              OGRE sample's layout only; no pass of the sample reads it, so
//              the frame graph never allocates it for them
//   surface 2: view depth z = -p.z, world units (PF_FLOAT32_R): what the
//              techniques and filters sample, one float per fetch, and what
//              positions and distances are rebuilt from
//
// The target is cleared to 0, so z == 0 (surface 2) marks "no geometry";
// every written z is > 0 (guarded below). Readers decode the surfaces
// through SSAOSurface.glsl only; a normal is not a background marker (the
// cleared (0, 0) decodes to +z).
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
// - Depth z is kept strictly positive (a fragment at the eye would otherwise
//   read as background) and the position is written as given.

#ifndef COMPOSITOR_MRT_MASK
#define COMPOSITOR_MRT_MASK 7
#endif

#include "SSAOOctahedral.glsl"

in vec3 oViewPos;
in vec3 oViewNormal;

layout(location = 0) out vec2 oNormal;
layout(location = 1) out vec4 oPosition;
layout(location = 2) out float oViewDepth;

// Smallest depth written: keeps geometry distinguishable from the cleared
// background (z == 0) even for a fragment at the eye; far below any real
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
    oNormal = octEncode(viewerFacingNormal(p));
#else
    oNormal = vec2(0.0);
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
