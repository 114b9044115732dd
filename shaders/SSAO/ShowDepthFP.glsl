#version 330 core
// SSAO/ShowDepth_fp: debug view of the G-buffer's linear depth.
// Shows w * cDepthScale as grey (w = distance / far clip distance); the
// default scale 10 maps the first tenth of the far distance to black..white.
// The distance is rebuilt from the view depth, as the techniques rebuild
// positions. Background (no valid depth) is black. Guards: NaN or Inf depth
// -> red, so broken G-buffer pixels stand out; grey clamped to [0, 1].

#include "SSAOCommon.glsl"
#include "SSAOSurfaceDepth.glsl"

uniform float cDepthScale;           // default 10

out vec4 fragColour;

void main()
{
    setupCamera();
    float w = gbufferDistance(gl_FragCoord.xy * gInvViewport);
    if (isnan(w) || isinf(w)) {
        fragColour = vec4(1.0, 0.0, 0.0, 1.0);
        return;
    }
    float g = clamp(w * cDepthScale, 0.0, 1.0);
    fragColour = vec4(g, g, g, 1.0);
}
