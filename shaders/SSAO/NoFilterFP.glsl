#version 330 core
// SSAO/Post/NoFilter_fp: shows the raw occlusion texture.
//
// What it computes: A = occlusion.r, written as (A, A, A, 1), so that every
// filter's output has the same form and a technique can be judged unfiltered.
// Guards: NaN -> 1, else clamped to [0, 1] (the techniques already write
// values in [0, 1]; this keeps a broken technique from writing NaN out).

uniform sampler2D sOcclusion;
uniform vec4 cViewportSize;          // viewport_size (w, h, 1/w, 1/h)

out vec4 fragColour;

float saneAO(float a) { return isnan(a) ? 1.0 : clamp(a, 0.0, 1.0); }

void main()
{
    // textureLod at the pixel centre (NEAREST): half the cost of texelFetch
    // on llvmpipe
    float a = saneAO(textureLod(sOcclusion, gl_FragCoord.xy * cViewportSize.zw, 0.0).r);
    fragColour = vec4(a, a, a, 1.0);
}
