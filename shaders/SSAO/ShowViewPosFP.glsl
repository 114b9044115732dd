#version 330 core
// SSAO/ShowViewPos_fp: debug view of the G-buffer's view-space positions
// (rebuilt from the depth, as every technique rebuilds them),
// 0.5 + 0.5 * p * cPositionScale as colour; the default scale 0.05 shows
// +-20 units. Background (no valid depth) is black. Guards: NaN or Inf
// depth -> magenta; colour clamped to [0, 1].

#include "SSAOCommon.glsl"
#include "SSAOSurfaceDepth.glsl"

uniform float cPositionScale;        // default 0.05

out vec4 fragColour;

void main()
{
    setupCamera();
    vec2 uv = gl_FragCoord.xy * gInvViewport;
    float z = gbufferViewDepth(uv);
    if (isnan(z) || isinf(z)) {
        fragColour = vec4(1.0, 0.0, 1.0, 1.0);
        return;
    }
    vec3 p = gbufferViewPosition(uv);
    fragColour = z > 0.0 ? vec4(clamp(0.5 + 0.5 * p * cPositionScale, 0.0, 1.0), 1.0)
                         : vec4(0.0, 0.0, 0.0, 1.0);
}
