"""SSAO/Post/EdgeAwareFilter and its separable form hold their picture to
1e-6: the filters' arithmetic and fetches are rewritten for speed
(docs/ssao.md, "SSAO/Post/EdgeAwareFilter", its cost), and a rewrite must
not move a pixel by more than float rounding.

The inputs are frozen beside the goldens (``<case>_input.npz``: the
G-buffer's normal and depth surfaces as the filters bind them, the occlusion
and the camera uniforms), so that a change of GTAO's own picture (another
branch's march, a new output channel) does not read as a change of the
filter: the cases are GTAO 2 x 8 (shared sequence) on the scenes of the GTAO
tests (the corner, the room with a sphere), a ramp and the 4x4 pattern on a
slanted wall cut by a board, the Cornell box through the executor at
r = 0.5, 1, 2 and the nave at r = 1, 2, and a room whose inputs carry every broken value the filters
guard (NaN, Inf and zero depth, NaN normal pairs, NaN and Inf occlusion).
The goldens were written by the filters of 3f5a39b (before the rewrite);
1e-6 is the bound the rewrite was held to (float32 rounding of the same
sums in another order is about 1e-7 here).
"""
from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest

from compositor.scene.camera import Camera
from ssao_harness import Texture, camera_uniforms, depth_texture, normal_texture
from ssao_scenes import (CORNELL_CAMERA, Plane, Sphere, render, room,
                         slanted_wall_and_board)
from ssao_techniques import FILTER_DEFAULTS, material_params, material_vector, run_technique

DATA = Path(__file__).with_suffix("")
GTAO_2X8 = dict(cSliceCount=2.0, cStepsPerSide=8.0, cSequence=1.0)
SEPARABLE = ("SSAO/Post/EdgeAwareFilterSeparable/X", "SSAO/Post/EdgeAwareFilterSeparable/Y")
#: the filters' option sets: the material's, XeGTAO's depth edge alone, the
#: correction without the normal and radius edges
OPTIONS = {
    "default": {},
    "xegtao": dict(cNormalTolerance=0.0, cGradientCorrection=0.0, cRadiusTolerance=0.0),
    "fit": dict(cNormalTolerance=0.0, cRadiusTolerance=0.0),
}


def _frozen(gbuf, occlusion: np.ndarray, r: float) -> dict[str, np.ndarray]:
    cam = camera_uniforms(gbuf.camera, *gbuf.size)
    return {"normal": normal_texture(gbuf.normal_depth).data,
            "depth": np.asarray(gbuf.view_depth(), np.float32),
            "occlusion": np.asarray(occlusion, np.float32), "radius": np.float32(r),
            **{f"cam_{k}": np.asarray(v, np.float64) for k, v in cam.items()}}


def _corner(runner):
    cam = Camera(position=(3.0, 4.0, 14.0), target=(1.0, 1.0, 0.0))
    gbuf = render(cam, 160, 120, [Plane((0, 0, 0), (0, 1, 0)), Plane((0, 0, 0), (0, 0, 1)),
                                  Plane((0, 0, 0), (1, 0, 0))])
    return _frozen(gbuf, run_technique(runner, "GTAO", gbuf, cSampleLengthWorldSpace=2.0,
                                       **GTAO_2X8), 2.0)


def _room_sphere(r: float):
    def make(runner):
        gbuf = render(CORNELL_CAMERA, 160, 120, room() + [Sphere((2.0, 1.5, 1.0), 1.5)])
        return _frozen(gbuf, run_technique(runner, "GTAO", gbuf, cSampleLengthWorldSpace=r,
                                           **GTAO_2X8), r)
    return make


def _slanted(pattern: bool):
    def make(runner):
        gbuf, board_px = slanted_wall_and_board()
        yy, xx = np.mgrid[0:48, 0:64]
        occ = ((xx & 3) + 4 * (yy & 3)) / 15.0 if pattern else 0.3 + 0.008 * xx + 0.004 * yy
        return _frozen(gbuf, np.where(board_px, 0.0, occ), 8.0)
    return make


