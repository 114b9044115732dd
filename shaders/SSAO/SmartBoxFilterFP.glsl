#version 330 core
// SSAO/Post/SmartBoxFilter_fp: the depth-aware 4x4 box filter (seed
// section 4, "smart box filter").
//
// What it computes: the centred 4x4 box of BoxFilterFP.glsl (5x5 taps,
// edge taps at half weight, so a 4x4-periodic pattern on one surface is
// removed), each tap also weighted by a photometric term so that the filter
// does not blur across depth discontinuities:
//   w = w_box * (1 + dz)^(-alpha),  alpha = cPhotometricExponent (default 10)
// dz (world units) is the distance between the two pixels' tangent planes,
// max(|n_c . (p_s - p_c)|, |n_s . (p_s - p_c)|): zero on any plane, however
// slanted (a plain depth difference grows along slanted walls and stops the
// filter there), and the depth step at an edge seen face on. Define
// SSAO_FILTER_DEPTH_DIFFERENCE to use |d_s - d_c| instead (the seed's form).
// Positions are rebuilt from G-buffer surface 0's depth; its normals are
// used as stored (the G-buffer writes unit normals).
//
// Guards: background centre -> its own occlusion; background, NaN or Inf
// taps get weight 0, and so do taps outside the viewport (without branches,
// fetched at clamped coordinates); a tap whose weight is not a number (a
// broken normal) gets weight 0; a NaN occlusion tap makes the result 1 (the
// techniques never write NaN); a zero or broken centre normal falls back to
// the depth difference; alpha clamped to [0, 64]; the centre has weight 1,
// so the sum never vanishes; output clamped to [0, 1].

uniform sampler2D sOcclusion;
uniform sampler2D sNormalDepth;      // G-buffer surface 0
uniform vec4 cViewportSize;
uniform float cFov;
uniform float farClipDistance;
uniform float cPhotometricExponent;  // 0..50, default 10

out vec4 fragColour;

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
    float centreAO = texelFetch(sOcclusion, pix, 0).r;
    if (!validDepth(c.w)) {
        float a = saneAO(centreAO);
        fragColour = vec4(a, a, a, 1.0);
        return;
    }
    float alpha = clamp(isnan(cPhotometricExponent) ? 10.0 : cPhotometricExponent, 0.0, 64.0);
    float dc = c.w * gFar;
    vec3 pc = normalize(viewRay(gl_FragCoord.xy)) * dc;
    vec3 nc = c.xyz;
    bool ncOk = unitNormal(nc);
    // taps off screen get weight 0 and are fetched at clamped coordinates;
    // no branches (llvmpipe runs both sides of one)
    ivec2 last = size - 1;
    float sum = 0.0;
    float wsum = 0.0;
    for (int dy = -2; dy <= 2; ++dy) {
        int y = pix.y + dy;
        float wy = (y >= 0 && y <= last.y) ? ((dy == -2 || dy == 2) ? 0.5 : 1.0) : 0.0;
        for (int dx = -2; dx <= 2; ++dx) {
            int x = pix.x + dx;
            float wx = (x >= 0 && x <= last.x) ? ((dx == -2 || dx == 2) ? 0.5 : 1.0) : 0.0;
            ivec2 s = clamp(ivec2(x, y), ivec2(0), last);
            float w = wx * wy
                    * photometric(s, texelFetch(sNormalDepth, s, 0), pc, nc, ncOk, dc, alpha);
            sum += w * texelFetch(sOcclusion, s, 0).r;
            wsum += w;
        }
    }
    float ao = saneAO(wsum > 0.0 ? sum / wsum : centreAO);
    fragColour = vec4(ao, ao, ao, 1.0);
}
