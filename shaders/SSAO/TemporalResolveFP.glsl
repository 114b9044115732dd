#version 330 core
// SSAO/Post/Temporal/Resolve_fp: SSAO/Post/Temporal's accumulation
// (A, N, view depth, W) as an occlusion texture for the filter after it:
// (A, W, A, 1), the form GTAO writes (its ratio, and in .g the weight a
// ratio-of-sums filter gives it: here the frames' mean weight W, so that
// the filter's sum over taps of W A / sum of W is the ratio of all the
// window's frames' sums). A one-channel occlusion keeps A.
//
// Guards: none needed; the accumulation pass guards every value it writes.

uniform sampler2D sSource;
uniform vec4 cViewportSize;          // viewport_size (w, h, 1/w, 1/h)

out vec4 fragColour;

void main()
{
    vec4 acc = textureLod(sSource, gl_FragCoord.xy * cViewportSize.zw, 0.0);
    fragColour = vec4(acc.r, acc.a, acc.r, 1.0);
}