def _broken(runner):
    """The room with a sphere, its inputs spoilt at scattered pixels."""
    gbuf = render(CORNELL_CAMERA, 96, 72, room() + [Sphere((2.0, 1.5, 1.0), 1.5)])
    data = _frozen(gbuf, run_technique(runner, "GTAO", gbuf, cSampleLengthWorldSpace=1.0,
                                       **GTAO_2X8), 1.0)
    rng = np.random.default_rng(13)
    h, w = data["depth"].shape
    for key, values in (("depth", (np.nan, np.inf, -np.inf, 0.0, 1e38)),
                        ("normal", (np.nan, np.inf, 0.0)),
                        ("occlusion", (np.nan, np.inf, -1.0, 2.0))):
        for v in values:
            rows, cols = rng.integers(0, h, 40), rng.integers(0, w, 40)
            data[key][rows, cols] = v
    return data


def _sample(name: str, r: float):
    def make(runner):
        from compositor.api import Resources
        from compositor.gl.context import shared_context
        from compositor.scene.presets import load_sample

        # the executor's helpers sit beside the executor's SSAO tests
        sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "ssao"))
        from ssao_run import GBUFFER, render as render_chain

        scene = load_sample(name)
        res = Resources.from_cfg(context=shared_context())
        try:
            size = (200, 150)
            img, (s0, s2) = render_chain(res, "SSAO/GTAO/NoFilter", size, scene,
                                         params={**GTAO_2X8, "cSampleLengthWorldSpace": r},
                                         textures=[(GBUFFER, 0), (GBUFFER, 2)])
        finally:
            res.release()
        cam = camera_uniforms(scene.camera, *size)
        return {"normal": np.ascontiguousarray(s0.astype(np.float16)),
                "depth": np.ascontiguousarray(s2[..., 0].astype(np.float32)),
                "occlusion": np.ascontiguousarray(img[..., 0].astype(np.float32)),
                "radius": np.float32(r),
                **{f"cam_{k}": np.asarray(v, np.float64) for k, v in cam.items()}}
    return make


CASES = {
    "corner": _corner, "room_r05": _room_sphere(0.5), "room_r1": _room_sphere(1.0),
    "slanted_ramp": _slanted(False), "slanted_pattern": _slanted(True), "broken": _broken,
    "cornell_r05": _sample("cornell", 0.5), "cornell_r1": _sample("cornell", 1.0),
    "cornell_r2": _sample("cornell", 2.0), "nave_r1": _sample("nave", 1.0),
    "nave_r2": _sample("nave", 2.0),
}


def _inputs(runner, case: str) -> dict[str, np.ndarray]:
    """The case's frozen inputs, made (and the test failed, to look at them)
    on the first run."""
    path = DATA / f"{case}_input.npz"
    if not path.is_file():
        DATA.mkdir(exist_ok=True)
        np.savez_compressed(path, **CASES[case](runner))
        pytest.fail(f"created the frozen inputs {path}", pytrace=False)
    with np.load(path) as data:
        return {k: data[k] for k in data.files}


def _run(runner, shader: str, data: dict, occlusion: np.ndarray, params: dict,
         defines: dict | None = None) -> np.ndarray:
    """The filter over the occlusion's size (the G-buffer's, or half of it)."""
    h, w = occlusion.shape
    cam = {k[4:]: (tuple(float(x) for x in v.reshape(-1)) if v.ndim else float(v))
           for k, v in data.items() if k.startswith("cam_")}
    cam["cViewportSize"] = (float(w), float(h), 1.0 / w, 1.0 / h)
    tex = {"sOcclusion": Texture(np.ascontiguousarray(occlusion), address="clamp"),
           "sNormalDepth": Texture(data["normal"], address="clamp"),
           "sDepth": depth_texture(data["depth"])}
    return runner.run(shader, (w, h), tex, {**cam, **params}, defines)[..., 0]


def filter_2d(runner, data: dict, occlusion: np.ndarray | None = None,
              defines: dict | None = None, **options) -> np.ndarray:
    params = {**FILTER_DEFAULTS["EdgeAwareFilter"],
              "cSampleLengthWorldSpace": float(data["radius"]), **options}
    occ = data["occlusion"] if occlusion is None else occlusion
    return _run(runner, "EdgeAwareFilterFP.glsl", data, occ, params, defines)


