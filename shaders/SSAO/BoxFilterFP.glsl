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
// this is done per axis, without branches (llvmpipe executes both sides of
// a branch), and the fetch coordinates are clamped so that no fetch is out
// of range. A NaN tap makes the sum NaN, which the final guard turns into
// 1, and +-Inf clamps to 1 or 0 (the techniques never write such values;
// this only keeps a broken input from leaking out); output in [0, 1].

uniform sampler2D sOcclusion;
uniform vec4 cViewportSize;

out vec4 fragColour;

float saneAO(float a) { return isnan(a) ? 1.0 : clamp(a, 0.0, 1.0); }

void main()
{
    ivec2 pix = ivec2(gl_FragCoord.xy);
    ivec2 last = ivec2(max(cViewportSize.xy, vec2(1.0))) - 1;
    // taps off screen get weight 0 (per axis) and are fetched at clamped
    // coordinates; no branches (llvmpipe runs both sides of one)
    float sum = 0.0;
    float wxsum = 0.0;
    float wysum = 0.0;
    for (int dy = -2; dy <= 2; ++dy) {
        int y = pix.y + dy;
        float wy = (y >= 0 && y <= last.y) ? ((dy == -2 || dy == 2) ? 0.5 : 1.0) : 0.0;
        float row = 0.0;
        wxsum = 0.0;
        for (int dx = -2; dx <= 2; ++dx) {
            int x = pix.x + dx;
            float wx = (x >= 0 && x <= last.x) ? ((dx == -2 || dx == 2) ? 0.5 : 1.0) : 0.0;
            row += wx * texelFetch(sOcclusion, clamp(ivec2(x, y), ivec2(0), last), 0).r;
            wxsum += wx;
        }
        sum += wy * row;
        wysum += wy;
    }
    float wsum = wxsum * wysum;
    float ao = saneAO(sum / wsum);
    fragColour = vec4(ao, ao, ao, 1.0);
}
