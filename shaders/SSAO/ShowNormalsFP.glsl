#version 330 core
// SSAO/ShowNormals_fp: debug view of the G-buffer's view-space normals,
// n * 0.5 + 0.5 as colour (a surface facing the camera is (0.5, 0.5, 1)).
// Background (no valid depth) is black. Guards: a broken normal (what
// gbufferNormal returns for a NaN in the G-buffer: zero, or not finite) or
// NaN or Inf depth -> magenta; colour clamped.

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"

out vec4 fragColour;

void main()
{
    setupCamera();
    vec2 uv = gl_FragCoord.xy * gInvViewport;
    vec3 n = gbufferNormal(uv);
    float z = gbufferViewDepth(uv);
    float n2 = dot(n, n);
    bool broken = isnan(z) || isinf(z) || (z > 0.0 && !(n2 > 0.25 && n2 < 4.0));
    fragColour = broken ? vec4(1.0, 0.0, 1.0, 1.0)
               : z > 0.0 ? vec4(clamp(n * 0.5 + 0.5, 0.0, 1.0), 1.0)
                         : vec4(0.0, 0.0, 0.0, 1.0);
}
