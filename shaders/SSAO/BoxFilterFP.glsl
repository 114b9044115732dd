#version 330 core
// SSAO/Post/BoxFilter_fp: the 4x4 box filter matching the 4x4 interleaving
// tile of the techniques (seed section 4, "the naive 4x4 box filter").
//
// What it computes: the mean of the occlusion over a 4x4 window. A 4-tap box
// has no centre pixel: -2..+1 would shift the image by half a pixel (and so
// misplace every edge against the reference). This filter is centred: it
// uses the 5 taps -2..+2 with weights (1/2, 1, 1, 1, 1/2) per axis, a 4-wide
// box centred on the pixel. Taps -2 and +2 are the same phase of the 4-pixel
// tile, so every phase still has total weight 1: a 4x4-periodic pattern is
// removed exactly, like the plain 4x4 box does, and a constant is kept.
// 2D weights are the product of the axis weights (sum 16). The box is naive:
// it blurs across depth edges (see SmartBoxFilter).
//
// Guards: taps outside the viewport get weight 0 and the weights are
// renormalised (clamping to the edge would weight border pixels twice);
// this is done per axis, once per pixel, without branches (llvmpipe
// executes both sides of a branch); the 25 taps are written out, each one
// R32F fetch and two multiply-adds. A NaN tap makes the sum NaN, which the final guard turns into
// 1, and +-Inf clamps to 1 or 0 (the techniques never write such values;
// this only keeps a broken input from leaking out); output in [0, 1].

#include "SSAOCommon.glsl"

uniform sampler2D sOcclusion;

out vec4 fragColour;

void main()
{
    setupCamera();
    vec2 uv0 = gl_FragCoord.xy * gInvViewport;
    vec2 px = gl_FragCoord.xy;
    // per-axis weights (1/2, 1, 1, 1, 1/2), 0 off screen
    vec2 w0 = vec2(greaterThanEqual(px - 2.0, vec2(0.0))) * 0.5;
    vec2 w1 = vec2(greaterThanEqual(px - 1.0, vec2(0.0)));
    vec2 w3 = vec2(lessThan(px + 1.0, gViewport));
    vec2 w4 = vec2(lessThan(px + 2.0, gViewport)) * 0.5;
    vec2 wsum = w0 + w1 + 1.0 + w3 + w4;
    float sum = 0.0;
#define TAP(dx, dy) textureLod(sOcclusion, uv0 + vec2(dx, dy) * gInvViewport, 0.0).r
#define ROW(dy) (w0.x * TAP(-2.0, dy) + w1.x * TAP(-1.0, dy) + TAP(0.0, dy) + w3.x * TAP(1.0, dy) + w4.x * TAP(2.0, dy))
    sum = w0.y * ROW(-2.0) + w1.y * ROW(-1.0) + ROW(0.0) + w3.y * ROW(1.0) + w4.y * ROW(2.0);
#undef ROW
#undef TAP
    float ao = saneAO(sum / (wsum.x * wsum.y));
    fragColour = vec4(ao, ao, ao, 1.0);
}
