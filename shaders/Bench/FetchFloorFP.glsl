#version 330 core
#if defined(FLOOR_GATHERS)
// textureGather and its component argument (core from GLSL 4.00), as the
// passes whose gathers a floor repeats enable them
#extension GL_ARB_texture_gather : require
#extension GL_ARB_gpu_shader5 : require
#endif
// Bench/FetchFloor_fp: the fetch floor of a pass, for `compositor bench`.
//
// What it computes: nothing useful, on purpose. It makes the texture fetches
// a pass makes per pixel -- the same textures in the same formats, the same
// counts, a similar footprint (compositor/ssao/fetches.py declares them) --
// and sums what it fetched, so that the compiler keeps every fetch; the time
// of this pass is what the fetches alone cost, and a pass's time over its
// floor's is what its arithmetic and control flow cost.
// Fetches are made as the SSAO shaders make them (textureLod, NEAREST
// filtering, full-screen triangle, one output of the pass's format); the
// only arithmetic is the footprint offset of each fetch (constants after
// unrolling, turned per pixel of the 4x4 tile where the technique turns its
// kernel: two multiply-adds) and the sum.
//
// Specialised by defines (compositor/ssao/floor.py), for streams K = 0..5:
//   FLOOR<K>_COUNT        fetches of stream K (0: unused)
//   FLOOR<K>_PATTERN      0 point, 1 disk (sunflower), 2 rays (4 directions),
//                         3 line along x, 4 line along y, 5 box 5x5, 6 tile
//                         (a 4x4 wrap texture at the pixel's tile texel),
//                         7 kernel (texel i of a 32-wide kernel texture),
//                         8 quads (gather i % 9 of the 3x3 quads of 2x2
//                         texels that tile a 5x5 window, as the edge-aware
//                         filter reads it)
//   FLOOR<K>_GATHER       with pattern 8: the channel each textureGather reads
//   FLOOR<K>_SPREAD       footprint radius (half length) in pixels
//   FLOOR<K>_INTERLEAVED  1: turn the pattern per pixel of the 4x4 tile
//   FLOOR<K>_CHANNELS     1, 2 or 4: channels summed (all the texture has)
// sampler sFloor<K> is bound to stream K's texture.
//
// Guards: none needed for the result (it is discarded); counts are
// compile-time constants, so every loop unrolls where Mesa allows.

uniform vec4 cViewportSize;          // viewport_size (w, h, 1/w, 1/h)
uniform sampler2D sFloor0;
uniform sampler2D sFloor1;
uniform sampler2D sFloor2;
uniform sampler2D sFloor3;
uniform sampler2D sFloor4;
uniform sampler2D sFloor5;

out vec4 fragColour;

const float GOLDEN_ANGLE = 2.39996323;

#define BAYER_ROT(b) vec2(cos((float(b) + 0.5) * 0.39269908), sin((float(b) + 0.5) * 0.39269908))
const vec2 TILE_ROTATION[16] = vec2[16](
    BAYER_ROT(0), BAYER_ROT(8), BAYER_ROT(2), BAYER_ROT(10),
    BAYER_ROT(12), BAYER_ROT(4), BAYER_ROT(14), BAYER_ROT(6),
    BAYER_ROT(3), BAYER_ROT(11), BAYER_ROT(1), BAYER_ROT(9),
    BAYER_ROT(15), BAYER_ROT(7), BAYER_ROT(13), BAYER_ROT(5));

vec2 gUv0;
vec2 gInv;
vec2 gRot;

// Offset in pixels of fetch i of n for a footprint pattern.
vec2 offsetOf(int pattern, int i, int n, float spread)
{
    float fi = float(i);
    float fn = float(n);
    if (pattern == 1) {                          // sunflower disk
        float rr = spread * sqrt((fi + 0.5) / fn);
        return rr * vec2(cos(fi * GOLDEN_ANGLE), sin(fi * GOLDEN_ANGLE));
    }
    if (pattern == 2) {                          // 4 rays of n / 4 steps
        int steps = max(n / 4, 1);
        int k = i / steps;
        float t = spread * float(i - k * steps + 1) / float(steps);
        vec2 d = (k & 1) == 0 ? vec2(1.0, 0.0) : vec2(0.0, 1.0);
        return ((k & 2) == 0 ? d : -d) * t;
    }
    if (pattern == 3 || pattern == 4) {          // centred line
        float t = n > 1 ? (fi / (fn - 1.0) * 2.0 - 1.0) * spread : 0.0;
        return pattern == 3 ? vec2(t, 0.0) : vec2(0.0, t);
    }
    if (pattern == 5)                            // 5 x 5 box
        return (vec2(float(i % 5), float(i / 5)) - 2.0) * (spread * 0.5);
    return vec2(0.0);
}

