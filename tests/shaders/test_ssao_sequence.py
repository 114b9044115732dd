"""The shared low-discrepancy sequence (shaders/SSAO/SSAOSequence.glsl) and the
slice techniques' option to draw from it (cSequence = 1).

The sequence must be what its header says: R2 points shifted by a per-pixel
offset whose small neighbourhoods cover [0, 1) evenly. Measured on 64x64
pixels: the widest gap of a 4x4 window's 16 sorted x offsets (circular) is at
most 0.14 and of y offsets 0.12 (white noise: a median of 0.17, up to 0.4);
64 points of one pixel leave 11 of an 8x8 grid's cells empty (64
white-noise points leave about 23 on average, and rarely fewer than 16). GTAO and the bitmask with the shared
sequence meet the corner's closed forms within the tolerances of the paper's
tile (tests/shaders/test_ssao_gtao.py), measured.
"""
from __future__ import annotations

import sys
from pathlib import Path

import moderngl
import numpy as np
import pytest

from ssao_harness import QUAD_VS, expand_includes
from ssao_techniques import run_technique

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "eval"))
from test_ssao_gtao import (CAMERA, CONVERGED, R, SIZE, _expected,  # noqa: E402
                            _tile_means, corner_gbuffer)  # noqa: F401 (a fixture)

#: A tiny test shader: the pixel's offset in .xy, its point i = cIndex in .zw.
PROBE_FS = """
#version 330 core
#include "SSAOSequence.glsl"
uniform int cIndex;
out vec4 fragColour;
void main() {
    vec2 o = seqPixelOffset(gl_FragCoord.xy);
    fragColour = vec4(o, seqPoint(cIndex, o));
}
"""


_IDLE: dict[int, moderngl.Framebuffer] = {}


def _probe(ctx: moderngl.Context, size: tuple[int, int], index: int = 0) -> np.ndarray:
    # moderngl rebinds the framebuffer it last used after creating objects:
    # end every probe on a persistent one (as ShaderRunner does), never a released one
    idle = _IDLE.setdefault(id(ctx), ctx.simple_framebuffer((1, 1)))
    prog = ctx.program(vertex_shader=QUAD_VS, fragment_shader=expand_includes(PROBE_FS))
    if "cIndex" in prog:
        prog["cIndex"].value = index
    tex = ctx.texture(size, 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[tex])
    vao = ctx.vertex_array(prog, [])
    try:
        fbo.use()
        ctx.viewport = (0, 0, *size)
        vao.render(moderngl.TRIANGLES, vertices=3)
        out = np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32)
        return out.reshape(size[1], size[0], 4).copy()
    finally:
        idle.use()
        vao.release()
        fbo.release()
        tex.release()
        prog.release()


def _widest_gap(values: np.ndarray) -> float:
    v = np.sort(values)
    return float(max(np.max(np.diff(v)), v[0] + 1.0 - v[-1]))


def _window_gaps(channel: np.ndarray) -> np.ndarray:
    h, w = channel.shape
    return np.array([_widest_gap(channel[y:y + 4, x:x + 4].ravel())
                     for y in range(h - 3) for x in range(w - 3)])


def test_pixel_offsets_cover_every_small_window_evenly(gl_ctx):
    img = _probe(gl_ctx, (64, 64))
    assert np.all(img >= 0.0) and np.all(img < 1.0)
    for c, bound in ((0, 0.15), (1, 0.13)):
        gaps = _window_gaps(img[..., c])
        assert gaps.max() <= bound, (c, gaps.max())
    # the bound is one white noise misses: the test can fail
    white = np.random.default_rng(1).random((64, 64))
    assert _window_gaps(white).max() > 0.3


def test_points_of_one_pixel_are_low_discrepancy(gl_ctx):
    pts = np.array([_probe(gl_ctx, (4, 4), i)[1, 2, 2:] for i in range(64)])
    o = _probe(gl_ctx, (4, 4), 0)[1, 2, :2]
    # R2 shifted by the pixel's offset, as the header states
    i = np.arange(64)[:, None]
    expect = np.mod(o + i * np.array([0.7548776662, 0.5698402910]), 1.0)
    d = np.abs(pts - expect)
    assert np.all(np.minimum(d, 1.0 - d) < 1e-3)
    cells = np.floor(pts * 8).astype(int)
    empty = 64 - len({(a, b) for a, b in cells})
    assert empty <= 12, empty
    white = np.floor(np.random.default_rng(2).random((64, 2)) * 8).astype(int)
    assert 64 - len({(a, b) for a, b in white}) > 16


@pytest.mark.parametrize("name", ["GTAO", "VisibilityBitmask", "VisibilityBitmaskBackFaces"])
def test_shared_sequence_meets_the_closed_forms(runner, corner_gbuffer, name):  # noqa: F811
    conv = CONVERGED if name == "GTAO" else dict(cSliceCount=16.0, cStepsPerSide=32.0)
    ao = run_technique(runner, name, corner_gbuffer, cSampleLengthWorldSpace=R,
                       cSequence=1.0, **conv)
    err = _tile_means(ao) - _expected()
    assert np.all(np.abs(err) <= 0.03), err
    default = run_technique(runner, name, corner_gbuffer, cSampleLengthWorldSpace=R,
                            cSequence=1.0)
    err = _tile_means(default) - _expected()
    assert np.all(err >= -0.02) and np.all(err <= 0.06), err


def test_shared_sequence_is_an_option_not_the_default(runner, corner_gbuffer):  # noqa: F811
    paper = run_technique(runner, "GTAO", corner_gbuffer, cSampleLengthWorldSpace=R)
    unset = run_technique(runner, "GTAO", corner_gbuffer, cSampleLengthWorldSpace=R,
                          cSequence=0.0)
    shared = run_technique(runner, "GTAO", corner_gbuffer, cSampleLengthWorldSpace=R,
                           cSequence=1.0)
    assert np.array_equal(paper, unset)
    assert np.abs(shared - paper)[corner_gbuffer.hit].max() > 0.01
