"""The G-buffer normal's octahedral encoding (shaders/SSAO/SSAOOctahedral.glsl)
against its numpy mirror (compositor.ssao.gbuffer), on the cases that break
such codes: the poles (+-z), the fold (the z = 0 circle, the diamond's edges),
the corners, an axis on the fold (sign(0) would send it to the centre), NaN,
Inf and pairs outside the square; and the half-float surface's error bound
over the sphere.
"""
from __future__ import annotations

import moderngl
import numpy as np
import pytest

from compositor.ssao.gbuffer import decode_normals, encode_normals
from ssao_harness import QUAD_VS, expand_includes

#: Tiny test shaders: one texel in, one texel out (the codec's two halves).
ENCODE_FS = """
#version 330 core
#include "SSAOOctahedral.glsl"
uniform sampler2D sIn;
out vec4 fragColour;
void main() { fragColour = vec4(octEncode(texelFetch(sIn, ivec2(gl_FragCoord.xy), 0).xyz), 0.0, 0.0); }
"""
DECODE_FS = """
#version 330 core
#include "SSAOOctahedral.glsl"
uniform sampler2D sIn;
out vec4 fragColour;
void main() { fragColour = vec4(octDecode(texelFetch(sIn, ivec2(gl_FragCoord.xy), 0).xy), 0.0); }
"""

_IDLE: dict[int, moderngl.Framebuffer] = {}


def _run(ctx: moderngl.Context, fs: str, data: np.ndarray, out_dtype: str = "f4",
         out_comps: int = 4) -> np.ndarray:
    """Run ``fs`` once per texel of ``data`` ((N, C) float32, C <= 4, laid out
    in one row); the output texel of each, as float32 (N, out_comps)."""
    idle = _IDLE.setdefault(id(ctx), ctx.simple_framebuffer((1, 1)))
    n = len(data)
    src = np.zeros((n, 4), np.float32)
    src[:, :data.shape[1]] = data
    prog = ctx.program(vertex_shader=QUAD_VS, fragment_shader=expand_includes(fs))
    tin = ctx.texture((n, 1), 4, src.tobytes(), dtype="f4")
    tout = ctx.texture((n, 1), out_comps, dtype=out_dtype)
    fbo = ctx.framebuffer(color_attachments=[tout])
    vao = ctx.vertex_array(prog, [])
    try:
        tin.use(0)
        prog["sIn"].value = 0
        fbo.use()
        ctx.viewport = (0, 0, n, 1)
        vao.render(moderngl.TRIANGLES, vertices=3)
        raw = fbo.read(components=out_comps, dtype=out_dtype)
        dt = np.float16 if out_dtype == "f2" else np.float32
        return np.frombuffer(raw, dt).reshape(n, out_comps).astype(np.float32)
    finally:
        idle.use()
        for obj in (vao, fbo, tout, tin, prog):
            obj.release()


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


#: Normals where the code has its seams.
EDGE_NORMALS = _unit([
    (0, 0, 1), (0, 0, -1),                            # the poles: centre, corners
    (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0),     # axes on the fold
    (1, 1, 0), (-1, 1, 0), (1, -1, 0), (-1, -1, 0),   # the fold's mid-edges
    (1, 1, 1e-6), (1, 1, -1e-6),                      # just either side of the fold
    (0.3, -0.7, 1e-7), (0.3, -0.7, -1e-7),
    (1e-7, 0, -1), (0, -1e-7, -1), (-1e-7, 1e-7, -1),  # near the -z pole: the corners
    (1, 2, 3), (-3, 1, -2), (0.2, -0.1, -5),
])


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    cos = np.sum(_unit(a) * _unit(b), axis=-1)
    return np.arccos(np.clip(cos, -1.0, 1.0))


def test_numpy_mirror_round_trips_exactly_on_the_seams():
    back = decode_normals(encode_normals(EDGE_NORMALS))
    assert np.all(_angle(back, EDGE_NORMALS) < 1e-6)
    # -z lands on a corner, +z on the centre, the fold on the diamond's edge
    e = encode_normals(EDGE_NORMALS[:6])
    np.testing.assert_array_equal(e[0], (0.0, 0.0))
    assert np.all(np.abs(e[1]) == 1.0)
    np.testing.assert_allclose(np.abs(e[2:6]).sum(axis=-1), 1.0)


def test_encoder_matches_numpy(gl_ctx):
    rng = np.random.default_rng(3)
    normals = np.concatenate([EDGE_NORMALS, _unit(rng.normal(size=(500, 3)))])
    got = _run(gl_ctx, ENCODE_FS, normals.astype(np.float32))[:, :2]
    want = encode_normals(normals.astype(np.float32))
    np.testing.assert_allclose(got, want, atol=2e-7)
    assert np.all(np.abs(got) <= 1.0)