vec4 fetchStream(sampler2D s, int pattern, int i, int n, float spread, bool interleaved)
{
    if (pattern == 6)                            // 4x4 wrap texture at the tile texel
        return textureLod(s, gl_FragCoord.xy * 0.25, 0.0);
    if (pattern == 7)                            // kernel texel i (32 wide, 16 high)
        return textureLod(s, (vec2(float(i & 31), float((i >> 5) & 15)) + 0.5)
                             * vec2(1.0 / 32.0, 1.0 / 16.0), 0.0);
    vec2 o = offsetOf(pattern, i, n, spread);
    if (interleaved)
        o = vec2(o.x * gRot.x - o.y * gRot.y, o.x * gRot.y + o.y * gRot.x);
    return textureLod(s, gUv0 + o * gInv, 0.0);
}

float channels(vec4 t, int n) { return n == 1 ? t.r : n == 2 ? t.r + t.g : dot(t, vec4(1.0)); }

// the texel corner shared by quad i's 2x2 texels (x0, y0) .. (x0 + 1, y0 + 1),
// x0 and y0 in -2, 0, 2
vec2 quadCorner(int i)
{
    vec2 q = vec2(float(i % 3), float((i / 3) % 3)) * 2.0 - 2.0;
    return (gl_FragCoord.xy + q + 0.5) * gInv;
}

// a gather's channel must be a constant expression: the stream's define
#define STREAM(S, COUNT, PATTERN, SPREAD, INTERLEAVED, CHANNELS) \
    for (int i = 0; i < COUNT; ++i) \
        acc += channels(fetchStream(S, PATTERN, i, COUNT, float(SPREAD), INTERLEAVED != 0), CHANNELS);
#define GATHER_STREAM(S, COUNT, COMPONENT) \
    for (int i = 0; i < COUNT; ++i) \
        acc += dot(textureGather(S, quadCorner(i), COMPONENT), vec4(1.0));

void main()
{
    gInv = cViewportSize.zw;
    gUv0 = gl_FragCoord.xy * gInv;
    ivec2 t = ivec2(gl_FragCoord.xy) & 3;
    gRot = TILE_ROTATION[t.x + 4 * t.y];
    float acc = 0.0;
#if defined(FLOOR0_GATHER)
    GATHER_STREAM(sFloor0, FLOOR0_COUNT, FLOOR0_GATHER)
#elif defined(FLOOR0_COUNT) && FLOOR0_COUNT > 0
    STREAM(sFloor0, FLOOR0_COUNT, FLOOR0_PATTERN, FLOOR0_SPREAD, FLOOR0_INTERLEAVED, FLOOR0_CHANNELS)
#endif
#if defined(FLOOR1_GATHER)
    GATHER_STREAM(sFloor1, FLOOR1_COUNT, FLOOR1_GATHER)
#elif defined(FLOOR1_COUNT) && FLOOR1_COUNT > 0
    STREAM(sFloor1, FLOOR1_COUNT, FLOOR1_PATTERN, FLOOR1_SPREAD, FLOOR1_INTERLEAVED, FLOOR1_CHANNELS)
#endif
#if defined(FLOOR2_GATHER)
    GATHER_STREAM(sFloor2, FLOOR2_COUNT, FLOOR2_GATHER)
#elif defined(FLOOR2_COUNT) && FLOOR2_COUNT > 0
    STREAM(sFloor2, FLOOR2_COUNT, FLOOR2_PATTERN, FLOOR2_SPREAD, FLOOR2_INTERLEAVED, FLOOR2_CHANNELS)
#endif
#if defined(FLOOR3_GATHER)
    GATHER_STREAM(sFloor3, FLOOR3_COUNT, FLOOR3_GATHER)
#elif defined(FLOOR3_COUNT) && FLOOR3_COUNT > 0
    STREAM(sFloor3, FLOOR3_COUNT, FLOOR3_PATTERN, FLOOR3_SPREAD, FLOOR3_INTERLEAVED, FLOOR3_CHANNELS)
#endif
#if defined(FLOOR4_GATHER)
    GATHER_STREAM(sFloor4, FLOOR4_COUNT, FLOOR4_GATHER)
#elif defined(FLOOR4_COUNT) && FLOOR4_COUNT > 0
    STREAM(sFloor4, FLOOR4_COUNT, FLOOR4_PATTERN, FLOOR4_SPREAD, FLOOR4_INTERLEAVED, FLOOR4_CHANNELS)
#endif
#if defined(FLOOR5_GATHER)
    GATHER_STREAM(sFloor5, FLOOR5_COUNT, FLOOR5_GATHER)
#elif defined(FLOOR5_COUNT) && FLOOR5_COUNT > 0
    STREAM(sFloor5, FLOOR5_COUNT, FLOOR5_PATTERN, FLOOR5_SPREAD, FLOOR5_INTERLEAVED, FLOOR5_CHANNELS)
#endif
    fragColour = vec4(acc);
}
