"""OGRE's own compositor scripts (../shared/ogre-scripts) compiled into render
graphs. Their GLSL files are not in the corpus, so file checks are off: this
tests the graph's reading of real OGRE compositors, not their shaders."""
from __future__ import annotations

from pathlib import Path

import pytest

from compositor.errors import GraphError
from compositor.frontend import Catalog, build_graph
from compositor.frontend.build import BuildOptions
from compositor.frontend.payloads import SCENE_COMPOSITOR
from compositor.resource_groups import ResourceConfig

from shared_paths import SHARED  # noqa: E402  (../shared beside the checkout)

CORPUS = SHARED / "ogre-scripts"

pytestmark = pytest.mark.skipif(not CORPUS.is_dir(),
                                reason=f"OGRE script corpus not found at {CORPUS}")

BUILDS = ["ASCII", "B&W", "Bloom", "Dither", "Embossed", "Gaussian Blur", "Glass", "HDR",
          "Halftone", "Invert", "Laplace", "Night Vision", "Old Movie", "Old TV", "Posterize",
          "Radial Blur", "Sharpen Edges", "TestMRT", "Tiling"]
#: These name compositor logic, which a bare build_graph is not told of
#: (BuildOptions.logics; the API passes compositor.logic's names): they build
#: only when asked to go on. Dither and Halftone's empty texture units get
#: OGRE's sample's generated textures (compositor.textures).
IGNORED = {"Gaussian Blur", "HDR"}


@pytest.fixture(scope="module")
def catalog() -> Catalog:
    from compositor.library.load import load_config
    cfg = ResourceConfig.from_paths([CORPUS])
    cat = Catalog(load_config(cfg), cfg.groups)
    cat.check_files = False
    return cat


@pytest.mark.parametrize("name", BUILDS)
def test_ogre_compositors_build(catalog, name):
    if name in IGNORED:
        with pytest.raises(GraphError, match="allow_ignored=True"):
            build_graph(catalog, [name], (800, 600))
    g = build_graph(catalog, [name], (800, 600), BuildOptions(allow_ignored=name in IGNORED))
    assert g.live_passes and g.live_passes[-1].target == "<output>"
    assert g.allocated_bytes() <= g.declared_bytes()


@pytest.mark.parametrize("name", sorted(IGNORED))
def test_a_registered_logic_builds(catalog, name):
    logic = {"HDR": "HDR", "Gaussian Blur": "GaussianBlur"}[name]
    g = build_graph(catalog, [name], (800, 600), BuildOptions(logics=frozenset({logic})))
    assert not any("compositor_logic" in str(w) for w in g.warnings)


def test_input_previous_of_ogre_bloom_inlines_the_scene(catalog):
    g = build_graph(catalog, ["Bloom"], (800, 600))
    first = g.live_passes[:2]
    assert [p.type for p in first] == ["clear", "render_scene"]
    assert all(p.compositor == SCENE_COMPOSITOR and p.target == "Bloom:rt_output" for p in first)
    # rt0 is written twice (bright pass, then the second blur): distinct segments.
    rt0 = next(s for s in g.surfaces if s.name == "Bloom:rt0")
    assert len(rt0.segments) == 2


def test_chained_ogre_effects_cull_nothing_needed(catalog):
    g = build_graph(catalog, ["Bloom", "B&W", "Glass"], (640, 480))
    assert not g.culled_passes
    # Glass's rt0 takes B&W's output passes, which take Bloom's.
    names = [p.name for p in g.live_passes]
    assert "B&W:output#0:render_quad->Glass:rt0" in names
    assert "Bloom:output#0:render_quad->B&W:rt0" in names


def test_hdr_logic_is_reported_and_luminance_chain_built(catalog):
    g = build_graph(catalog, ["HDR"], (800, 600), BuildOptions(allow_ignored=True))
    assert any("compositor_logic 'HDR'" in str(w) for w in g.warnings)
    sizes = {s.name: (s.desc.width, s.desc.height) for s in g.surfaces}
    assert sizes["HDR:rt_lum0"] == (1, 1) and sizes["HDR:rt_lum4"] == (128, 128)


def test_mrt_scheme_of_ogre_testmrt(catalog):
    g = build_graph(catalog, ["TestMRT"], (800, 600))
    scene = next(p for p in g.live_passes if p.type == "render_scene")
    assert scene.payload.scheme == "MRT" and scene.mrt_mask == 0b1111


def test_ogre_compute_builds_and_culls_its_imageless_dispatch(catalog):
    g = build_graph(catalog, ["Compute"], (800, 600))
    (compute,) = [p for p in g.passes if p.type == "compute"]
    assert compute.culled and compute.payload.thread_groups == (16, 16, 1)
    assert compute.payload.passes[0].programs["compute"].source == "ComputeCS.glsl"
    (w,) = [w for w in g.warnings if "binds no image" in w.message]
    assert w.loc.file.endswith("Examples.compositor") and w.loc.line > 0


@pytest.mark.parametrize("name, where, what", [
    ("SSAO/Crytek", "SSAO.compositor", "not in the chain"),
])
def test_what_is_not_supported_is_named_at_its_line(catalog, name, where, what):
    with pytest.raises(GraphError) as info:
        build_graph(catalog, [name], (800, 600))
    assert info.value.loc.file.endswith(where) and info.value.loc.line > 0
    assert what in info.value.message


def test_ogre_ssao_gbuffer_gets_the_rtss_programs(catalog):
    # OGRE's SSAO G-buffer material is a pass without programs and an RTSS
    # block of scheme GBuffer: its programs are generated (compositor.ffp)
    g = build_graph(catalog, "SSAO/GBuffer,SSAO/Crytek,SSAO/Post/NoFilter", (800, 600))
    scene = next(p for p in g.live_passes if p.type == "render_scene"
                 and p.payload.scheme == "GBuffer")
    assert scene.payload.scheme_fallback == "SSAO/GBuffer"
    from compositor.frontend.materials import resolve_material
    (rp,) = resolve_material(catalog, "SSAO/GBuffer", "GBuffer", None)
    fp = rp.programs["fragment"]
    assert fp.source == "FFP_fp.glsl" and fp.defn.defines["FFP_GBUFFER"] == "2"
    # NoFilter is fixed-function too: a generated quad program reading unit 0
    nofilter = next(p for p in g.live_passes if p.type == "render_quad"
                    and p.payload.material == "SSAO/Post/NoFilter")
    assert nofilter.payload.passes[0].programs["vertex"].source == "FFP_vp.glsl"
