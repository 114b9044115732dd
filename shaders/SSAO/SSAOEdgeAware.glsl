// The centre's side of the edge-aware filters' weights (EdgeAwareFilterFP.glsl
// and its separable form EdgeAwareFilterSeparableFP.glsl, whose headers give
// the weights, their measurements and guards): one copy, so that the two
// forms test the same edges. Needs SSAOCommon.glsl (sampleRadius, viewRay,
// validDepth; setupCamera() run first).
struct EdgeCentre
{
    vec3 pc;            // the centre's view-space point
    vec3 nc;            // its unit normal where the normal edge is on
    bool useNormals;    // the normal edge: on, and the centre's normal sound
    float invNTol;      // 1 / t of the normal edge, 0 where it is off
    bool useRadius;     // the radius edge: on, and r sound
    float invQR;        // 1 / (q r), 0 where it is off
    float invTol;       // 1 / (k z_c) of the depth edge
};

EdgeCentre edgeCentre(float zc, vec3 ncRaw, float normalTolerance, float radiusTolerance,
                      float edgeTolerance)
{
    EdgeCentre e;
    // the normal edge: off by default, and where the centre's normal is broken
    float nTol = clamp(isnan(normalTolerance) ? 0.0 : normalTolerance, 0.0, 2.0);
    float nc2 = dot(ncRaw, ncRaw);
    e.useNormals = nTol > 0.0 && nc2 > 0.25 && nc2 < 4.0;
    e.nc = e.useNormals ? ncRaw * inversesqrt(nc2) : vec3(0.0);
    e.invNTol = e.useNormals ? 1.0 / nTol : 0.0;
    // the radius edge: r from the techniques' sample-length uniforms at the
    // centre's depth (sampleRadius: 0 where they are broken, then no edge)
    float q = isnan(radiusTolerance) ? 0.0 : min(radiusTolerance, 1.0e6);
    float qr = q * sampleRadius(zc);
    e.useRadius = qr > 0.0 && qr < 1.0e30 && validDepth(zc);
    e.invQR = e.useRadius ? 1.0 / qr : 0.0;
    e.pc = viewRay(gl_FragCoord.xy) * zc;
    float k = clamp(isnan(edgeTolerance) ? 0.02 : edgeTolerance, 1.0e-4, 10.0);
    e.invTol = 1.0 / (k * max(zc, 1.0e-30));
    return e;
}

// cRatioOfSums (both forms, compiled in with SSAO_RATIO_OF_SUMS=1: the
// programs of RatioOfSums.material): each tap weighted by its occlusion's .g,
// the open visibility GTAO writes beside its ratio (GTAOFP.glsl), so that the
// filter forms sum w vis / sum w open over its taps' slices instead of the
// mean of their ratios. On only where the option is and the centre's .g is
// a positive finite weight: a one-channel texture reads .g = 0 there, and
// the filter is then exactly the unweighted one. A tap's broken weight (NaN,
// Inf, negative) counts 0. Without the define a tap's factor is the constant
// 1 (the sample's filters: the per-tap selects cost them 2% of the frame).
bool ratioOfSums(float option, float centreOpen)
{
    return !isnan(option) && option > 0.5 && centreOpen > 0.0 && centreOpen < 1.0e30;
}

float openWeight(bool on, float open)
{
    return on ? (open > 0.0 && open < 1.0e30 ? open : 0.0) : 1.0;
}

#ifndef SSAO_RATIO_OF_SUMS
#define SSAO_RATIO_OF_SUMS 0
#endif
// a tap's factor, in main(), where `ros` is the centre's ratioOfSums()
// and the gather of four texels' open weights (the 2D filter reads its
// window as gathers; the occlusion's second channel is component 1)
#if SSAO_RATIO_OF_SUMS
#define OPEN_WEIGHT(open) openWeight(ros, open)
#define OPEN_GATHER(uv) textureGather(sOcclusion, uv, 1)
#else
#define OPEN_WEIGHT(open) 1.0
#define OPEN_GATHER(uv) vec4(0.0)
#endif
