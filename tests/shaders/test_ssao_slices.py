"""The slice geometry's cheap forms (shaders/SSAO/SSAOSlices.glsl) against the
forms they replace in GTAO's march: sliceCosine's (run, height) cosine equals
the cosine from V of sliceVector's mapped vector, for random points, normals,
slice directions and offsets (64 x 64 of them, one per pixel). Measured: within
4e-7 of each other, heights identical; 1e-5 allows another compiler's rounding.
"""
from __future__ import annotations

import moderngl
import numpy as np

from ssao_harness import QUAD_VS, camera_uniforms, expand_includes
from ssao_scenes import CORNELL_CAMERA

SIZE = (64, 64)

#: A tiny test shader: per pixel a random point, normal facing the eye, slice
#: direction and offset; (sliceVector's cosine, sliceCosine's, both heights).
PROBE_FS = """
#version 330 core
#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
#include "SSAOSlices.glsl"
out vec4 fragColour;
float rnd(vec2 p, float k) { return fract(sin(dot(p, vec2(12.9898, 78.233)) + k) * 43758.5453); }
void main() {
    setupCamera();
    vec2 q = gl_FragCoord.xy;
    vec3 p = vec3(rnd(q, 1.0) - 0.5, rnd(q, 2.0) - 0.5, -1.0 - 4.0 * rnd(q, 3.0));
    vec3 v = -normalize(p);
    vec3 n = normalize(vec3(rnd(q, 4.0), rnd(q, 5.0), rnd(q, 6.0)) - 0.5);
    n = dot(n, v) < 0.0 ? -n : n;
    setupSlices(p, n, 10.0);
    float phi = rnd(q, 7.0) * 3.14159265;
    SliceFrame f = sliceFrame(vec2(cos(phi), sin(phi)));
    vec3 delta = (vec3(rnd(q, 8.0), rnd(q, 9.0), rnd(q, 10.0)) - 0.5) * 0.5;
    vec4 h = sliceVector(f, delta);
    vec2 c = sliceCosine(f, delta);
    fragColour = vec4(dot(h.xyz, gSV) * inversesqrt(dot(h.xyz, h.xyz)), c.x, h.w, c.y);
}
"""


def _probe(ctx: moderngl.Context) -> np.ndarray:
    prog = ctx.program(vertex_shader=QUAD_VS, fragment_shader=expand_includes(PROBE_FS))
    for k, v in camera_uniforms(CORNELL_CAMERA, *SIZE).items():
        if k in prog:
            prog[k].value = v
    tex = ctx.texture(SIZE, 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[tex])
    vao = ctx.vertex_array(prog, [])
    idle = ctx.simple_framebuffer((1, 1))
    try:
        fbo.use()
        ctx.viewport = (0, 0, *SIZE)
        vao.render(moderngl.TRIANGLES, vertices=3)
        out = np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32)
        return out.reshape(SIZE[1], SIZE[0], 4).copy()
    finally:
        idle.use()
        for obj in (vao, fbo, tex, prog):
            obj.release()


def test_slice_cosine_equals_the_mapped_vectors_cosine(gl_ctx):
    out = _probe(gl_ctx)
    ref, cheap, h_ref, h_cheap = (out[..., i] for i in range(4))
    assert np.all(np.isfinite(out))
    # the cases are spread: both signs of height and cosines across (-1, 1)
    assert (h_ref > 0).mean() > 0.2 and (h_ref < 0).mean() > 0.2
    assert ref.min() < -0.5 and ref.max() > 0.5
    np.testing.assert_allclose(h_cheap, h_ref, atol=1e-6)
    np.testing.assert_allclose(cheap, ref, atol=1e-5)
