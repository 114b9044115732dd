#version 430 core
// SSAO/Post/CrossBilateralFilterBlockCS (X and Y dispatches): the
// cross-bilateral filter of CrossBilateralFilterFP.glsl -- the same 13 taps
// along cDirection, the same weights w_s(k) w_p(k) (SSAOBilateral.glsl), the
// same guards -- with each invocation filtering a block of SSAO_CBF_BLOCK
// (default 8) consecutive pixels along the direction from one window of
// SSAO_CBF_BLOCK + 12 occlusion and depth values held in registers: 20
// fetches of each for 8 pixels instead of the fragment form's 13 per pixel.
// The weights are still computed per pixel and tap (they depend on both).
//
// Why registers and not shared memory: on llvmpipe a shared-memory read
// costs more than the NEAREST fetch it replaces (each lane's address is
// loaded on its own), so CrossBilateralFilterCS.glsl's tile in shared memory
// measures slower than fetching (docs/ssao.md, "The cross-bilateral filter
// on full coverage"); a window in registers needs no barrier either.
//
// The invocations walk the blocks (block += number of invocations):
// `thread_groups` in a compositor script is a fixed count (OGRE's form),
// while the viewport is not, so any count covers any target.
//
// The fragment form's values bit for bit: the taps are read at the same
// texels with the same samplers (NEAREST textureLod at pixel centres; the
// depth unit's border 0 off screen, the clamped occlusion), the same
// expressions weigh them, and a background centre writes 1, which is what
// the fragment X pass leaves there (its target's background mask) and so
// what its Y pass writes.

#define SSAO_COMPUTE 1

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#include "SSAOBilateral.glsl"

uniform sampler2D sAccessibility;    // occlusion (X) or the X dispatch's result (Y)
uniform vec2 cDirection;             // (1, 0) or (0, 1)
uniform float cSpatialSigma;         // pixels, default 3
layout(binding = 3, r32f) writeonly uniform image2D iFiltered;

const int N = 8;                     // pixels per invocation
const int SPAN = N + 12;

void main()
{
    setupCamera();
    ivec2 size = imageSize(iFiltered);
    ivec2 last = size - 1;
    bool vertical = abs(cDirection.y) > abs(cDirection.x);
    vec2 dir = vertical ? vec2(0.0, 1.0) : vec2(1.0, 0.0);
    ivec2 along = vertical ? ivec2(0, 1) : ivec2(1, 0);
    ivec2 across = along.yx;
    int blocksAlong = ((vertical ? size.y : size.x) + N - 1) / N;
    int blocks = blocksAlong * (vertical ? size.x : size.y);
    uvec3 groups = gl_NumWorkGroups * gl_WorkGroupSize;
    int stride = int(groups.x * groups.y * groups.z);
    uvec3 id = gl_GlobalInvocationID;
    int first = int(id.x + groups.x * (id.y + groups.y * id.z));
    float sigma = cSpatialSigma > 0.0 ? clamp(cSpatialSigma, 0.25, 64.0) : 3.0;
    float spatial = -1.44269504 / (2.0 * sigma * sigma);
    vec2 stepUv = dir * gInvViewport;

    for (int b = first; b < blocks; b += stride) {
        // neighbouring invocations (the lanes llvmpipe runs together) take
        // neighbouring blocks of a row: their fetches share cache lines
        ivec2 p0 = vertical ? ivec2(b % size.x, (b / size.x) * N)
                            : ivec2((b % blocksAlong) * N, b / blocksAlong);
        vec2 uv0 = (vec2(p0) + 0.5) * gInvViewport;
        float A[SPAN];
        float Z[SPAN];
        // written out: Mesa keeps a loop of this size a loop, and a window
        // indexed by a loop counter lives in memory, not registers
#define LOAD(i) { vec2 uv = uv0 + float(i - 6) * stepUv; \
            A[i] = textureLod(sAccessibility, uv, 0.0).r; Z[i] = gbufferViewDepth(uv); }
        LOAD(0) LOAD(1) LOAD(2) LOAD(3) LOAD(4) LOAD(5) LOAD(6) LOAD(7) LOAD(8) LOAD(9)
        LOAD(10) LOAD(11) LOAD(12) LOAD(13) LOAD(14) LOAD(15) LOAD(16) LOAD(17) LOAD(18) LOAD(19)
#undef LOAD
#define TAP(j, k) { float w = fastExp2(k * k * spatial + logPhotometric(dir * k, Z[j + 6 + int(k)])); \
            sum += w * A[j + 6 + int(k)]; wsum += w; }
#define PIXEL(j) { ivec2 p = p0 + j * along; float zc = Z[j + 6]; \
            setupBilateralAt(vec2(p) + 0.5, zc, gbufferNormal(uv0 + float(j) * stepUv)); \
            float sum = 0.0; float wsum = 0.0; \
            TAP(j, -6.0) TAP(j, -5.0) TAP(j, -4.0) TAP(j, -3.0) TAP(j, -2.0) TAP(j, -1.0) TAP(j, 0.0) \
            TAP(j, 1.0) TAP(j, 2.0) TAP(j, 3.0) TAP(j, 4.0) TAP(j, 5.0) TAP(j, 6.0) \
            float ao = validDepth(zc) ? saneAO(sum / wsum) : 1.0; \
            if (all(lessThanEqual(p, last))) imageStore(iFiltered, p, vec4(ao, 0.0, 0.0, 1.0)); }
        PIXEL(0) PIXEL(1) PIXEL(2) PIXEL(3) PIXEL(4) PIXEL(5) PIXEL(6) PIXEL(7)
#undef PIXEL
#undef TAP
    }
}
