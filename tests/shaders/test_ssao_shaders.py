"""Every GLSL file of the sample compiles on this GL, in every variant the
scripts and the executor can select, and documents itself; the debug views."""
from __future__ import annotations

import re

import numpy as np
import pytest

from ssao_harness import SHADER_DIR
from ssao_scenes import CORNELL_CAMERA, facing_plane, render, room

FRAGMENTS = sorted(p.name for p in SHADER_DIR.glob("*FP.glsl") if p.name != "GBufferFP.glsl")

#: Defines the shaders understand, with values to try.
VARIANTS = {
    "SSAO_DEPTH_EPSILON": ["2.0e-3"],
    "CREASE_RINGS": [1, 7],
    "SSAO_FILTER_DEPTH_DIFFERENCE": [1],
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
    "GaussianBlurYFP.glsl": "Luft",
    "CrossBilateralFilterFP.glsl": "Tomasi",
}


def _header(name: str) -> str:
    lines = (SHADER_DIR / name).read_text().splitlines()
    out = []
    for ln in lines[1:]:
        if not ln.startswith("//"):
            break
        out.append(ln)
    return "\n".join(out)


def test_every_shader_is_glsl_330_core():
    files = sorted(SHADER_DIR.glob("*.glsl"))
    assert len(files) >= 18
    for f in files:
        assert f.read_text().splitlines()[0] == "#version 330 core", f.name


@pytest.mark.parametrize("name", FRAGMENTS)
def test_fragment_shader_compiles(runner, name):
    runner.program(name)


@pytest.mark.parametrize("name", FRAGMENTS)
def test_fragment_shader_compiles_with_every_define(runner, name):
    src = (SHADER_DIR / name).read_text()
    used = [d for d in VARIANTS if re.search(rf"\b{d}\b", src)]
    for d in used:
        for value in VARIANTS[d]:
            runner.program(name, {d: value})


@pytest.mark.parametrize("mask", [None, 1, 2, 3])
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


def test_shared_helpers_are_identical():
    """GLSL 3.30 has no #include: the shared block is copied into each shader
    and must stay identical wherever it appears."""
    helpers = ["void setupCamera()", "bool validDepth(float w)", "vec3 viewRay(vec2 pixel)",
               "float sampleRadius(float z)",
               "vec3 facingNormal(vec3 n, vec3 toEye, vec3 face)",
               "void tangentFrame(vec3 n, out vec3 t, out vec3 b)",
               "float saneAO(float a)", "bool unitNormal(inout vec3 n)",
               "float photometric(ivec2 s, vec4 g, vec3 pc, vec3 nc, bool ncOk, float dc,",
               "float surfaceDistanceOnRay(vec4 g, vec3 u, vec3 e, vec3 fallbackNormal)"]
    seen = 0
    for sig in helpers:
        bodies = {}
        for f in SHADER_DIR.glob("*.glsl"):
            body = _function_text(f.read_text(), sig)
            if body is not None:
                bodies[f.name] = body
        assert bodies, sig
        seen += len(bodies)
        assert len(set(bodies.values())) == 1, f"{sig} differs between {sorted(bodies)}"
    assert seen > 30


# --------------------------------------------------------------------------
# Debug views
# --------------------------------------------------------------------------

def test_show_normals(runner):
    gbuf = render(CORNELL_CAMERA, 64, 48, room())
    out = runner.run("ShowNormalsFP.glsl", gbuf.size, {"sNormalDepth": gbuf.normal_depth})
    np.testing.assert_allclose(out[gbuf.hit][:, :3],
                               gbuf.normal_depth[gbuf.hit][:, :3] * 0.5 + 0.5, atol=1e-6)
    assert np.all(out[~gbuf.hit] == [0.0, 0.0, 0.0, 1.0])


def test_show_depth(runner):
    gbuf = render(CORNELL_CAMERA, 64, 48, room())
    out = runner.run("ShowDepthFP.glsl", gbuf.size, {"sNormalDepth": gbuf.normal_depth},
                     {"cDepthScale": 10.0})
    np.testing.assert_allclose(out[..., 0], np.clip(gbuf.normal_depth[..., 3] * 10.0, 0, 1),
                               atol=1e-6)
    assert np.all(out[~gbuf.hit][:, :3] == 0.0)


def test_show_view_pos(runner):
    gbuf = render(CORNELL_CAMERA, 64, 48, room())
    out = runner.run("ShowViewPosFP.glsl", gbuf.size, {"sViewPos": gbuf.position},
                     {"cPositionScale": 0.05})
    expected = np.clip(0.5 + 0.5 * gbuf.position[..., :3] * 0.05, 0, 1)
    np.testing.assert_allclose(out[gbuf.hit][:, :3], expected[gbuf.hit], atol=1e-6)
    assert np.all(out[~gbuf.hit][:, :3] == 0.0)


@pytest.mark.parametrize("shader,sampler,marker", [
    ("ShowDepthFP.glsl", "sNormalDepth", (1.0, 0.0, 0.0)),
    ("ShowNormalsFP.glsl", "sNormalDepth", (1.0, 0.0, 1.0)),
    ("ShowViewPosFP.glsl", "sViewPos", (1.0, 0.0, 1.0)),
])
def test_debug_views_mark_broken_pixels(runner, shader, sampler, marker):
    gbuf = render(CORNELL_CAMERA, 64, 48, facing_plane())
    data = (gbuf.normal_depth if sampler == "sNormalDepth" else gbuf.position).copy()
    data[10, 10] = np.nan
    data[20, 20] = np.inf
    out = runner.run(shader, gbuf.size, {sampler: data},
                     {"cDepthScale": 10.0} if "Depth" in shader else
                     ({"cPositionScale": 0.05} if "ViewPos" in shader else {}))
    np.testing.assert_array_equal(out[10, 10, :3], marker)
    np.testing.assert_array_equal(out[20, 20, :3], marker)
    assert np.all(np.isfinite(out))