def filter_separable(runner, data: dict, **options) -> np.ndarray:
    out = data["occlusion"]
    for name in SEPARABLE:
        params = {**material_params(name), "cDirection": material_vector(name, "cDirection"),
                  "cSampleLengthWorldSpace": float(data["radius"]), **options}
        out = _run(runner, "EdgeAwareFilterSeparableFP.glsl", data, out, params)
    return out


@pytest.mark.parametrize("options", OPTIONS)
@pytest.mark.parametrize("case", CASES)
def test_the_2d_filter_keeps_its_picture(runner, golden_image, case, options):
    out = filter_2d(runner, _inputs(runner, case), **OPTIONS[options])
    assert np.all(np.isfinite(out)) and out.min() >= 0.0 and out.max() <= 1.0
    golden_image.check(out, max_error=1e-6)


@pytest.mark.parametrize("case", ["cornell_r1", "cornell_r05", "nave_r1", "broken"])
def test_the_2d_filter_keeps_its_picture_at_half_resolution(runner, golden_image, case):
    """SSAO/HalfResFiltered/<T> runs the filter on a half-resolution target
    over the full-resolution G-buffer (SSAO/Post/EdgeAwareFilter/AnySize):
    there a tap's G-buffer texel and its neighbour's are two texels apart,
    which a 2x2 gather does not read, so that variant fetches them
    (SSAO_EDGE_FILTER_FETCH) and keeps the picture; the gathering form would
    not (it differs there by far more than rounding)."""
    data = _inputs(runner, case)
    half = np.ascontiguousarray(data["occlusion"][::2, ::2])
    out = filter_2d(runner, data, occlusion=half, defines={"SSAO_EDGE_FILTER_FETCH": 1})
    assert out.shape == half.shape
    assert np.all(np.isfinite(out)) and out.min() >= 0.0 and out.max() <= 1.0
    golden_image.check(out, max_error=1e-6)
    gathered = filter_2d(runner, data, occlusion=half)
    assert np.abs(gathered - out).max() > 1e-3


@pytest.mark.parametrize("options", ["default", "xegtao"])
@pytest.mark.parametrize("case", CASES)
def test_the_separable_filter_keeps_its_picture(runner, golden_image, case, options):
    out = filter_separable(runner, _inputs(runner, case), **OPTIONS[options])
    assert np.all(np.isfinite(out)) and out.min() >= 0.0 and out.max() <= 1.0
    golden_image.check(out, max_error=1e-6)


def test_the_frozen_inputs_hold_what_the_filters_guard(runner):
    """The broken case reaches every guard: NaN, Inf and zero depths, NaN
    normal pairs, NaN occlusion (taps and centres)."""
    data = _inputs(runner, "broken")
    assert np.isnan(data["depth"]).sum() > 20 and np.isinf(data["depth"]).sum() > 40
    assert (data["depth"] == 0.0).sum() > 20
    assert np.isnan(data["normal"]).any(axis=-1).sum() > 20
    assert np.isnan(data["occlusion"]).sum() > 20
    # the filter's output is a number everywhere, the NaN taps' pixels 1
    out = filter_2d(runner, data)
    assert np.all(np.isfinite(out))


