// SSAOGaussianBlur.glsl: the 19-tap Gaussian of SSAO/UnsharpMask's separable
// depth blur, shared by GaussianBlurXFP.glsl (the horizontal half, into a
// texture) and UnsharpMaskFP.glsl (the vertical half, used where it is
// computed), which define BLUR_AXIS 0 or 1 and include it after
// SSAOCommon.glsl.
//
// What it computes: B(p) = sum_k g_k d(p + off_k e) / sum_k g_k along axis e,
// 19 taps k = -9..9 at pixel offsets off_k = round(k * cKernelWidthBias),
// g_k = exp(-k^2 / (2 * 3^2)) (+-9 taps = +-3 sigma), d = sBlurInput's red
// channel. The support is kept symmetric at the screen's border (a tap is
// used only if its mirror tap is on screen too), so the weights depend on
// the pixel's position alone and the normalisation of the two passes
// multiplies to the 2D one: normalising each pass is exact (the horizontal
// pass writes one float, PF_FLOAT32_R).
//
// Speed (llvmpipe): a loop of constant length, which Mesa unrolls (written
// out by macros it runs no faster, measured), weights folded to constants;
// one R32F fetch and about 10 operations per tap, no branch. Fewer fetches
// do not pay here: the linear-sampling trick (pairs of taps merged into one
// bilinear fetch at the weighted offset) takes 10 LINEAR fetches that cost
// more than the 19 NEAREST ones, and so does textureGather
// (tests/shaders/bench_fetch_costs.py; docs/ssao.md "Speed").
//
// Guards: kernel width bias NaN -> 1, clamped to [0, 16] (0 = all taps on
// the pixel: no blur); the weight sum is at least g_0 = 1 (the centre tap is
// always inside); what blurInputDepth returns is finite by construction.

uniform float cKernelWidthBias;      // 0..10, default 1: tap spacing in pixels

// The depth a tap reads (defined by the including shader).
float blurInputDepth(vec2 uv);

float gaussianBlur()
{
    int axisPos = int(gl_FragCoord[BLUR_AXIS]);
    int axisLast = int(gViewport[BLUR_AXIS]) - 1;
    // symmetric support: taps within the pixel's distance to the nearer border
    int reach = min(axisPos, axisLast - axisPos);
    float spacing = clamp(isnan(cKernelWidthBias) ? 1.0 : cKernelWidthBias, 0.0, 16.0);
    vec2 axis = BLUR_AXIS == 0 ? vec2(1.0, 0.0) : vec2(0.0, 1.0);
    vec2 uv0 = gl_FragCoord.xy * gInvViewport;
    vec2 stepUv = axis * gInvViewport;
    float sum = 0.0;
    float wsum = 0.0;
    for (int k = -9; k <= 9; ++k) {
        float off = floor(float(k) * spacing + 0.5);
        // no branch: weight 0 outside the support; the fetch itself is
        // clamped to the screen by the sampler
        float g = abs(off) <= float(reach) ? exp(-float(k * k) / 18.0) : 0.0;
        sum += g * blurInputDepth(uv0 + off * stepUv);
        wsum += g;
    }
    return sum / wsum;
}
