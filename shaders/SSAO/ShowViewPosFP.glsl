#version 330 core
// SSAO/ShowViewPos_fp: debug view of the G-buffer's view-space positions
// (surface 1), 0.5 + 0.5 * p * cPositionScale as colour; the default scale
// 0.05 shows +-20 units. Background (w == 0) is black. Guards: NaN or Inf
// positions -> magenta; colour clamped to [0, 1].

uniform sampler2D sViewPos;
uniform float cPositionScale;        // default 0.05

out vec4 fragColour;

void main()
{
    vec4 p = texelFetch(sViewPos, ivec2(gl_FragCoord.xy), 0);
    if (any(isnan(p)) || any(isinf(p))) {
        fragColour = vec4(1.0, 0.0, 1.0, 1.0);
        return;
    }
    fragColour = p.w > 0.0 ? vec4(clamp(0.5 + 0.5 * p.xyz * cPositionScale, 0.0, 1.0), 1.0)
                           : vec4(0.0, 0.0, 0.0, 1.0);
}
