// SSAOSequence.glsl: the shared low-discrepancy sample sequence, the seed's
// "unified sample distribution": one 2D sequence that every technique can
// draw its directions (and step jitters) from, so that techniques compare
// at equal sample budgets on equal points rather than each on its paper's.
//
// The sequence is R2 (Roberts 2018, "The unreasonable effectiveness of
// quasirandom sequences"): x_i = frac(i * (1/g, 1/g^2)), g = 1.32471795...
// the plastic number, the 2D additive recurrence with the lowest known
// discrepancy for every prefix length (a technique may stop at any i).
// Each pixel shifts the whole sequence by its own offset (a Cranley-
// Patterson rotation, which keeps the discrepancy): the pixel's offset is
// interleaved gradient noise (Jimenez 2014) in x and the R2 dither
// frac(0.5 + px . (1/g, 1/g^2)) in y, two masks whose neighbourhoods of
// 3x3 to 5x5 pixels cover [0, 1) evenly, so that a small spatial filter
// averages well-spread offsets (white noise would clump).
// Unlike a technique's own 4x4 tile this has no period a 4x4 box can
// cancel exactly: it trades that exactness for even coverage at any filter
// size and none; evaluate --sweep measures which wins per technique.
//
// Guards: pixel coordinates are floored first (a fragment centre's .5 does
// not matter) and reduced mod 4096, so that float precision holds on the
// GL's largest viewports (IGN's fract of a product loses bits past ~10^4).

#ifndef SSAO_SEQUENCE_GLSL
#define SSAO_SEQUENCE_GLSL

const vec2 SEQ_R2 = vec2(0.7548776662, 0.5698402910);

// Interleaved gradient noise at integer pixel px, in [0, 1).
float seqIGN(vec2 px)
{
    return fract(52.9829189 * fract(dot(px, vec2(0.06711056, 0.00583715))));
}

// The pixel's offset of the shared sequence, both components in [0, 1).
vec2 seqPixelOffset(vec2 fragCoord)
{
    vec2 px = mod(floor(fragCoord), 4096.0);
    return vec2(seqIGN(px), fract(0.5 + dot(px, SEQ_R2)));
}

// The pixel's offset o advanced to frame f (>= 0) of a spatio-temporal
// sequence: o + f * R2, point f of the pixel's own R2 sequence, so that
// frames 0..N-1 of one pixel are a low-discrepancy set and every frame's
// offsets still cover a neighbourhood evenly (one shift for all pixels).
// f * R2 is formed from f's two low bytes apart (f mod 65536): a float's
// fraction of f * 0.75 keeps 8 bits at f ~ 65536, split it keeps 16.
vec2 seqFrameOffset(vec2 o, float f)
{
    float g = mod(max(floor(f), 0.0), 65536.0);
    float hi = floor(g * (1.0 / 256.0));
    float lo = g - 256.0 * hi;
    return fract(o + lo * SEQ_R2 + hi * fract(256.0 * SEQ_R2));
}

// Point i (0, 1, ...) of the shared sequence at a pixel of offset o, in [0, 1)^2.
vec2 seqPoint(int i, vec2 o)
{
    return fract(o + float(i) * SEQ_R2);
}

#endif
