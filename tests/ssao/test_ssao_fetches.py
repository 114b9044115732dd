"""The fetch declarations (compositor.ssao.fetches) and the fetch-floor
shader they specialise (shaders/Bench/FetchFloorFP.glsl)."""
from __future__ import annotations

import numpy as np
import pytest

from compositor.api import Resources
from compositor.errors import UsageError
from compositor.ssao.fetches import (FORMATS, View, chain_fetches, filter_fetches,
                                     technique_fetches)
from compositor.ssao.floor import FloorBench, floor_defines, floor_source
from ssao_run import FILTERS, TECHNIQUES


CATALOG = Resources.from_cfg().catalog


def _by_material(passes):
    return {p.material: p for p in passes}


def _main(technique, params=None, view=None):
    """The technique's own pass (after its background mask)."""
    return _by_material(technique_fetches(technique, CATALOG, params, view))[f"SSAO/{technique}"]


def test_default_counts_are_the_shaders():
    t = {n: technique_fetches(n, CATALOG) for n in TECHNIQUES}
    hmc = _main("HemisphereMC")
    assert (hmc.count("normal"), hmc.count("depth"), hmc.count("kernel")) == (1, 33, 0)
    cry = _main("Crytek")
    assert (cry.count("depth"), cry.count("rotation")) == (33, 1)
    assert _main("HorizonBased").count("depth") == 1 + 4 * 7
    assert _main("Volumetric").count("depth") == 33
    assert _main("CreaseShading").count("depth") == 1 + 24
    # every technique but UnsharpMask first draws the background mask (one
    # depth fetch) and then runs on geometry only
    for name in TECHNIQUES:
        first = t[name][0]
        if name == "UnsharpMask":
            assert not any(p.masked for p in t[name])
        else:
            assert first.material == "SSAO/BackgroundMask" and first.total == 1
            assert _main(name).masked and first.compositor == f"SSAO/{name}"
    um = _by_material(t["UnsharpMask"])
    assert list(um) == ["SSAO/UnsharpMask/GaussianBlurX", "SSAO/UnsharpMask"]
    assert um["SSAO/UnsharpMask/GaussianBlurX"].count("depth") == 19
    assert um["SSAO/UnsharpMask/GaussianBlurX"].target_format == "PF_FLOAT32_R"
    # the vertical blur and the darkening in one pass
    assert (um["SSAO/UnsharpMask"].count("blur"), um["SSAO/UnsharpMask"].count("depth")) == \
        (19, 1)
    f = {n: filter_fetches(n, CATALOG) for n in FILTERS}
    assert f["NoFilter"][0].total == 1 and f["BoxFilter"][0].total == 25
    assert f["SmartBoxFilter"][0].count("depth") == 26
    cbf = _by_material(f["CrossBilateralFilter"])
    x, y = (cbf[f"SSAO/HorizonBased/CrossBilateralFilter/{a}"] for a in "XY")
    assert [x.count("occlusion"), y.count("occlusion")] == [14, 14]
    assert x.masked and not y.masked and "SSAO/BackgroundMask" in cbf
    # the 7-tap kernel (a filter variant, declared here too)
    cbf7 = _by_material(filter_fetches("CrossBilateralFilter7", CATALOG))
    x7, y7 = (cbf7[f"SSAO/Post/CrossBilateralFilter7/{a}"] for a in "XY")
    assert [x7.count("occlusion"), y7.count("depth")] == [8, 8] and x7.masked


def test_formats_are_the_scripts(res):
    """The floors read and write the formats the scripts declare: the
    G-buffer's normal and depth surfaces, the occlusion texture, the
    bilateral's intermediate and UnsharpMask's horizontal blur, and the
    targets of the passes that write them."""
    comps = res.libraries["General"].compositors
    mrt = next(t for t in comps["SSAO/GBuffer"].techniques[0].textures if t.name == "mrt")
    assert (mrt.formats[0], mrt.formats[2]) == (FORMATS["normal"], FORMATS["depth"])
    formats = {(c, t.name): t.formats[0] for c in ("SSAO/GBuffer", "SSAO/UnsharpMask",
                                                   "SSAO/Post/CrossBilateralFilter")
               for t in comps[c].techniques[0].textures}
    assert formats[("SSAO/GBuffer", "occlusion")] == FORMATS["occlusion"]
    assert formats[("SSAO/Post/CrossBilateralFilter", "accessibility")] == FORMATS["occlusion"]
    assert formats[("SSAO/UnsharpMask", "blurX")] == FORMATS["blur"]
    assert set(formats) == {("SSAO/GBuffer", "mrt"), ("SSAO/GBuffer", "occlusion"),
                            ("SSAO/GBuffer", "scene"), ("SSAO/UnsharpMask", "blurX"),
                            ("SSAO/Post/CrossBilateralFilter", "accessibility")}
    for name in TECHNIQUES:
        for pf in technique_fetches(name, CATALOG):
            assert pf.target_format == FORMATS["occlusion"], (name, pf.material)


