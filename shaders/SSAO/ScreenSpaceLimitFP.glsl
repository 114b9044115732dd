#version 330 core
// SSAO/Limit/DepthMarch_fp: the screen-space limit, a measuring instrument
// for `compositor evaluate --limit` (issue 13), not a real-time technique.
//
// What it computes: the best any estimator that sees only the G-buffer
// (depth and normals) can do for the reference's AO, binary visibility
// within r: N cosine-weighted rays per pixel (Malley's method on p's normal,
// a randomised R2 low-discrepancy sequence, as the reference baker draws
// them), each marched in M steps up to exactly r, and a ray is blocked when
// a step lies behind the visible surface by less than the thickness t
// (cMarchThickness, a fraction of r; 0 or less = infinite). Output
//   A = 1 - (blocked rays) / N.
// A step's "visible surface" is the plane of the pixel it projects to
// (that pixel's point and stored normal), intersected with the step's view
// ray: exact for planar geometry at any depth slope, where comparing with
// the pixel centre's depth would read half a pixel of a slanted plane's
// depth gradient as occlusion. With infinite thickness and a scene in which
// nothing is hidden from the camera this equals ray casting within r
// (tests/eval/test_eval_limit.py checks it against the baker).
//
// Steps at t_j = r (j + xi) / (M - 1 + xi), xi per ray in (0, 1]: the last
// step is r itself, so a hit anywhere before r is found by infinite
// thickness. Off-screen steps and steps behind the eye see nothing (the
// depth buffer holds no information there): they never block.
//
// Guards: background, NaN or saturated centre -> 1; radius NaN, Inf, 0 or
// negative -> 1; a tap's plane seen within 3 degrees of edge-on, or with a
// zero or non-finite normal, falls back to the tap's depth; background taps
// never block; the precision margin SSAO_DEPTH_EPSILON * depth keeps a
// plane from blocking rays that leave it; counts clamped (rays 1..4096,
// steps 1..256); output clamped to [0, 1], NaN -> 1.

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"

uniform float cRayCount;         // rays per pixel, default 128
uniform float cRaySteps;         // steps per ray, default 32
uniform float cMarchThickness;        // thickness as a fraction of r; <= 0: infinite

out vec4 fragColour;

// PCG hash (Jarzynski and Olano 2020): per-pixel randomisation of the sequence.
uint pcg(uint v)
{
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

float unit(uint h) { return float(h >> 8) * (1.0 / 16777216.0); }

// Whether view-space point q lies behind the visible surface by less than
// thick (world units, along the view depth).
bool behindSurface(vec3 q, float thick)
{
    float zq = -q.z;
    vec2 uv = projectToUv(q);
    bool onScreen = zq > 0.0 && all(greaterThanEqual(uv, vec2(0.0)))
                    && all(lessThan(uv, vec2(1.0)));
    vec2 cell = floor(uv * gViewport) + 0.5;
    vec2 tuv = cell * gInvViewport;
    float zs = gbufferViewDepth(tuv);
    vec3 ns = gbufferNormal(tuv);
    vec3 s = viewRay(cell) * zs;
    // the tap's plane along q's view ray (z = -1 parametrisation)
    vec3 ray = q / max(zq, 1.0e-30);
    float n2 = dot(ns, ns);
    float denom = dot(ns, ray);
    bool planeOk = n2 > 0.5 && n2 < 2.0 && abs(denom) > 0.0523 * sqrt(n2 * dot(ray, ray));
    float zp = planeOk ? dot(ns, s) / denom : zs;
    zp = (isnan(zp) || isinf(zp)) ? zs : zp;
    float behind = zq - zp;
    return onScreen && validDepth(zs) && behind > SSAO_DEPTH_EPSILON * zq && behind < thick;
}

void main()
{
    SurfacePoint sp = surfacePoint();
    float r;
    vec3 v, n;
    if (!shadingPoint(sp, r, v, n)) {
        fragColour = vec4(1.0);
        return;
    }
    float z = sp.z;
    vec3 t, b;
    tangentFrame(n, t, b);
    int rays = cRayCount > 0.5 ? clamp(int(cRayCount + 0.5), 1, 4096) : 128;
    int steps = cRaySteps > 0.5 ? clamp(int(cRaySteps + 0.5), 1, 256) : 32;
    float thick = cMarchThickness > 0.0 ? cMarchThickness * r : 1.0e38;
    thick = isnan(thick) ? 1.0e38 : thick;

    uvec2 px = uvec2(gl_FragCoord.xy);
    uint seed = pcg(px.x + pcg(px.y));
    vec2 offset = vec2(unit(pcg(seed)), unit(pcg(seed ^ 0x9E3779B9u)));
    const vec2 R2 = vec2(0.7548776662, 0.5698402910);
    int blocked = 0;
    for (int i = 0; i < rays; ++i) {
        vec2 u = fract(offset + float(i + 1) * R2);
        float rad = sqrt(u.x);
        vec2 cs = fastCosSin(6.28318531 * u.y);
        vec3 w = t * (rad * cs.x) + b * (rad * cs.y) + n * sqrt(max(1.0 - u.x, 0.0));
        float xi = 1.0 - unit(pcg(seed + uint(i) * 0x632BE5ABu));     // (0, 1]
        float scale = r / (float(steps - 1) + xi);
        bool hit = false;
        for (int j = 0; j < steps; ++j) {
            vec3 q = sp.p + w * ((float(j) + xi) * scale);
            hit = hit || behindSurface(q, thick);
        }
        blocked += hit ? 1 : 0;
    }
    float result = saneAO(1.0 - float(blocked) / float(rays));
    fragColour = vec4(result, result, result, 1.0);
}
