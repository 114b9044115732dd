"""Every GLSL file of the sample compiles on this GL, in every variant the
scripts and the executor can select, and documents itself; the debug views."""
from __future__ import annotations

import re

import numpy as np
import pytest

from ssao_harness import SHADER_DIR, camera_uniforms, depth_texture, normal_texture, shader_source
from ssao_scenes import CORNELL_CAMERA, facing_plane, render, room

FRAGMENTS = sorted(p.name for p in SHADER_DIR.glob("*FP.glsl") if p.name != "GBufferFP.glsl")
#: Stages (a #version line first: fragment, vertex and compute programs) and
#: includes (shared code, no #version).
STAGES = sorted(p.name for p in SHADER_DIR.glob("*.glsl")
                if p.name.endswith(("FP.glsl", "VP.glsl", "CS.glsl")))
INCLUDES = sorted(p.name for p in SHADER_DIR.glob("*.glsl") if p.name not in STAGES)
#: Shaders that rebuild positions from the depth surface: they must use the
#: shared conventions of SSAOCommon.glsl, not copies.
COMMON_USERS = ["CrytekFP.glsl", "HemisphereMCFP.glsl", "HorizonBasedFP.glsl", "VolumetricFP.glsl",
                "CreaseShadingFP.glsl", "GaussianBlurXFP.glsl", "UnsharpMaskFP.glsl",
                "BoxFilterFP.glsl", "SmartBoxFilterFP.glsl", "CrossBilateralFilterFP.glsl",
                "GTAOFP.glsl", "VisibilityBitmask.glsl",
                "EdgeAwareFilterFP.glsl", "ScreenSpaceLimitFP.glsl"]

#: Defines the shaders understand, with values to try.
VARIANTS = {
    "SSAO_DEPTH_EPSILON": ["2.0e-3"],
    "CREASE_RINGS": [1, 7],
    "SSAO_FILTER_DEPTH_DIFFERENCE": [1],
    # the plain estimator and the fast form (test_ssao_unrolled compares them)
    "SSAO_UNROLLED": [0, 1],
    # the cross-bilateral kernel's half width (SSAO/Post/CrossBilateralFilter7: 3)
    "SSAO_CBF_RADIUS": [3, 4, 5],
}

#: The paper each technique's header must cite (by first author).
CITATIONS = {
    "CrytekFP.glsl": "Kajalin",
    "HemisphereMCFP.glsl": "Ritschel",
    "HorizonBasedFP.glsl": "Bavoil",
    "VolumetricFP.glsl": "Szirmay-Kalos",
    "CreaseShadingFP.glsl": "Fox",
    "UnsharpMaskFP.glsl": "Luft",
    "GaussianBlurXFP.glsl": "Luft",
    "CrossBilateralFilterFP.glsl": "Tomasi",
    "GTAOFP.glsl": "Jimenez",
    "VisibilityBitmask.glsl": "Therrien",
    "EdgeAwareFilterFP.glsl": "XeGTAO",
}


def _header(name: str) -> str:
    lines = (SHADER_DIR / name).read_text().splitlines()
    out = []
    for ln in lines[1 if lines[0].startswith("#version") else 0:]:
        if not ln.startswith("//"):
            break
        out.append(ln)
    return "\n".join(out)


def test_every_shader_is_glsl_330_core():
    assert len(STAGES) >= 18
    for name in STAGES:
        # compute programs are GL 4.3's
        version = "#version 430 core" if name.endswith("CS.glsl") else "#version 330 core"
        assert (SHADER_DIR / name).read_text().splitlines()[0] == version, name


@pytest.mark.parametrize("name", INCLUDES)
def test_includes_have_no_version_and_are_guarded_or_used_once(name):
    """An include is pasted into a stage after its #version: it must not
    carry one; the shared conventions are guarded against double inclusion."""
    text = (SHADER_DIR / name).read_text()
    assert "#version" not in text, name
    users = [s for s in STAGES if f'#include "{name}"' in (SHADER_DIR / s).read_text()]
    assert users, f"{name} is included by no shader"
    if name in ("SSAOCommon.glsl", "SSAOKernels.glsl"):
        guard = re.search(r"^#ifndef (\w+)\n#define \1$", text, re.M)
        assert guard, f"{name}: include guard missing"


