"""OGRE's own compositors, from OGRE's scripts and GLSL unchanged, on the scene
of ../shared/ogre-renders (OGRE's cornell.mesh loaded directly, Compat/White,
time frozen at 0), compared with OGRE 1.12.10's own renders.

Each compositor that renders here is held to 30 dB PSNR where it reaches it;
the ones that do not yet are held to the figure they reach (a floor a little
under it, so it cannot regress) with the reason in ``BLOCKED``. Those that do
not render at all are asserted to fail with the error that blocks them, so
the day one starts working the test says so.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from compositor.errors import CompositorError
from ogre_scene import RENDERS, SIZE, ogre_resources, ogre_scene, psnr, reference

#: The bar of issue 12.
MATCH_DB = 30.0

#: compositor -> (PSNR floor in dB, why it is below 30 dB). Measured figures
#: are in README's table; the floor sits about 1 dB under each.
BELOW = {
    "Dither": (2.7, "3.7 dB: DitherTex is random noise (RangeRandom, C's rand() in OGRE's "
                    "process); its distribution matches (test_dither_matches_in_distribution), "
                    "its texels cannot"),
}

#: Compositors whose scripts use what OGRE's Compositor sample does in C++
#: (compositor logic, textures made by code): built in here, they render as
#: any other; without them they would fail unless the caller asks to go on.
FROM_THE_SAMPLE = {"HDR": "logic", "Gaussian Blur": "logic", "Halftone": "texture",
                   "Dither": "texture"}

#: Compositors with no full-screen quad (nothing in them runs OGRE's quad
#: programs, so nothing decides the v convention): OGRE's Compute, whose one
#: pass is a compute dispatch, and SSAO/GBuffer, a scene pass into an MRT.
NO_QUAD = {"Compute", "SSAO/GBuffer"}

#: compositor -> (error text that blocks it, which item of issue 12 lifts it).
FAILS = {
    "DeferredShading/GBuffer": ("unknown compositor 'DeferredShading/GBuffer'",
                                "its scripts are not in ../shared/ogre-scripts"),
    # The G-buffer (OGRE's RTSS, compositor.ffp) builds; what stops the chain
    # is that OGRE's SSAO sample GLSL (CrytekFP.glsl, CrossBilateralFilter*FP.glsl)
    # is in neither ../shared/ogre-media nor Debian's OGRE.
    "SSAO/GBuffer,SSAO/Crytek,SSAO/Post/CrossBilateralFilter": (
        "program source 'CrytekFP.glsl' not found", "OGRE's SSAO sample shaders are missing"),
}


def _entries() -> list[dict]:
    index = RENDERS / "index.json"
    if not index.is_file():
        return []
    return json.loads(index.read_text())


ENTRIES = _entries()


def _id(e: dict) -> str:
    return e["compositor"] or "none"


@pytest.fixture(scope="module")
def ogre_res(glctx):
    res = ogre_resources(glctx, with_scene_scripts=True)
    yield res
    res.release()


def render(res, compositor: str | None, allow_ignored: bool = False):
    chain = [] if compositor is None else compositor.split(",")
    with res.compile(chain, SIZE, allow_ignored=allow_ignored) as g:
        return g.render(ogre_scene("Compat/White"), time=0.0).image, g.executor.ogre_v


@pytest.mark.skipif(not ENTRIES, reason=f"OGRE's renders are not at {RENDERS}")
def test_every_reference_is_covered():
    known = {_id(e) for e in ENTRIES}
    assert set(BELOW) | set(FAILS) <= known
    assert len(ENTRIES) == 24


@pytest.mark.parametrize("entry", ENTRIES, ids=[_id(e) for e in ENTRIES])
def test_compositor_looks_as_ogre_draws_it(ogre_res, entry):
    name = entry["compositor"]
    if name in FAILS:
        text, why = FAILS[name]
        with pytest.raises(CompositorError, match=text):
            render(ogre_res, name)
        return
    image, ogre_v = render(ogre_res, name)
    got = psnr(image, reference(entry["file"]))
    if name is not None and name not in NO_QUAD:
        # OGRE's quad programs run in OGRE's v convention
        assert ogre_v
    floor, why = BELOW.get(name, (MATCH_DB, ""))
    assert got > floor, f"{_id(entry)}: {got:.2f} dB (floor {floor} dB) {why}"
    if name in BELOW:
        # still below the bar: the day it passes, move it out of BELOW
        assert got < MATCH_DB, f"{_id(entry)} now reaches {got:.2f} dB: take it out of BELOW"


def _entry(name: str) -> dict:
    return next(e for e in ENTRIES if e["compositor"] == name)


@pytest.mark.skipif(not ENTRIES, reason=f"OGRE's renders are not at {RENDERS}")
@pytest.mark.parametrize("name", sorted(FROM_THE_SAMPLE))
def test_without_the_samples_code_it_fails_unless_allowed(ogre_res, name, monkeypatch):
    """Without the built-in logic or texture, each of these fails (the
    picture would be wrong), and asked to go on renders far from OGRE's."""
    from compositor import logic, textures
    if FROM_THE_SAMPLE[name] == "logic":
        want = "unknown compositor_logic"
        kept = {n: logic.get(n) for n in ("HDR", "GaussianBlur")}
        for n in kept:
            logic.unregister(n)
        undo = lambda: [logic.register(n, lg) for n, lg in kept.items()]  # noqa: E731
    else:
        want = "has no texture"
        monkeypatch.setattr(textures.registry, "_ASSIGNED", {})
        undo = lambda: None  # noqa: E731
    try:
        with pytest.raises(CompositorError, match=f"{want}.*the output would be wrong"):
            render(ogre_res, name)
        image, _ = render(ogre_res, name, allow_ignored=True)
    finally:
        undo()
    assert psnr(image, reference(_entry(name)["file"])) < 20.0


