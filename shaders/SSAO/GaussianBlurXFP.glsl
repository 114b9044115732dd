#version 330 core
// SSAO/UnsharpMask/GaussianBlurX_fp: horizontal half of the separable
// Gaussian blur of the depth buffer for unsharp masking (Luft, Colditz and
// Deussen, "Image Enhancement by Unsharp Masking the Depth Buffer",
// SIGGRAPH 2006); see UnsharpMaskFP.glsl for the whole technique.
//
// What it computes: a normalised convolution of the view-space depth
// D = -z / far (the paper's linear depth buffer; rebuilt from surface 0's
// distance w as w / |ray|, with ray the pixel's view ray at z = -1) with
// 19 taps k = -9..9 at pixel offsets round(k * cKernelWidthBias) and
// Gaussian weights g_k = exp(-k^2 / (2 * 3^2)) (+-9 taps = +-3 sigma).
// Background pixels (w == 0, no geometry) count as the far plane (D = 1), as
// in a depth buffer, instead of pulling the blur towards 0. Output:
// (sum g D, sum g) so that the vertical pass can normalise the 2D sum
// exactly (taps outside the viewport are dropped, so weights vary at the
// borders); the texture is PF_FLOAT32_GR.
//
// Guards: taps whose mirror tap is off screen get weight 0 (the support
// stays symmetric at the borders); NaN / Inf depth is read as
// background; kernel width bias clamped to [0, 16] (0 = all taps on the
// pixel: no blur, no darkening).

uniform sampler2D sNormalDepth;      // G-buffer surface 0
uniform float cKernelWidthBias;      // 0..10, default 1: tap spacing in pixels
uniform vec4 cViewportSize;
uniform float cFov;

out vec4 fragColour;

#define TAPS 9
const float SIGMA = 3.0;
const float BACKGROUND_DEPTH = 1.0;      // D of the far clip plane

bool validDepth(float w) { return !isnan(w) && w > 0.0 && w < 1.0e30; }

void main()
{
    ivec2 pix = ivec2(gl_FragCoord.xy);
    vec2 viewport = max(cViewportSize.xy, vec2(1.0));
    float ty = tan(0.5 * clamp(cFov, 1.0e-4, 3.1414));
    float tx = ty * viewport.x / viewport.y;
    // |view ray (x, y, -1)|^2 = rowPart + x^2: the row's share once
    float rowY = (gl_FragCoord.y / viewport.y * 2.0 - 1.0) * ty;
    float rowPart = 1.0 + rowY * rowY;
    int last = int(viewport.x) - 1;
    // symmetric support: a tap is used only if its mirror image is on screen
    // too, so the kernel stays centred at the borders (a one-sided kernel
    // there would read a slanted plane as a step)
    int reach = min(pix.x, last - pix.x);
    float spacing = clamp(isnan(cKernelWidthBias) ? 1.0 : cKernelWidthBias, 0.0, 16.0);
    float sum = 0.0;
    float wsum = 0.0;
    for (int k = -TAPS; k <= TAPS; ++k) {
        int off = int(floor(float(k) * spacing + 0.5));
        // no branch (llvmpipe runs both sides): weight 0 outside the support,
        // fetched at a clamped coordinate
        float g = abs(off) <= reach ? exp(-float(k * k) / (2.0 * SIGMA * SIGMA)) : 0.0;
        int x = clamp(pix.x + off, 0, last);
        float w = texelFetch(sNormalDepth, ivec2(x, pix.y), 0).w;
        float rx = ((float(x) + 0.5) / viewport.x * 2.0 - 1.0) * tx;
        // no geometry = the far plane, as in the paper's depth buffer:
        // a silhouette against the background is then a step away from the
        // viewer (no darkening in front of it), not a missing neighbourhood
        float d = validDepth(w) ? w * inversesqrt(rowPart + rx * rx) : BACKGROUND_DEPTH;
        sum += g * d;
        wsum += g;
    }
    fragColour = vec4(sum, wsum, 0.0, 1.0);
}