def test_no_include_directive_in_comments():
    """moderngl expands `#include "X"` anywhere in the text, comments included,
    and fails on names it does not know: keep the directive out of comments."""
    for f in SHADER_DIR.glob("*.glsl"):
        for ln in f.read_text().splitlines():
            if "#include" in ln:
                assert ln.lstrip().startswith("#include"), f"{f.name}: {ln}"


@pytest.mark.parametrize("name", FRAGMENTS)
def test_fragment_shader_compiles(runner, name):
    runner.program(name)


@pytest.mark.parametrize("name", FRAGMENTS)
def test_fragment_shader_compiles_with_every_define(runner, name):
    src = shader_source(name)
    used = [d for d in VARIANTS if re.search(rf"\b{d}\b", src)]
    for d in used:
        for value in VARIANTS[d]:
            runner.program(name, {d: value})


@pytest.mark.parametrize("mask", [None, 1, 2, 3, 4, 5, 6, 7])
def test_gbuffer_program_links(runner, mask):
    runner.program("GBufferFP.glsl", None if mask is None else {"COMPOSITOR_MRT_MASK": mask},
                   vertex="GBufferVP.glsl")


@pytest.mark.parametrize("name", sorted(p.name for p in SHADER_DIR.glob("*.glsl")))
def test_header_states_what_and_guards(name):
    head = _header(name)
    assert len(head.splitlines()) >= 3, f"{name}: header comment missing"
    if name in CITATIONS:
        assert CITATIONS[name] in head, f"{name}: header must cite {CITATIONS[name]}"
        assert "What it computes" in head
    if name.endswith("FP.glsl"):
        assert "Guards" in head, f"{name}: header must state its guards"


def _function_text(text: str, signature: str) -> str | None:
    """The text of the GLSL function starting with ``signature`` (braces matched)."""
    i = text.find(signature)
    if i < 0:
        return None
    j = text.index("{", i)
    depth = 0
    for k in range(j, len(text)):
        depth += {"{": 1, "}": -1}.get(text[k], 0)
        if depth == 0:
            return text[i:k + 1]
    raise AssertionError(f"unbalanced braces after {signature!r}")


#: Helpers SSAOCommon.glsl defines; no stage may define its own copy.
COMMON_HELPERS = ["void setupCamera()", "bool validDepth(float z)", "vec3 viewRay(vec2 pixel)",
                  "vec2 projectToUv(vec3 s)", "vec3 pixelCentreRay(vec2 uv)",
                  "float sampleRadius(float z)",
                  "vec3 facingNormal(vec3 n, vec3 toEye, vec3 face)",
                  "void tangentFrame(vec3 n, out vec3 t, out vec3 b)",
                  "vec2 tileRotation(vec2 fragCoord)"]


def test_shared_helpers_live_in_one_include():
    """The conventions are written once (SSAOCommon.glsl) and included, not
    copied: every shader that rebuilds positions includes it and defines
    none of its helpers itself."""
    common = (SHADER_DIR / "SSAOCommon.glsl").read_text()
    for sig in COMMON_HELPERS:
        assert _function_text(common, sig) is not None, sig
    for name in COMMON_USERS:
        text = (SHADER_DIR / name).read_text()
        assert '#include "SSAOCommon.glsl"' in text, name
        for sig in COMMON_HELPERS:
            assert sig not in text, f"{name} defines its own {sig}"


def test_kernel_include_matches_the_textures():
    """SSAOKernels.glsl is generated from the kernel textures; a stale copy
    would make the 32-sample path and the texture path disagree."""
    from compositor.ssao.kernels import include_path, render_include

    assert include_path().read_text() == render_include(), \
        "run python -m compositor.ssao.kernels"