#: A probe of the decode API's gathers: 1 where a gather at the corner
#: gl_FragCoord + 0.5 (the texels (0, 0) .. (1, 1) from the fragment's) reads
#: another value than the fetch of the texel its order names (NaN = NaN),
#: 0 where all four agree; ORDER is the order the probe expects.
GATHER_PROBE = """
#version 330 core
#extension GL_ARB_texture_gather : require
#extension GL_ARB_gpu_shader5 : require
#define SSAO_GBUFFER_GATHER
#include "SSAOCommon.glsl"
#include "SSAOSurface.glsl"
out vec4 fragColour;
bool same(float a, float b) { return a == b || (isnan(a) && isnan(b)); }
void main()
{
    setupCamera();
    vec2 uvq = (gl_FragCoord.xy + 0.5) * gInvViewport;
    vec4 z4 = gbufferViewDepthGather(uvq);
    mat4x3 n4 = gbufferNormalsGather(uvq);
    const vec2 ORDER[4] = vec2[4](ORDER_LIST);
    float bad = 0.0;
    for (int i = 0; i < 4; ++i) {
        vec2 uv = (gl_FragCoord.xy + ORDER[i]) * gInvViewport;
        vec3 n = gbufferNormalUnnormalised(uv);
        bool ok = same(z4[i], gbufferViewDepth(uv)) && same(n4[i].x, n.x) && same(n4[i].y, n.y)
                  && same(n4[i].z, n.z);
        bad = ok ? bad : 1.0;
    }
    fragColour = vec4(bad, 0.0, 0.0, 1.0);
}
"""
#: textureGather's order: (x0, y1), (x1, y1), (x1, y0), (x0, y0)
GATHER_ORDER = "vec2(0.0, 1.0), vec2(1.0, 1.0), vec2(1.0, 0.0), vec2(0.0, 0.0)"


def test_the_gathers_read_the_texels_the_fetches_read(runner):
    """In textureGather's order, on the broken room (NaN, Inf, zero depths
    and normals) and at the border, where the quad's far texels are off
    screen (the depth's border 0, the normal's clamp); the probe itself
    fails on the order turned by one."""
    data = _inputs(runner, "broken")
    h, w = data["depth"].shape
    cam = {k[4:]: (tuple(float(x) for x in v.reshape(-1)) if v.ndim else float(v))
           for k, v in data.items() if k.startswith("cam_")}
    tex = {"sNormalDepth": Texture(data["normal"], address="clamp"),
           "sDepth": depth_texture(data["depth"])}
    good = runner.run(GATHER_PROBE.replace("ORDER_LIST", GATHER_ORDER), (w, h), tex, cam)
    np.testing.assert_array_equal(good[..., 0], 0.0)
    turned = "vec2(0.0, 0.0), vec2(0.0, 1.0), vec2(1.0, 1.0), vec2(1.0, 0.0)"
    wrong = runner.run(GATHER_PROBE.replace("ORDER_LIST", turned), (w, h), tex, cam)
    assert wrong[..., 0].mean() > 0.5


def test_the_any_size_variant_is_the_filter_with_fetches():
    """SSAO/Post/EdgeAwareFilter/AnySize (SSAO/HalfResFiltered/<T>'s filter)
    is SSAO/Post/EdgeAwareFilter's shader, parameters, sliders and units,
    its G-buffer taps fetched; the half-resolution chains use it."""
    from ssao_techniques import _library

    lib = _library()
    assert material_params("SSAO/Post/EdgeAwareFilter/AnySize") == \
        material_params("SSAO/Post/EdgeAwareFilter")
    full, any_size = (lib.materials[m].techniques[0].passes[0] for m in
                      ("SSAO/Post/EdgeAwareFilter", "SSAO/Post/EdgeAwareFilter/AnySize"))
    assert [t.name for t in any_size.texture_units] == [t.name for t in full.texture_units]
    # the same sliders: the half-resolution chains' filter is tuned as the filter
    sliders = [{p.name: p.slider and dataclasses.replace(p.slider, loc=None)
                for p in ps.programs["fragment"].params} for ps in (full, any_size)]
    assert sliders[0] == sliders[1] and sum(v is not None for v in sliders[0].values()) == 4
    prog = lib.programs[any_size.programs["fragment"].name]
    assert prog.source == lib.programs[full.programs["fragment"].name].source
    assert dict(prog.defines).get("SSAO_EDGE_FILTER_FETCH") == "1", prog.defines
    compositor = (Path(__file__).resolve().parents[2] / "materials" / "SSAO" /
                  "HalfResSlices.compositor").read_text()
    assert "material SSAO/Post/EdgeAwareFilter/AnySize" in compositor
    assert "material SSAO/Post/EdgeAwareFilter\n" not in compositor
