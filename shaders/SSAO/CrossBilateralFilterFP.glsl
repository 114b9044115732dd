#version 330 core
// SSAO/Post/CrossBilateralFilter (X and Y passes): a separable cross (joint)
// bilateral filter of the occlusion, after Tomasi and Manduchi, "Bilateral
// Filtering for Gray and Color Images", ICCV 1998, with the range term taken
// from the G-buffer instead of the filtered image (the "cross" part), as the
// seed's section 4 uses it.
//
// What it computes, along cDirection ((1, 0) for X, (0, 1) for Y):
//   A'(c) = sum_k w_s(k) w_p(k) A(c + k) / sum_k w_s(k) w_p(k),  k = -6..6
// (kernel width 13), with the spatial Gaussian w_s = exp(-k^2 / (2 sigma^2)),
// sigma = cSpatialSigma pixels (default 3), and the seed's photometric weight
//   w_p = 1 / (1 + dz)^alpha,   alpha = cPhotometricExponent (default 10)
// where dz (world units) is the distance between the two pixels' tangent
// planes, max(|n_c . (p_s - p_c)|, |n_s . (p_s - p_c)|): zero on any plane,
// however slanted, and the depth step at an edge seen face on. Define
// SSAO_FILTER_DEPTH_DIFFERENCE for the plain |d_s - d_c| instead.
// Run X then Y: the pair is the usual separable approximation of the 2D
// bilateral (exact for the spatial part, approximate for the range part).
// The 4x4 interleaving pattern on a plane is attenuated to about 1e-5 of its
// amplitude at sigma = 3 (a Gaussian's response at frequency 1/4).
//
// Positions are rebuilt from G-buffer surface 0's depth; its normals are
// used as stored (the G-buffer writes unit normals).
//
// Guards: background centre -> its own value; background, NaN or Inf taps
// get weight 0, and so do taps outside the viewport (without branches,
// fetched at clamped coordinates); a tap whose weight is not a number (a broken
// normal) gets weight 0; a NaN accessibility tap makes the result 1 (the
// techniques never write NaN); a zero or broken centre normal falls back to
// the depth difference; alpha clamped to [0, 64], sigma to [0.25, 64]
// (0 = unset -> 3); the centre tap has weight 1, so the sum never vanishes;
// output clamped to [0, 1].

uniform sampler2D sAccessibility;    // occlusion (X pass) or the X pass's result (Y pass)
uniform sampler2D sNormalDepth;      // G-buffer surface 0
uniform vec4 cViewportSize;
uniform float cFov;
uniform float farClipDistance;
uniform vec2 cDirection;             // (1, 0) or (0, 1)
uniform float cPhotometricExponent;  // 0..50, default 10
uniform float cSpatialSigma;         // pixels, default 3

out vec4 fragColour;

#define TAPS 6

// ---- shared conventions (kept identical in every SSAO shader) -------------
vec2 gViewport;      // viewport size in pixels
vec2 gTanHalf;       // (tan(fovx/2), tan(fovy/2))
float gFar;          // far clip distance (depth w = distance / gFar)
float gFootprint;    // a pixel's size at distance 1 from the eye

void setupCamera()
{
    gViewport = max(cViewportSize.xy, vec2(1.0));
    float fovy = clamp(cFov, 1.0e-4, 3.1414);
    float ty = tan(0.5 * fovy);
    gTanHalf = vec2(ty * gViewport.x / gViewport.y, ty);
    gFar = (farClipDistance > 0.0 && !isinf(farClipDistance)) ? farClipDistance : 1.0;
    gFootprint = 2.0 * ty / gViewport.y;
}

bool validDepth(float w) { return !isnan(w) && w > 0.0 && w < 1.0e30; }

// Unnormalised view ray (z = -1) through a window position in pixels (y up).
vec3 viewRay(vec2 pixel)
{
    vec2 ndc = pixel / gViewport * 2.0 - 1.0;
    return vec3(ndc * gTanHalf, -1.0);
}

float saneAO(float a) { return isnan(a) ? 1.0 : clamp(a, 0.0, 1.0); }

bool unitNormal(inout vec3 n)
{
    float len = length(n);
    if (!(len > 1.0e-6) || isinf(len) || any(isnan(n)))
        return false;
    n /= len;
    return true;
}

// Photometric weight (1 + dz)^-alpha of the tap at pixel s with G-buffer
// texel g, against the centre (pc, nc, dc); 0 for background or a weight
// that is not a number. With ncOk false (no usable centre normal) the depth
// difference is used.
float photometric(ivec2 s, vec4 g, vec3 pc, vec3 nc, bool ncOk, float dc, float alpha)
{
    if (!validDepth(g.w))
        return 0.0;
    float ds = g.w * gFar;
#ifdef SSAO_FILTER_DEPTH_DIFFERENCE
    float dz = abs(ds - dc);
#else
    vec3 delta = normalize(viewRay(vec2(s) + 0.5)) * ds - pc;
    float dz = ncOk ? max(abs(dot(nc, delta)), abs(dot(g.xyz, delta))) : abs(ds - dc);
#endif
    float w = exp2(-alpha * log2(1.0 + dz));
    return w >= 0.0 ? w : 0.0;
}
// ---------------------------------------------------------------------------

void main()
{
    setupCamera();
    ivec2 pix = ivec2(gl_FragCoord.xy);
    ivec2 size = ivec2(gViewport);
    vec4 c = texelFetch(sNormalDepth, pix, 0);
    float centreAO = texelFetch(sAccessibility, pix, 0).r;
    if (!validDepth(c.w)) {
        float a = saneAO(centreAO);
        fragColour = vec4(a, a, a, 1.0);
        return;
    }
    ivec2 dir = abs(cDirection.y) > abs(cDirection.x) ? ivec2(0, 1) : ivec2(1, 0);
    float alpha = clamp(isnan(cPhotometricExponent) ? 10.0 : cPhotometricExponent, 0.0, 64.0);
    float sigma = cSpatialSigma > 0.0 ? clamp(cSpatialSigma, 0.25, 64.0) : 3.0;
    float inv2s2 = 1.0 / (2.0 * sigma * sigma);
    float dc = c.w * gFar;
    vec3 pc = normalize(viewRay(gl_FragCoord.xy)) * dc;
    vec3 nc = c.xyz;
    bool ncOk = unitNormal(nc);

    // along the filter's axis: taps off screen get weight 0 and are fetched
    // at a clamped coordinate; no branches (llvmpipe runs both sides of one)
    int axisPos = dir.x != 0 ? pix.x : pix.y;
    int axisLast = (dir.x != 0 ? size.x : size.y) - 1;

    float sum = 0.0;
    float wsum = 0.0;
    for (int k = -TAPS; k <= TAPS; ++k) {
        int at = axisPos + k;
        float inside = (at >= 0 && at <= axisLast) ? 1.0 : 0.0;
        ivec2 s = pix + dir * (clamp(at, 0, axisLast) - axisPos);
        float w = inside * exp(-float(k * k) * inv2s2)
                * photometric(s, texelFetch(sNormalDepth, s, 0), pc, nc, ncOk, dc, alpha);
        sum += w * texelFetch(sAccessibility, s, 0).r;
        wsum += w;
    }
    float ao = saneAO(wsum > 0.0 ? sum / wsum : centreAO);
    fragColour = vec4(ao, ao, ao, 1.0);
}