# --------------------------------------------------------------------------
# Debug views
# --------------------------------------------------------------------------

def _gbuffer_units(runner, shader, gbuf, normal_depth=None, view_depth=None) -> dict:
    """The G-buffer surfaces, as ShowGBuffer.material binds them, that
    ``shader`` samples (which ones is SSAOSurface.glsl's business)."""
    units = {"sNormalDepth": normal_texture(gbuf.normal_depth if normal_depth is None
                                             else normal_depth),
             "sDepth": depth_texture(gbuf.view_depth() if view_depth is None else view_depth)}
    prog = runner.program(shader)
    return {name: tex for name, tex in units.items() if name in prog}


def test_show_normals(runner):
    gbuf = render(CORNELL_CAMERA, 64, 48, room())
    out = runner.run("ShowNormalsFP.glsl", gbuf.size, _gbuffer_units(runner, "ShowNormalsFP.glsl", gbuf),
                     camera_uniforms(gbuf.camera, *gbuf.size))
    np.testing.assert_allclose(out[gbuf.hit][:, :3],
                               gbuf.normal_depth[gbuf.hit][:, :3] * 0.5 + 0.5, atol=1e-6)
    assert np.all(out[~gbuf.hit] == [0.0, 0.0, 0.0, 1.0])


def test_show_depth(runner):
    gbuf = render(CORNELL_CAMERA, 64, 48, room())
    out = runner.run("ShowDepthFP.glsl", gbuf.size, _gbuffer_units(runner, "ShowDepthFP.glsl", gbuf),
                     {**camera_uniforms(gbuf.camera, *gbuf.size), "cDepthScale": 10.0})
    np.testing.assert_allclose(out[..., 0], np.clip(gbuf.normal_depth[..., 3] * 10.0, 0, 1),
                               atol=1e-5)
    assert np.all(out[~gbuf.hit][:, :3] == 0.0)


def test_show_view_pos(runner):
    """The position the techniques see: rebuilt from the depth surface."""
    gbuf = render(CORNELL_CAMERA, 64, 48, room())
    out = runner.run("ShowViewPosFP.glsl", gbuf.size,
                     _gbuffer_units(runner, "ShowViewPosFP.glsl", gbuf),
                     {**camera_uniforms(gbuf.camera, *gbuf.size), "cPositionScale": 0.05})
    expected = np.clip(0.5 + 0.5 * gbuf.position[..., :3] * 0.05, 0, 1)
    np.testing.assert_allclose(out[gbuf.hit][:, :3], expected[gbuf.hit], atol=1e-5)
    assert np.all(out[~gbuf.hit][:, :3] == 0.0)


@pytest.mark.parametrize("shader,broken,marker", [
    ("ShowDepthFP.glsl", "depth", (1.0, 0.0, 0.0)),
    ("ShowNormalsFP.glsl", "normal", (1.0, 0.0, 1.0)),
    ("ShowNormalsFP.glsl", "depth", (1.0, 0.0, 1.0)),
    ("ShowViewPosFP.glsl", "depth", (1.0, 0.0, 1.0)),
])
def test_debug_views_mark_broken_pixels(runner, shader, broken, marker):
    gbuf = render(CORNELL_CAMERA, 64, 48, facing_plane())
    nd, z = gbuf.normal_depth.copy(), gbuf.view_depth().copy()
    data = nd if broken == "normal" else z
    data[10, 10] = np.nan
    data[20, 20] = np.inf
    units = _gbuffer_units(runner, shader, gbuf, nd, z)
    out = runner.run(shader, gbuf.size, units,
                     {**camera_uniforms(gbuf.camera, *gbuf.size),
                      **({"cDepthScale": 10.0} if "Depth" in shader else
                         ({"cPositionScale": 0.05} if "ViewPos" in shader else {}))})
    np.testing.assert_array_equal(out[10, 10, :3], marker)
    np.testing.assert_array_equal(out[20, 20, :3], marker)
    assert np.all(np.isfinite(out))
