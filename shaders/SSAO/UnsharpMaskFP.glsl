#version 330 core
// SSAO/UnsharpMask_fp: depth darkening by unsharp masking the depth buffer,
// after Luft, Colditz and Deussen, "Image Enhancement by Unsharp Masking the
// Depth Buffer", SIGGRAPH 2006.
//
// What it computes: the spatial importance function dD = G*D - D, the
// difference between the Gaussian-blurred depth (two separable passes,
// 19 x 19 taps, GaussianBlurX/YFP.glsl) and the depth itself. Where dD < 0
// the pixel lies behind its neighbourhood (behind the silhouette of a closer
// object, in a concave corner): the paper's depth darkening
//   A = 1 + lambda * min(dD, 0)
// darkens it; dD > 0 (in front of the neighbourhood) is left alone.
// D is the view-space depth -z / far (a plane's D is 1 / (affine function
// of the pixel), convex, so a plane's blur never lies in front of it and a
// plane is never darkened; the Euclidean distance is not convex everywhere).
// dD is measured relative to the pixel's depth, dD = (G*D - D) / D, so the
// look depends neither on the far clip distance (which scales the stored
// depth) nor on the scene's scale; lambda = cLambda (0..10, default 5).
// Not an ambient-occlusion estimate: a drop shadow from depth discontinuities
// (seed 5.1), with false occlusion from distant occluders.
//
// Guards: background / NaN / Inf depth -> 1; no valid blur (weight 0) -> 1;
// |dD| below the depth precision (SSAO_DEPTH_EPSILON) counts as 0;
// NaN in the blur -> 1; lambda NaN -> 0; output clamped to [0, 1].

uniform sampler2D sBlurred;          // (G*D, weight) from the vertical blur
uniform sampler2D sNormalDepth;      // G-buffer surface 0
uniform float cLambda;               // 0..10, default 5
uniform vec4 cViewportSize;
uniform float cFov;

out vec4 fragColour;

// Relative precision of the stored depth, for the margins that keep a
// surface from occluding itself: 1e-5 suits float32 G-buffers; define 2e-3
// for float16 ones (four half-ulps of an 11-bit significand), e.g. with
// preprocessor_defines SSAO_DEPTH_EPSILON=2e-3.
#ifndef SSAO_DEPTH_EPSILON
#define SSAO_DEPTH_EPSILON 1.0e-5
#endif

bool validDepth(float w) { return !isnan(w) && w > 0.0 && w < 1.0e30; }
float saneAO(float a) { return isnan(a) ? 1.0 : clamp(a, 0.0, 1.0); }

void main()
{
    ivec2 pix = ivec2(gl_FragCoord.xy);
    float w = texelFetch(sNormalDepth, pix, 0).w;
    vec2 blurred = texelFetch(sBlurred, pix, 0).rg;
    float ao = 1.0;
    if (validDepth(w) && blurred.g > 0.0) {
        vec2 viewport = max(cViewportSize.xy, vec2(1.0));
        float ty = tan(0.5 * clamp(cFov, 1.0e-4, 3.1414));
        vec2 ndc = gl_FragCoord.xy / viewport * 2.0 - 1.0;
        float d = w / length(vec3(ndc * vec2(ty * viewport.x / viewport.y, ty), 1.0));
        float lambda = isnan(cLambda) ? 0.0 : cLambda;
        // relative difference, less the float rounding of a 19x19 weighted
        // sum, so that a flat neighbourhood reads exactly 0
        float dD = (blurred.r - d) / d + SSAO_DEPTH_EPSILON;
        ao = 1.0 + lambda * min(dD, 0.0);
    }
    ao = saneAO(ao);
    fragColour = vec4(ao, ao, ao, 1.0);
}
