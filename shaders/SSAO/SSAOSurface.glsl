// SSAOSurface.glsl: the G-buffer point under a fragment, read the one way
// every SSAO technique reads it (include after SSAOCommon.glsl).
//
// The decode API (gbufferViewDepth, gbufferViewPosition, gbufferDistance in
// SSAOSurfaceDepth.glsl, which shaders that read no normal include alone;
// gbufferNormal here) is the only code that knows the G-buffer's layout:
// every technique, filter and debug view reads the G-buffer through it, so
// that the layout (the formats of SSAO/GBuffer's mrt, GBufferFP.glsl's
// encoding) changes here and nowhere else (tests/shaders/test_ssao_gbuffer_api.py
// fails on a shader that samples the normal surface itself).
//
// Depth comes from the one-float surface 2 (the cheapest fetch on a software
// rasteriser), the stored normal from surface 0; the position is rebuilt from
// the depth along the pixel's view ray, and the face normal from its
// screen-space derivatives. surfacePoint() must run before any non-uniform
// branch: derivatives are undefined in divergent control flow.

#ifndef SSAO_SURFACE_GLSL
#define SSAO_SURFACE_GLSL

// ---- decode API: call setupCamera() first; uv addresses a texel (NEAREST) --

#include "SSAOSurfaceDepth.glsl"
#include "SSAOOctahedral.glsl"

uniform sampler2D sNormalDepth;      // G-buffer surface 0: the octahedron-encoded normal

// The view-space normal stored at uv: unit length, facing the eye where
// there is geometry. Only meaningful where gbufferViewDepth(uv) is valid
// (background decodes to +z: a reader must not tell background by its
// normal); zero where the stored pair is NaN, which readers replace
// (facingNormal, setupBilateral).
vec3 gbufferNormal(vec2 uv) { return octDecode(textureLod(sNormalDepth, uv, 0.0).rg); }

// The same normal before its normalisation: its direction, length in
// [1/sqrt(3), 1], and zero where the stored pair is NaN (octDecodeUnnormalised).
vec3 gbufferNormalUnnormalised(vec2 uv)
{
    return octDecodeUnnormalised(textureLod(sNormalDepth, uv, 0.0).rg);
}

#ifdef SSAO_GBUFFER_GATHER
// gbufferNormalUnnormalised of the 2x2 texels around the texel corner uv,
// in textureGather's order (columns: (x0, y1), (x1, y1), (x1, y0), (x0, y0)):
// two gathers for four fetches (a pass of the G-buffer's size, as
// gbufferViewDepthGather). A reader defines SSAO_GBUFFER_GATHER and
// enables GL_ARB_texture_gather and GL_ARB_gpu_shader5 (a gather's
// component: core from GLSL 4.00).
mat4x3 gbufferNormalsGather(vec2 uv)
{
    vec4 ex = textureGather(sNormalDepth, uv, 0);
    vec4 ey = textureGather(sNormalDepth, uv, 1);
    return mat4x3(octDecodeUnnormalised(vec2(ex.x, ey.x)), octDecodeUnnormalised(vec2(ex.y, ey.y)),
                  octDecodeUnnormalised(vec2(ex.z, ey.z)), octDecodeUnnormalised(vec2(ex.w, ey.w)));
}
#endif

// ---- the point under the fragment --------------------------------------
// (a compute shader, SSAO_COMPUTE, has no fragment: it uses the API above)
#ifndef SSAO_COMPUTE

// The fragment's pixel in the camera's viewport: gl_FragCoord, or with
// SSAO_HALF_PHASE (a half-resolution pass of temporally upsampled half
// resolution, SSAOHalfPhase.glsl) the full-resolution pixel the fragment
// evaluates this frame, in the G-buffer's viewport (surfacePoint sets the
// camera so), so that every sample is full-resolution GTAO's at that pixel.
#ifdef SSAO_HALF_PHASE
#include "SSAOHalfPhase.glsl"
vec2 gFragCoord;
#define SSAO_FRAG_COORD gFragCoord
#else
#define SSAO_FRAG_COORD gl_FragCoord.xy
#endif

struct SurfacePoint {
    vec2 uv;         // the fragment's texture coordinate
    float z;         // view depth -z; not validDepth(z) = background
    vec3 p;          // view-space position
    vec3 stored;     // the G-buffer's normal as stored (may be zero or flipped)
    vec3 face;       // face normal from derivatives, unnormalised
};

SurfacePoint surfacePoint()
{
    setupCamera();
#ifdef SSAO_HALF_PHASE
    vec2 texels = gbufferSize();
    setupCameraFor(vec4(texels, 1.0 / texels));
    gFragCoord = halfPhaseFragCoord(gl_FragCoord.xy);
#endif
    SurfacePoint s;
    s.uv = SSAO_FRAG_COORD * gInvViewport;
    s.z = gbufferViewDepth(s.uv);
    s.stored = gbufferNormal(s.uv);
    s.p = viewRay(SSAO_FRAG_COORD) * s.z;
    // (with SSAO_HALF_PHASE the derivatives span 2 pixels: only the face
    // normal's direction is used, where the stored normal is broken)
    s.face = cross(dFdx(s.p), dFdy(s.p));
    return s;
}

// The point's sample radius, its direction to the eye and its normal facing
// the eye (include SSAOCommon.glsl first); false where nothing can be
// occluded (background, far plane, a radius that is zero, negative or NaN),
// where a technique writes full accessibility.
bool shadingPoint(SurfacePoint sp, out float r, out vec3 v, out vec3 n)
{
    r = sampleRadius(sp.z);
    if (!validDepth(sp.z) || !(r > 0.0))
        return false;
    v = -sp.p / length(sp.p);
    n = facingNormal(sp.stored, v, sp.face);
    return true;
}
#endif

#endif
