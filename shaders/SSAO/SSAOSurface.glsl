// SSAOSurface.glsl: the G-buffer point under a fragment, read the one way
// every SSAO technique reads it (include after SSAOCommon.glsl).
//
// Depth comes from the one-float surface 2 (the cheapest fetch on a software
// rasteriser), the stored normal from surface 0; the position is rebuilt from
// the depth along the pixel's view ray, and the face normal from its
// screen-space derivatives. surfacePoint() must run before any non-uniform
// branch: derivatives are undefined in divergent control flow.

uniform sampler2D sNormalDepth;      // G-buffer surface 0: normal xyz, depth w
uniform sampler2D sDepth;            // G-buffer surface 2: view depth -z, 0 = background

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
    SurfacePoint s;
    s.uv = gl_FragCoord.xy * gInvViewport;
    s.z = textureLod(sDepth, s.uv, 0.0).r;
    s.stored = textureLod(sNormalDepth, s.uv, 0.0).xyz;
    s.p = viewRay(gl_FragCoord.xy) * s.z;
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
