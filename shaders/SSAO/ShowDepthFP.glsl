#version 330 core
// SSAO/ShowDepth_fp: debug view of the G-buffer's linear depth.
// Shows w * cDepthScale as grey (w = distance / far clip distance); the
// default scale 10 maps the first tenth of the far distance to black..white.
// Background (w == 0) is black. Guards: NaN or Inf depth -> red, so broken
// G-buffer pixels stand out; grey clamped to [0, 1].

uniform sampler2D sNormalDepth;
uniform float cDepthScale;           // default 10

out vec4 fragColour;

void main()
{
    float w = texelFetch(sNormalDepth, ivec2(gl_FragCoord.xy), 0).w;
    if (isnan(w) || isinf(w)) {
        fragColour = vec4(1.0, 0.0, 0.0, 1.0);
        return;
    }
    float g = clamp(w * cDepthScale, 0.0, 1.0);
    fragColour = vec4(g, g, g, 1.0);
}
