#version 430 core
// SSAO/Post/CrossBilateralFilterCS (X and Y dispatches): the cross-bilateral
// filter of CrossBilateralFilterFP.glsl -- the same 13 taps along cDirection,
// the same weights w_s(k) w_p(k) (SSAOBilateral.glsl), the same guards -- as a
// compute shader whose work group loads the occlusion and depth of its tile
// once into shared memory, so that a texel is fetched once per tile instead
// of once per tap (13 times) as the fragment form fetches it.
//
// A work group is 64 x 4 invocations; a tile is 64 pixels along the
// direction and 4 across it, with an apron of 6 texels at either end of each
// line (76 x 4 occlusion and depth values loaded, 304 of each per 256
// pixels). The Y dispatch is the X dispatch transposed (cDirection (0, 1)).
// The groups walk the tiles (tile += number of groups): `thread_groups` in a
// compositor script is a fixed count (OGRE's form), while the viewport is
// not, so any count covers any target, however small or large.
//
// The fragment form's values, bit for bit where the arithmetic is the
// same: the centre and its taps are read at the same texels (the fragment
// form's NEAREST textureLod at pixel centres), off-screen taps have depth 0
// (the depth unit's border) and the clamped occlusion, and a background
// centre writes 1, which is what the fragment X pass leaves there (its
// target's background mask) and so what the Y pass writes. Speed and the
// difference from the fragment form: docs/ssao.md.

#define SSAO_COMPUTE 1

layout(local_size_x = 64, local_size_y = 4, local_size_z = 1) in;

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#include "SSAOBilateral.glsl"

uniform sampler2D sAccessibility;    // occlusion (X) or the X dispatch's result (Y)
uniform vec2 cDirection;             // (1, 0) or (0, 1)
uniform float cSpatialSigma;         // pixels, default 3
layout(binding = 3, r32f) writeonly uniform image2D iFiltered;

const int TILE = 64;                 // pixels along the direction (local x)
const int LINES = 4;                 // lines across it (local y)
const int APRON = 6;                 // the kernel's half width
const int SPAN = TILE + 2 * APRON;

shared float shA[LINES][SPAN];
shared float shZ[LINES][SPAN];

void main()
{
    setupCamera();
    ivec2 size = imageSize(iFiltered);
    bool vertical = abs(cDirection.y) > abs(cDirection.x);
    vec2 dir = vertical ? vec2(0.0, 1.0) : vec2(1.0, 0.0);
    ivec2 along = vertical ? ivec2(0, 1) : ivec2(1, 0);
    ivec2 across = along.yx;
    int alongN = vertical ? size.y : size.x;
    int acrossN = vertical ? size.x : size.y;
    int tilesAlong = (alongN + TILE - 1) / TILE;
    int tiles = tilesAlong * ((acrossN + LINES - 1) / LINES);
    int groups = int(gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_NumWorkGroups.z);
    int group = int(gl_WorkGroupID.x + gl_NumWorkGroups.x
                    * (gl_WorkGroupID.y + gl_NumWorkGroups.y * gl_WorkGroupID.z));
    int lx = int(gl_LocalInvocationID.x);
    int ly = int(gl_LocalInvocationID.y);
    float sigma = cSpatialSigma > 0.0 ? clamp(cSpatialSigma, 0.25, 64.0) : 3.0;
    float spatial = -1.44269504 / (2.0 * sigma * sigma);
    ivec2 last = size - 1;

    // the trip count is the group's own (uniform in the group), so the
    // barriers are in uniform control flow
    for (int t = group; t < tiles; t += groups) {
        int start = (t % tilesAlong) * TILE;
        int line = (t / tilesAlong) * LINES + ly;
        for (int i = lx; i < SPAN; i += TILE) {
            vec2 uv = (vec2((start - APRON + i) * along + line * across) + 0.5) * gInvViewport;
            shA[ly][i] = textureLod(sAccessibility, uv, 0.0).r;
            shZ[ly][i] = gbufferViewDepth(uv);
        }
        barrier();

        ivec2 p = (start + lx) * along + line * across;
        int c = lx + APRON;
        float zc = shZ[ly][c];
        setupBilateralAt(vec2(p) + 0.5, zc, gbufferNormal((vec2(p) + 0.5) * gInvViewport));
        float sum = 0.0;
        float wsum = 0.0;
#define TAP(k) { float w = fastExp2(k * k * spatial + logPhotometric(dir * k, shZ[ly][c + int(k)])); \
        sum += w * shA[ly][c + int(k)]; wsum += w; }
        TAP(-6.0) TAP(-5.0) TAP(-4.0) TAP(-3.0) TAP(-2.0) TAP(-1.0) TAP(0.0)
        TAP(1.0) TAP(2.0) TAP(3.0) TAP(4.0) TAP(5.0) TAP(6.0)
#undef TAP
        float ao = validDepth(zc) ? saneAO(sum / wsum) : 1.0;
        if (all(lessThanEqual(p, last)))
            imageStore(iFiltered, p, vec4(ao, 0.0, 0.0, 1.0));
        barrier();
    }
}
