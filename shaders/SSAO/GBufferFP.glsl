#version 330 core
// SSAO/GBuffer_fp: writes the SSAO sample's G-buffer (two float RGBA surfaces).
//
//   surface 0: view-space unit normal (xyz), linear depth (w) =
//              length(view-space position) / far_clip_distance
//   surface 1: view-space position (xyz), w = 1
//
// The target is cleared to (0, 0, 0, 0), so w == 0 marks "no geometry" in
// both surfaces; every written w is > 0 (guarded below).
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
#define COMPOSITOR_MRT_MASK 3
#endif

in vec3 oViewPos;
in vec3 oViewNormal;

uniform float farClipDistance;      // far_clip_distance

layout(location = 0) out vec4 oNormalDepth;
layout(location = 1) out vec4 oPosition;

// Smallest depth written: keeps geometry distinguishable from the cleared
// background (w == 0) even for a fragment at the eye; far below any real
// depth (float32 normals: 1.2e-38 is the smallest normal number).
const float MIN_DEPTH = 1.0e-30;

bool finite3(vec3 v)
{
    return !(any(isnan(v)) || any(isinf(v)));
}

vec3 viewerFacingNormal(vec3 p)
{
    float plen = length(p);
    // Direction to the eye; a fragment at the eye looks down the view axis.
    vec3 toEye = (plen > 0.0 && !isinf(plen)) ? -p / plen : vec3(0.0, 0.0, 1.0);

    // Face normal from the derivatives of the interpolated position: exact
    // for the triangle covering the pixel quad, oriented towards the eye.
    vec3 face = cross(dFdx(p), dFdy(p));
    float flen = length(face);
    bool faceOk = flen > 0.0 && finite3(face);
    face = faceOk ? face / flen : toEye;
    if (dot(face, toEye) < 0.0)
        face = -face;

    vec3 n = oViewNormal;
    float nlen = length(n);
    if (!(nlen > 1.0e-20) || isinf(nlen) || !finite3(n))
        return face;
    n /= nlen;
    if (dot(n, face) < 0.0)
        n = -n;                                   // flipped normal: wrong side of the face
    float nv = dot(n, toEye);
    if (nv < 0.0)
        n = normalize(n - 2.0 * nv * toEye);      // silhouette lean: mirror onto the eye side
    return n;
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
}