def test_counts_follow_the_parameters():
    hmc = _main("HemisphereMC", {"cSampleCount": 64})
    # other counts read the kernel texture, 64 directions
    assert hmc.count("depth") == 65 and hmc.count("kernel") == 64
    # 0 = unset = the default, and counts are clamped as the shaders clamp them
    assert _main("Crytek", {"cSampleCount": 0}).count("depth") == 33
    assert _main("Crytek", {"cSampleCount": 1e6}).count("depth") == 257
    hb = _main("HorizonBased", {"cNumDirections": 8, "cNumSteps": 3})
    assert hb.count("depth") == 1 + 24
    assert _main("CreaseShading", {"CREASE_RINGS": 3}).count("depth") == 49


def test_footprints_follow_the_radius():
    view = View(600, 45.0, 20.0)
    r1 = _main("HemisphereMC", {"cSampleLengthWorldSpace": 1.0}, view)
    r2 = _main("HemisphereMC", {"cSampleLengthWorldSpace": 2.0}, view)
    disk1 = next(f for f in r1.fetches if f.pattern == "disk")
    disk2 = next(f for f in r2.fetches if f.pattern == "disk")
    assert disk2.spread_px == pytest.approx(2 * disk1.spread_px)
    # 2 units at depth 20 with a 45 degree field of view, 600 pixels high
    assert disk2.spread_px == pytest.approx(2.0 / (20.0 * 2 * np.tan(np.radians(22.5)) / 600))
    screen = _main("HemisphereMC", {"cSampleInScreenspace": 1.0}, view)
    assert next(f for f in screen.fetches if f.pattern == "disk").spread_px == \
        pytest.approx(0.06 * 600)
    assert disk2.interleaved


def test_unknown_names_are_usage_errors():
    with pytest.raises(UsageError, match="MyTechnique"):
        technique_fetches("MyTechnique", CATALOG)
    with pytest.raises(UsageError, match="MyFilter"):
        filter_fetches("MyFilter", CATALOG)


def test_floor_defines():
    pf = _main("HemisphereMC")
    d = floor_defines(pf)
    streams = [k for k in d if k.endswith("_COUNT")]
    assert len(streams) == len([f for f in pf.fetches if f.count])
    assert sum(int(d[k]) for k in streams) == pf.total
    # a stream sums every channel its texture has: one, the normal's two, four
    for k, f in enumerate(x for x in pf.fetches if x.count):
        expected = {"_R": "1", "GR": "2"}.get(FORMATS[f.role][-2:], "4")
        assert d[f"FLOOR{k}_CHANNELS"] == expected
    text = floor_source(d)
    assert text.splitlines()[0] == "#version 330 core"
    assert "#define FLOOR0_COUNT" in text


