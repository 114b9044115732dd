// SSAOOctahedral.glsl: the G-buffer normal's encoding, the two halves in one
// file so that the writer (GBufferFP.glsl) and the reader (SSAOSurface.glsl's
// gbufferNormal) cannot disagree; compositor/ssao/gbuffer.py is its numpy
// mirror (tests/shaders/test_ssao_octahedral.py holds them equal).
//
// A unit normal is mapped onto the octahedron |x| + |y| + |z| = 1, and the
// octahedron unfolded onto the square [-1, 1]^2: the upper half (z >= 0)
// is the diamond |u| + |v| <= 1, the lower half folded out over its edges
// into the corners (Meyer et al. 2010, "On floating-point normal vectors";
// Cigolle et al. 2014, "A survey of efficient representations for
// independent unit vectors"). Two numbers instead of three, with an error
// spread evenly over the sphere. In PF_FLOAT16_GR the decoded normal is
// within 2.1e-3 radians of the written one, 6e-4 on average: llvmpipe
// converts to half floats by truncation, which doubles round-to-nearest's
// 1.0e-3 (tests/shaders/test_ssao_octahedral.py checks the bound). The AO
// it costs: at most 0.0007 dB of PSNR against the ray-traced reference on
// any chain (docs/ssao.md "Speed on full coverage").
//
// Guards: the encoder takes a unit normal (GBufferFP.glsl guarantees one) and
// writes a finite point of the square for any finite input (a zero vector
// encodes as (0, 0), the +z normal); the decoder clamps its input to the
// square, so Inf or an out-of-range half float is a normal of the edge, and
// returns the zero vector for NaN (readers replace a zero normal by the face
// normal: facingNormal, setupBilateral); every other result is unit length.
// The fold is continuous: points just either side of an edge of the diamond
// decode to normals just either side of the z = 0 circle.

#ifndef SSAO_OCTAHEDRAL_GLSL
#define SSAO_OCTAHEDRAL_GLSL

// +1 or -1, never 0 (sign(0) would send the fold's points on an axis to the
// centre of the square).
vec2 octSignNotZero(vec2 v) { return vec2(v.x >= 0.0 ? 1.0 : -1.0, v.y >= 0.0 ? 1.0 : -1.0); }

vec2 octEncode(vec3 n)
{
    float l1 = abs(n.x) + abs(n.y) + abs(n.z);
    vec2 e = l1 > 0.0 ? n.xy / l1 : vec2(0.0);
    return n.z >= 0.0 ? e : (1.0 - abs(e.yx)) * octSignNotZero(e);
}

// The point of the octahedron that e (finite or Inf, not NaN) encodes:
// length in [1/sqrt(3), 1], the normal's direction.
vec3 octUnfold(vec2 e)
{
    e = clamp(e, -1.0, 1.0);
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    // the lower half: a corner folds back over its edge of the diamond
    float t = max(-n.z, 0.0);
    n.xy -= t * octSignNotZero(n.xy);
    return n;
}

vec3 octDecode(vec2 e)
{
    bool broken = isnan(e.x) || isnan(e.y);
    vec3 n = octUnfold(e);
    // |n| >= 1/sqrt(3) on the octahedron: no zero to divide by
    return broken ? vec3(0.0) : n * inversesqrt(dot(n, n));
}

// octDecode before its normalisation (octUnfold), the zero vector for NaN:
// for a reader that only compares its direction with a unit vector, whose
// one inversesqrt then serves both (the edge-aware filters).
vec3 octDecodeUnnormalised(vec2 e)
{
    return (isnan(e.x) || isnan(e.y)) ? vec3(0.0) : octUnfold(e);
}

#endif
