#version 330 core
// SSAO/UnsharpMask/GaussianBlurY_fp: vertical half of the separable
// Gaussian blur of the depth buffer (Luft et al. 2006); see GaussianBlurXFP.
//
// What it computes: the same 19 taps vertically over the horizontal pass's
// (sum g D, sum g), then the normalised 2D convolution
//   B = sum_y g_y X.r / sum_y g_y X.g
// (exact: the normalisation is done once, over the whole 2D support).
// Output (B, total weight); total weight 0 means no valid depth around.
//
// Guards: taps whose mirror tap is off screen get weight 0 (symmetric
// support at the borders); a zero total weight gives
// (0, 0), which the unsharp-mask pass reads as "no blur available".

uniform sampler2D sBlurX;            // (sum g D, sum g) of the horizontal pass
uniform float cKernelWidthBias;
uniform vec4 cViewportSize;

out vec4 fragColour;

#define TAPS 9
const float SIGMA = 3.0;

void main()
{
    ivec2 pix = ivec2(gl_FragCoord.xy);
    int last = int(max(cViewportSize.y, 1.0)) - 1;
    int reach = min(pix.y, last - pix.y);            // symmetric support
    float spacing = clamp(isnan(cKernelWidthBias) ? 1.0 : cKernelWidthBias, 0.0, 16.0);
    float sum = 0.0;
    float wsum = 0.0;
    for (int k = -TAPS; k <= TAPS; ++k) {
        int off = int(floor(float(k) * spacing + 0.5));
        float g = abs(off) <= reach ? exp(-float(k * k) / (2.0 * SIGMA * SIGMA)) : 0.0;
        vec2 x = texelFetch(sBlurX, ivec2(pix.x, clamp(pix.y + off, 0, last)), 0).rg;
        // a NaN or Inf from the horizontal pass (never written there) is
        // dropped (selected away: 0 * NaN would still be NaN)
        bool bad = isnan(x.r) || isnan(x.g) || isinf(x.r) || isinf(x.g);
        sum += bad ? 0.0 : g * x.r;
        wsum += bad ? 0.0 : g * x.g;
    }
    fragColour = wsum > 0.0 ? vec4(sum / wsum, wsum, 0.0, 1.0) : vec4(0.0, 0.0, 0.0, 1.0);
}