@pytest.mark.parametrize("technique", TECHNIQUES)
def test_every_declared_pass_has_a_working_floor(glctx, technique):
    """Each declared pass's floor compiles, reads every stream's texture and
    runs; its result is the sum of what it fetched, so constant images give
    a known value."""
    w, h = 32, 24
    images = {"normal": np.full((h, w, 4), 0.25, np.float32),
              "depth": np.full((h, w), 2.0, np.float32),
              "occlusion": np.full((h, w), 0.5, np.float32)}
    # what one fetch sums: every channel the texture has (the normal's two)
    per_fetch = {"normal": 0.5, "depth": 2.0, "occlusion": 0.5, "blur": 2.0}
    passes = list(chain_fetches(technique, "CrossBilateralFilter", CATALOG).values())
    checked = 0
    with FloorBench(glctx, (w, h), images) as bench:
        for pf in passes:
            fp = bench.floor(pf, pf.target_format or "PF_FLOAT32_RGBA")
            assert fp.time_ms() >= 0.0
            fp.run()
            raw = np.frombuffer(fp.target.read(), dtype=np.float32 if
                                fp.target.dtype == "f4" else np.uint8)
            assert raw.size > 0 and np.all(np.isfinite(raw.astype(np.float64)))
            if pf.target_format == "PF_FLOAT32_R" and all(f.role in per_fetch
                                                          for f in pf.fetches):
                # the target has the pass's own format
                assert fp.target.components == 1 and fp.target.dtype == "f4"
                # interior pixels: every fetch on screen reads the constant
                value = raw.reshape(h, w)[h // 2, w // 2]
                expected = sum(f.count * per_fetch[f.role] for f in pf.fetches)
                assert value <= expected + 1e-3
                assert value > 0.0
                if all(f.pattern in ("point", "line_x", "line_y", "box") for f in pf.fetches):
                    # footprints within 9 pixels of the centre: all on screen
                    assert value == pytest.approx(expected, rel=1e-5), pf.material
                checked += 1
        bench.ctx_home()
    assert checked >= 1


def _shader_text(name: str) -> str:
    from compositor.resource_groups import data_root
    return (data_root() / "shaders" / "SSAO" / name).read_text()


def test_edge_filter_declares_the_gathers_its_shader_reads():
    """EdgeAwareFilterFP.glsl reads its 5x5 window as 2x2 quads, one gather
    each of depth, the normal's two channels and the occlusion: the
    declaration says so (36 reads), not the 75 fetches of the same texels."""
    text = _shader_text("EdgeAwareFilterFP.glsl")
    # the window's quads besides the centre's, which GBUFFER_QUAD(0, 0) reads once
    quads = text.count("{ GATHER(") + text.count("GBUFFER_QUAD(0.0, 0.0, zc4, nc4)")
    assert quads == 9
    # a quad: one depth gather and two of the normal (SSAOSurface*.glsl), one of occlusion
    surface = _shader_text("SSAOSurface.glsl")
    body = surface[surface.index("mat4x3 gbufferNormalsGather"):]
    assert body[:body.index("}")].count("textureGather(") == 2
    assert "textureGather(sOcclusion, CORNER(x0, y0))" in text
    (pf,) = filter_fetches("EdgeAwareFilter", CATALOG)
    assert all(f.gather is not None and f.pattern == "quads" for f in pf.fetches)
    assert (pf.count("depth"), pf.count("normal"), pf.count("occlusion")) == \
        (quads, 2 * quads, quads)
    assert pf.total == 36 and pf.texels == 144
    # the normal edge's tolerance changes arithmetic, not what is read
    (off,) = filter_fetches("EdgeAwareFilter", CATALOG, {"cNormalTolerance": 0.0})
    assert off.fetches == pf.fetches


def test_edge_filter_any_size_fetches_the_gbuffer():
    from compositor.ssao.fetches import edge_filter_reads
    reads = edge_filter_reads(any_size=True)
    by = {(f.role, f.gather is not None): f.count for f in reads}
    # the window's 25 texels fetched from each G-buffer surface, the occlusion gathered
    assert by == {("depth", False): 25, ("normal", False): 25, ("occlusion", True): 9}
    assert "SSAO_EDGE_FILTER_FETCH" in _shader_text("EdgeAwareFilterFP.glsl")


def test_a_gather_must_read_the_quads():
    from compositor.ssao.fetches import Fetch
    with pytest.raises(ValueError):
        Fetch("depth", 9, "box", 2.0, gather=0)
    with pytest.raises(ValueError):
        Fetch("depth", 9, "quads", 2.0)
    with pytest.raises(ValueError):
        Fetch("depth", 9, "quads", 2.0, gather=4)


def test_edge_filter_floor_gathers_four_texels_a_read(glctx):
    """The floor makes the declared gathers: on constant images an interior
    pixel sums four texels of the gathered channel per gather."""
    w, h = 32, 24
    normal = np.zeros((h, w, 4), np.float32)
    normal[..., 0], normal[..., 1], normal[..., 2:] = 0.25, 0.125, 7.0
    images = {"normal": normal, "depth": np.full((h, w), 2.0, np.float32),
              "occlusion": np.full((h, w), 0.5, np.float32)}
    (pf,) = filter_fetches("EdgeAwareFilter", CATALOG)
    d = floor_defines(pf)
    assert d["FLOOR_GATHERS"] == "1"
    assert sorted(v for k, v in d.items() if k.endswith("_GATHER")) == ["0", "0", "0", "1"]
    with FloorBench(glctx, (w, h), images) as bench:
        fp = bench.floor(pf, "PF_FLOAT32_R")
        fp.run()
        raw = np.frombuffer(fp.target.read(), dtype=np.float32).reshape(h, w)
        bench.ctx_home()
    # 9 gathers each: depth 2, normal x 0.25 and y 0.125 (not its z, w), occlusion 0.5
    expected = 9 * 4 * (2.0 + 0.25 + 0.125 + 0.5)
    assert raw[h // 2, w // 2] == pytest.approx(expected, rel=1e-6)


def test_floor_images_have_their_roles_formats(glctx):
    """A floor reads each image in the format the sample's pass reads (an
    RGBA32F normal where the G-buffer has RG16F fetched at another cost):
    a four-channel normal image is stored as its two channels, half floats."""
    w, h = 8, 6
    images = {"normal": np.full((h, w, 4), 0.25, np.float32),
              "depth": np.full((h, w), 2.0, np.float32)}
    with FloorBench(glctx, (w, h), images) as bench:
        normal = bench._images["normal"].texture
        depth = bench._images["depth"].texture
        assert (normal.components, normal.dtype) == (2, "f2")
        assert (depth.components, depth.dtype) == (1, "f4")
        assert np.allclose(np.frombuffer(normal.read(), np.float16), 0.25)
        bench.ctx_home()