def test_decoder_matches_numpy_and_is_unit(gl_ctx):
    inf = np.inf
    pairs = np.array([
        (0, 0), (1, 1), (-1, 1), (1, -1), (-1, -1),     # +z and the four corners (-z)
        (1, 0), (0, -1), (0.5, 0.5), (-0.3, 0.7),       # the diamond's edges: z = 0
        (0.5 + 1e-3, 0.5 + 1e-3), (0.5 - 1e-3, 0.5 - 1e-3),
        (0.999, 0.999), (1e-7, 1.0), (-1e-7, -1.0),
        (1.5, -2.0), (inf, 0.0), (-inf, inf), (65504.0, -65504.0),   # outside: clamped
    ] + [tuple(v) for v in np.random.default_rng(4).uniform(-1, 1, (300, 2))],
        dtype=np.float32)
    got = _run(gl_ctx, DECODE_FS, pairs)[:, :3]
    want = decode_normals(pairs)
    np.testing.assert_allclose(got, want, atol=3e-7)
    np.testing.assert_allclose(np.linalg.norm(got, axis=-1), 1.0, atol=3e-7)
    np.testing.assert_allclose(got[0], (0, 0, 1), atol=1e-7)
    np.testing.assert_allclose(got[1:5], np.tile((0, 0, -1), (4, 1)), atol=1e-7)
    np.testing.assert_allclose(got[5:9, 2], 0.0, atol=1e-7)
    # across the fold the normal moves continuously (no flip to the far side)
    assert _angle(got[9], got[10]) < 1e-2      # the pairs are 2.8e-3 apart


def test_nan_never_reaches_a_normal(gl_ctx):
    nan = np.nan
    pairs = np.array([(nan, 0), (0, nan), (nan, nan), (nan, np.inf)], np.float32)
    got = _run(gl_ctx, DECODE_FS, pairs)[:, :3]
    np.testing.assert_array_equal(got, 0.0)          # the broken normal readers replace
    np.testing.assert_array_equal(decode_normals(pairs), 0.0)
    # the encoder writes a finite point for any finite input, the zero vector included
    e = _run(gl_ctx, ENCODE_FS, np.array([(0, 0, 0), (1e-30, 0, 0), (0, 0, -1e-30)],
                                         np.float32))[:, :2]
    assert np.all(np.isfinite(e)) and np.all(np.abs(e) <= 1.0)


@pytest.mark.parametrize("target", ["f2"])
def test_half_float_surface_error_bound(gl_ctx, target):
    """Through the G-buffer's own format (PF_FLOAT16_GR): the stated 2.1e-3
    radians, on the seams and over the sphere. llvmpipe truncates floats to
    halves (measured: 99.99% of the stored pairs are the truncated values),
    so the bound is one half-ulp step at 1 (2^-11, about 2e-3 radians), not
    round-to-nearest's half of it."""
    rng = np.random.default_rng(5)
    normals = np.concatenate([EDGE_NORMALS, _unit(rng.normal(size=(4096, 3)))])
    stored = _run(gl_ctx, ENCODE_FS, normals.astype(np.float32), out_dtype=target, out_comps=2)
    got = _run(gl_ctx, DECODE_FS, stored)[:, :3]
    err = _angle(got, normals)
    assert err.max() < 2.1e-3, err.max()
    assert err.mean() < 7e-4, err.mean()
    np.testing.assert_allclose(np.linalg.norm(got, axis=-1), 1.0, atol=3e-7)


UNNORMALISED_FS = """
#version 330 core
#include "SSAOOctahedral.glsl"
uniform sampler2D sIn;
out vec4 fragColour;
void main() {
    vec3 m = octDecodeUnnormalised(texelFetch(sIn, ivec2(gl_FragCoord.xy), 0).xy);
    fragColour = vec4(m, dot(m, m));
}
"""


def test_the_unnormalised_decode_is_the_decode_before_its_normalisation(gl_ctx):
    """The edge-aware filters compare octDecodeUnnormalised's point with a
    unit normal and normalise once: its direction must be octDecode's, its
    length within the octahedron's [1/sqrt(3), 1], and NaN the zero vector
    (the broken normal the filters' guard turns into no normal edge)."""
    nan, inf = np.nan, np.inf
    pairs = np.array([(0, 0), (1, 1), (-1, 1), (1, 0), (0.5, 0.5), (-0.3, 0.7), (1e-7, 1.0),
                      (1.5, -2.0), (inf, 0.0), (-inf, inf)]
                     + [tuple(v) for v in np.random.default_rng(5).uniform(-1, 1, (300, 2))],
                     dtype=np.float32)
    got = _run(gl_ctx, UNNORMALISED_FS, pairs)
    m, m2 = got[:, :3], got[:, 3]
    assert np.all(m2 >= 1.0 / 3.0 - 1e-6) and np.all(m2 <= 1.0 + 1e-6)
    unit = _run(gl_ctx, DECODE_FS, pairs)[:, :3]
    np.testing.assert_allclose(m / np.sqrt(m2)[:, None], unit, atol=3e-7)
    broken = _run(gl_ctx, UNNORMALISED_FS,
                  np.array([(nan, 0), (0, nan), (nan, nan), (nan, inf)], np.float32))
    np.testing.assert_array_equal(broken, 0.0)
