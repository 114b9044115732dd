// The temporal passes' history read (TemporalFP.glsl, HalfResTemporalFP.glsl):
// this pixel's view-space point p reprojected into last frame's pixels by
// cPreviousFromCurrent and the history read there with bilinear weights over
// its 4 nearest texels, each kept only if it holds a history of p's surface
// (the plane test; TemporalFP.glsl says why a plane, not a depth). One copy,
// so that the full- and half-resolution accumulations reproject alike.
//
// An includer defines HISTORY_MIN_COUNT, the least sample count N_h a texel
// must hold to count as a history (1: a frame; 0: the half-resolution pass's
// upsample alone is a history too), and has included SSAOCommon.glsl and
// SSAOSurface.glsl.
//
// Guards: cHistoryValid < 0.5, q behind the eye, NaN, Inf or beyond 1e7 px ->
// nothing kept; off-screen taps and texels NaN, Inf, outside [0, 1],
// N_h < HISTORY_MIN_COUNT or > 1e6, W_h not in (0, 1e30) -> weight 0.

#ifndef SSAO_REPROJECTION_GLSL
#define SSAO_REPROJECTION_GLSL

#ifndef HISTORY_MIN_COUNT
#define HISTORY_MIN_COUNT 1.0
#endif

uniform sampler2D sHistory;          // last frame's output: (A, N, view depth, W)
uniform mat4 cPreviousFromCurrent;   // this frame's view space -> last frame's
uniform float cHistoryValid;         // 0: restart every pixel (first frame, cut)

// One history texel's contribution: its bilinear weight k if it holds a
// history of q's surface, else 0; then k S (S = A W), k N and k W.
vec4 historyTap(vec2 texel, float w, vec3 q, vec3 nq, float tol)
{
    vec4 h = textureLod(sHistory, (texel + 0.5) * gInvViewport, 0.0);
    bool inside = texel.x >= 0.0 && texel.y >= 0.0 && texel.x < gViewport.x
                  && texel.y < gViewport.y;
    bool held = h.r >= 0.0 && h.r <= 1.0 && h.g >= HISTORY_MIN_COUNT && h.g <= 1.0e6
                && validDepth(h.b) && h.a > 0.0 && h.a < 1.0e30;
    vec3 hp = viewRay(texel + 0.5) * h.b;
    float dist = abs(dot(nq, hp - q));
    float k = inside && held && dist < tol ? w : 0.0;
    return vec4(k, k * h.r * h.a, k * h.g, k * h.a);
}

// The kept taps' sums (k, k S, k N, k W) at p (normal n, both this frame's
// view space), the plane tolerance tolRel of the depth; still: the read
// snapped to a texel centre (within 1/1024 px), so that a still camera reads
// its own texel alone.
vec4 reprojectedHistory(vec3 p, vec3 n, float tolRel, out bool still)
{
    vec3 q = (cPreviousFromCurrent * vec4(p, 1.0)).xyz;
    vec3 nq = mat3(cPreviousFromCurrent) * n;
    float qz = -q.z;
    bool reproject = cHistoryValid >= 0.5 && qz > 0.0 && qz < 1.0e30;

    // last frame's pixel coordinate of q, texel centres at integers
    vec2 at = projectToUv(q) * gViewport - 0.5;
    vec2 near = floor(at + 0.5);
    still = all(lessThan(abs(at - near), vec2(1.0 / 1024.0)));
    at = still ? near : at;
    vec2 base = floor(at);
    vec2 f = at - base;
    reproject = reproject && !any(isnan(at)) && !any(isinf(at))
                && all(lessThan(abs(at), vec2(1.0e7)));
    float tol = tolRel * qz;

    vec4 acc = vec4(0.0);
    if (reproject) {
        acc += historyTap(base, (1.0 - f.x) * (1.0 - f.y), q, nq, tol);
        acc += historyTap(base + vec2(1.0, 0.0), f.x * (1.0 - f.y), q, nq, tol);
        acc += historyTap(base + vec2(0.0, 1.0), (1.0 - f.x) * f.y, q, nq, tol);
        acc += historyTap(base + vec2(1.0, 1.0), f.x * f.y, q, nq, tol);
    }
    return acc;
}

#endif
