// SSAOBilateral.glsl: the range term of the depth-aware SSAO filters
// (SmartBoxFilterFP.glsl, CrossBilateralFilterFP.glsl), included after
// SSAOCommon.glsl.
//
// What it computes: the photometric weight of the seed's filters,
//   w_p = 1 / (1 + dz)^alpha,   alpha = cPhotometricExponent (default 10),
// with dz (world units) the distance of the tap's surface point p_s from the
// centre's tangent plane, |n_c . (p_s - p_c)|: zero on any plane, however
// slanted (a plain depth difference grows along a slanted wall and stops the
// filter there), and the depth step at an edge seen face on. Define
// SSAO_FILTER_DEPTH_DIFFERENCE for the plain |z_s - z_c| instead (the seed's
// form).
// The tap's point is p_s = viewRay(centre + o) z_s, and view rays are affine
// in the pixel, so n_c . p_s = z_s (a + o . b) with a = n_c . viewRay(centre)
// and b = n_c.xy * gRayScale: two multiply-adds per tap, and only the tap's
// depth is fetched (surface 2, one float).
//
// Speed (llvmpipe): its log2 and exp2 cost about 13 operations each (0.4 ms
// per call and pixel at 800x600, more than a fetch); the weight is needed
// only to about 1%, so SSAOCommon's fastLog2 / fastExp2 are used (the
// weight to 0.8% at alpha = 10, exact at dz = 0).
//
// Guards: a zero, NaN or Inf centre normal falls back to the depth
// difference (n_c = -z makes n_c . p the depth); background, NaN or Inf tap
// depths, and taps off screen (depth units use border addressing, border 0),
// get weight 0; alpha NaN -> 10, clamped to [0, 64]; a weight that is not a
// number (dz NaN) is 0.

uniform float cPhotometricExponent;  // 0..50, default 10

vec3 gBilateral;     // (a, b.x, b.y): n_c . viewRay(centre + o) = a + o . b
float gCentreNP;     // n_c . p_c
float gAlpha;        // cPhotometricExponent, guarded

// Set the range term's centre: the pixel (window position of its centre),
// its depth z (valid) and stored normal n. A compute shader has no
// gl_FragCoord, so it names the pixel (SSAO_COMPUTE).
void setupBilateralAt(vec2 pixel, float z, vec3 n)
{
    float n2 = dot(n, n);
    bool ok = n2 > 1.0e-12 && n2 < 1.0e38;
#ifdef SSAO_FILTER_DEPTH_DIFFERENCE
    ok = false;
#endif
    n = ok ? n * inversesqrt(n2) : vec3(0.0, 0.0, -1.0);
    float a = dot(n, viewRay(pixel));
    gBilateral = vec3(a, n.xy * gRayScale);
    gCentreNP = a * z;
    gAlpha = clamp(isnan(cPhotometricExponent) ? 10.0 : cPhotometricExponent, 0.0, 64.0);
}

#ifndef SSAO_COMPUTE
void setupBilateral(float z, vec3 n) { setupBilateralAt(gl_FragCoord.xy, z, n); }
#endif

// log2 of the photometric weight of a tap o pixels away with depth zs, or
// -1e30 (weight 0) when the tap is no surface.
float logPhotometric(vec2 o, float zs)
{
    float dz = abs(zs * (gBilateral.x + o.x * gBilateral.y + o.y * gBilateral.z) - gCentreNP);
    float lw = -gAlpha * fastLog2(1.0 + dz);
    return (validDepth(zs) && lw <= 0.0) ? lw : -1.0e30;
}
