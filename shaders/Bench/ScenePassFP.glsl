#version 330 core
// tools/bench_scene_pass.py: the G-buffer's fragment stage in the layouts
// the experiment compares; the normal rule is GBufferFP.glsl's.
//   default:         surface 0 RGBA (normal, |p| / far), surface 1 R32F depth
//   OCT_NORMALS:     surface 0 RG (the normal octahedron-encoded), no |p| / far;
//                    OCT_UNORM: mapped to [0, 1] for an unsigned normalised target
//   DEPTH_VARYING:   the position rebuilt from the depth along the pixel's ray
//   DEPTH_ONLY:      no colour output (what the vertex work and rasteriser cost)

#ifdef DEPTH_VARYING
in float oViewDepth;
uniform vec2 cTanHalf;               // tan(fov / 2) in x and y
uniform vec2 cInvViewport;
#else
in vec3 oViewPos;
#endif
in vec3 oViewNormal;

uniform float farClipDistance;

#ifndef DEPTH_ONLY
#ifdef OCT_NORMALS
layout(location = 0) out vec2 oNormal;
#else
layout(location = 0) out vec4 oNormalDepth;
#endif
layout(location = 1) out float oDepth;
#endif

void main()
{
#ifndef DEPTH_ONLY
#ifdef DEPTH_VARYING
    vec2 ndc = gl_FragCoord.xy * cInvViewport * 2.0 - 1.0;
    vec3 p = vec3(ndc * cTanHalf, -1.0) * oViewDepth;
#else
    vec3 p = oViewPos;
#endif
    vec3 toEye = -normalize(p);
    vec3 face = normalize(cross(dFdx(p), dFdy(p)));
    face = dot(face, toEye) < 0.0 ? -face : face;
    vec3 n = normalize(oViewNormal);
    n = dot(n, face) < 0.0 ? -n : n;
    float nv = dot(n, toEye);
    n = nv < 0.0 ? n - 2.0 * nv * toEye : n;
#ifdef OCT_NORMALS
    vec2 e = n.xy / (abs(n.x) + abs(n.y) + abs(n.z));
    oNormal = n.z >= 0.0 ? e : (1.0 - abs(e.yx)) * sign(e);
#ifdef OCT_UNORM
    oNormal = oNormal * 0.5 + 0.5;
#endif
#else
    oNormalDepth = vec4(n, length(p) / farClipDistance);
#endif
    oDepth = -p.z;
#endif
}