@pytest.mark.skipif(not ENTRIES, reason=f"OGRE's renders are not at {RENDERS}")
def test_dither_matches_in_distribution(ogre_res):
    """DitherTex is uniform noise in 64..191: per grey level of the scene, the
    share of white pixels is OGRE's (the texels themselves are its process's
    rand() and cannot be matched)."""
    image, _ = render(ogre_res, "Dither")
    ours = image[..., 0] > 0.5
    theirs = reference(_entry("Dither")["file"])[..., 0] > 0.5
    scene = np.round(reference(_entry(None)["file"])[..., 0] * 255).astype(int)
    levels = 0
    for level in np.unique(scene):
        mask = scene == level
        n = int(mask.sum())
        if n < 20000:
            continue
        levels += 1
        # the expected share from the shader (white when lum + 2n - 1 <= 0.5)
        expected = (np.floor(255 * (1.5 - level / 255) / 2) - 63) / 128
        sigma = np.sqrt(expected * (1 - expected) / n)
        assert abs(ours[mask].mean() - expected) < 4 * sigma + 1e-3, level
        assert abs(ours[mask].mean() - theirs[mask].mean()) < 8 * sigma + 2e-3, level
    assert levels >= 5


@pytest.mark.skipif(not ENTRIES, reason=f"OGRE's renders are not at {RENDERS}")
def test_ascii_texel_ties_fall_as_in_ogre(ogre_res):
    """ASCII's mod(uv, tile) lands on texel boundaries of its character volume
    in rows 1, 4, 7 and 10 of every 12-pixel tile (and in every column): only
    uv0 interpolated exactly as OGRE's window gives it rounds them all alike."""
    image, _ = render(ogre_res, "ASCII")
    if not ogre_res.context.raw.has_flip_y:
        pytest.skip("this GL has no GL_MESA_framebuffer_flip_y")
    ours = np.round(np.clip(image[..., :3], 0, 1) * 255)
    theirs = np.round(reference(_entry("ASCII")["file"]) * 255)
    assert np.array_equal(ours, theirs)


@pytest.mark.skipif(not ENTRIES, reason=f"OGRE's renders are not at {RENDERS}")
def test_ogre_compute_compositor_builds_and_says_why_its_dispatch_is_culled(ogre_res):
    """OGRE's Compute compositor, from OGRE's scripts unchanged: its material
    binds no image (OGRE's Compute sample adds the texture unit in C++), so
    the dispatch stores into nothing, the graph culls it and says so, and
    the output is the plain scene, as in OGRE's render (Compute.png equals
    none.png). OGRE's compute program itself runs in
    tests/gl/test_gl_compute.py, with an image bound."""
    with ogre_res.compile(["Compute"], SIZE) as g:
        (compute,) = [p for p in g.plan.passes if p.type == "compute"]
        assert compute.culled and "stores into no image" in compute.reason
        assert any("binds no image" in str(w) for w in g.plan.warnings)
        image = g.render(ogre_scene("Compat/White"), time=0.0).image
    plain = next(e for e in ENTRIES if e["compositor"] is None)
    assert psnr(image, reference(plain["file"])) > MATCH_DB


