#version 330 core
// SSAO/HalfRes/Upsample_fp: a half-resolution occlusion brought to full
// resolution, depth-aware (joint bilateral upsampling, Kopf et al. 2007).
//
// A half-resolution technique pass (SSAO/HalfRes/<Technique>) runs one
// fragment per 2x2 block of full-resolution pixels; its fragment's centre
// falls on the block's centre, and the G-buffer's nearest-filtered fetch
// there reads the block's texel (2i+1, 2j+1), so that is the depth the low
// sample (i, j) was computed at. Each full-resolution pixel blends its four
// nearest low samples with the bilinear weights times a depth weight that
// falls with the relative depth difference: across a silhouette, samples of
// the other surface get almost no weight (a plain bilinear upsample bleeds
// the occluder's occlusion onto the background and halos onto the occluder).
// The weight is rational, not exp(): no transcendental per tap (llvmpipe).
//
// Guards: a full-resolution background pixel (depth 0, NaN or Inf) is open
// (1); a low sample on background or non-finite has weight 0 against
// geometry; if every weight vanishes (a pixel surrounded by other surfaces
// only) the nearest low sample is taken; NaN occlusion reads 1. Branch-free
// and no texelFetch (both cost on llvmpipe, docs/ssao.md): one gather of the
// four occlusions, four depth fetches and the pixel's own.

// textureGather in GLSL 3.30 (llvmpipe has it; core from 4.00)
#extension GL_ARB_texture_gather : require

uniform sampler2D sOcclusionHalf;    // the half-resolution occlusion, from `input 0`
uniform float cDepthSharpness;       // relative depth difference that halves a weight: 1 / this

out vec4 fragColour;

#include "SSAOCommon.glsl"
#include "SSAOSurfaceDepth.glsl"

// One tap: the bilinear weight times the depth weight of a low sample at
// view depth zq, against the pixel's depth z.
float tapWeight(float bl, float zq, float z, float sharp)
{
    float rel = abs(zq - z) / z * sharp;
    return validDepth(zq) ? bl / (1.0 + rel * rel) : 0.0;
}

void main()
{
    setupCamera();
    vec2 uv = gl_FragCoord.xy * gInvViewport;
    float z = gbufferViewDepth(uv);
    // low sample i holds texel 2i + 1's depth, whose centre is at fragment
    // coordinate 2i + 1.5: a fragment there takes sample i alone (2i + 1, the
    // corner the half-resolution fragment's centre maps to, put every sample
    // half a pixel off its depth: -1.2 dB, HalfResFiltered/GTAO, Cornell, r = 1)
    vec2 lowPos = (gl_FragCoord.xy - 1.5) * 0.5;
    vec2 base = floor(lowPos);
    vec2 f = lowPos - base;
    vec2 lowInv = 1.0 / vec2(textureSize(sOcclusionHalf, 0));
    // one gather fetches the four low samples around the pixel (GL's order:
    // x = (0, 1), y = (1, 1), z = (1, 0), w = (0, 0)); clamp addressing
    // repeats the edge samples at the borders
    vec4 a = textureGather(sOcclusionHalf, (base + 1.0) * lowInv);
    // each low sample's depth: the full-resolution texel it was computed at
    vec2 d = 2.0 * gInvViewport;
    vec2 uv00 = (2.0 * base + 1.5) * gInvViewport;
    float z00 = gbufferViewDepth(uv00);
    float z10 = gbufferViewDepth(uv00 + vec2(d.x, 0.0));
    float z01 = gbufferViewDepth(uv00 + vec2(0.0, d.y));
    float z11 = gbufferViewDepth(uv00 + d);
    float sharp = max(cDepthSharpness, 0.0);
    vec4 w = vec4(tapWeight((1.0 - f.x) * f.y, z01, z, sharp),
                  tapWeight(f.x * f.y, z11, z, sharp),
                  tapWeight(f.x * (1.0 - f.y), z10, z, sharp),
                  tapWeight((1.0 - f.x) * (1.0 - f.y), z00, z, sharp));
    bvec4 nan = isnan(a);
    a = vec4(nan.x ? 1.0 : a.x, nan.y ? 1.0 : a.y, nan.z ? 1.0 : a.z, nan.w ? 1.0 : a.w);
    float weight = w.x + w.y + w.z + w.w;
    // every weight vanished (only other surfaces around): the nearest sample
    vec2 nearestSide = step(0.5, f);
    float nearest = nearestSide.y > 0.5 ? (nearestSide.x > 0.5 ? a.y : a.x)
                                        : (nearestSide.x > 0.5 ? a.z : a.w);
    float ao = weight > 1.0e-6 ? dot(w, a) / weight : nearest;
    fragColour = vec4(validDepth(z) ? saneAO(ao) : 1.0);
}