GBUFFER_VIEWS = Path(__file__).resolve().parents[1] / "data" / "ogre-gbuffer"


@pytest.fixture(scope="module")
def gbuffer_res(glctx):
    from compositor.api import Resources
    from compositor.resource_groups import ResourceConfig
    from ogre_scene import MEDIA, SCENE_SCRIPTS
    cfg = ResourceConfig.parse(MEDIA / "resources.cfg")
    cfg.groups["General"].add_location("FileSystem", SCENE_SCRIPTS)
    cfg.groups["General"].add_location("FileSystem", GBUFFER_VIEWS)
    res = Resources(cfg, context=glctx)
    yield res
    res.release()


@pytest.mark.skipif(not ENTRIES, reason=f"OGRE's renders are not at {RENDERS}")
@pytest.mark.parametrize("gbuffer, view, floor", [
    ("SSAO/GBuffer", "Normals", None), ("SSAO/GBuffer", "Depth", None),
    ("SSAO/GBuffer", "ViewPos", None),
    # the depth layout's window depth, its last decimals magnified: 1 pixel by 1/255
    ("GBufferCheck/DepthNormal", "ClipDepth", 95.0),
    ("GBufferCheck/DepthNormal", "Normal", None),
    ("GBufferCheck/Colour", "DiffuseSpecular", None)])
def test_ogres_gbuffer_layouts_are_what_ogres_rtss_writes(gbuffer_res, gbuffer, view, floor):
    """OGRE's SSAO/GBuffer (rtshader_system lighting_stage gbuffer
    normal_viewdepth viewpos) and G-buffers of OGRE 1.12's other layouts
    (depth normal, diffuse_specular), compositor.ffp here, against OGRE 1.12's
    own RTSS, one layout at a time (tests/data/ogre-gbuffer): every pixel
    (where ``floor`` is None) or above ``floor`` dB."""
    from PIL import Image
    with gbuffer_res.compile([gbuffer, f"GBufferCheck/{view}"], (320, 240)) as g:
        image = g.render(ogre_scene("Compat/White"), time=0.0).image
    expected = np.asarray(Image.open(GBUFFER_VIEWS / f"cornell_{view}.png").convert("RGB"),
                          np.float64) / 255.0
    got = psnr(image, expected)
    assert got == float("inf") if floor is None else got > floor, f"{got:.2f} dB"


@pytest.mark.skipif(not ENTRIES, reason=f"OGRE's renders are not at {RENDERS}")
@pytest.mark.parametrize("chain", [
    "SSAO/GBuffer,SSAO/ShowNormals,SSAO/Post/NoFilter",
    "SSAO/GBuffer,SSAO/ShowNormals,SSAO/Post/NoFilter,SSAO/Post/Modulate"])
def test_ogres_fixed_function_ssao_post_materials(gbuffer_res, chain):
    """OGRE's own SSAO chain pieces that are fixed-function (SSAO/Post/NoFilter,
    SSAO/Post/Modulate: no programs, OGRE's RTSS draws them) after OGRE's
    G-buffer and SSAO/ShowNormals (its GLSL, which ../shared lacks, stood in
    for by tests/data/ogre-gbuffer/ShowNormalsFP.glsl), against OGRE 1.12's
    renders of the same chains: every pixel."""
    from PIL import Image
    with gbuffer_res.compile(chain.split(","), (320, 240)) as g:
        image = g.render(ogre_scene("Compat/White"), time=0.0).image
        assert g.warnings == []
    name = "cornell_" + "_".join(c.rsplit("/", 1)[-1] for c in chain.split(",")[1:]) + ".png"
    expected = np.asarray(Image.open(GBUFFER_VIEWS / name).convert("RGB"), np.float64) / 255.0
    assert psnr(image, expected) == float("inf")
