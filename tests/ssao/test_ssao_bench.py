"""``compositor bench`` and the benchmark behind it: structure and sanity at a
small size with few frames (speed is measured by running it, not asserted)."""
from __future__ import annotations

import json

import pytest

from compositor.cli import main
from compositor.gl.context import shared_context
from compositor.ssao.bench import ogre_target, run_bench
from compositor.ssao.chains import grid


@pytest.fixture(scope="module")
def report(res, cornell):
    cells = grid(res.catalog, "HemisphereMC,UnsharpMask", "NoFilter,CrossBilateralFilter")
    return run_bench(res, cornell, cells, (64, 48), frames=2)


def test_one_record_per_cell(report):
    assert [(r.technique, r.filter) for r in report.records] == [
        ("HemisphereMC", "NoFilter"), ("HemisphereMC", "CrossBilateralFilter"),
        ("UnsharpMask", "NoFilter"), ("UnsharpMask", "CrossBilateralFilter")]
    # fenced wall clock on a software rasteriser (its timer queries lie), GL
    # queries on a GPU; the report names the renderer that ran it
    glctx = shared_context()
    assert report.timing == ("fenced" if glctx.is_software else "query")
    assert report.renderer == glctx.renderer
    assert report.baseline_frame_ms > 0
    assert report.view_depth > 0


def test_record_figures_are_consistent(report):
    for r in report.records:
        assert r.frame_ms > 0 and r.chain_ms > 0
        assert r.chain_ms == pytest.approx(sum(r.passes.values()))
        assert all(v >= 0 for v in r.passes.values())
        # every pass of the technique and the filter has a floor and its fetch count
        quad = [n for n in r.passes if "render_quad" in n]
        assert set(r.floors) == set(quad) == set(r.fetches)
        assert r.fetch_floor_ms > 0 and r.ratio == pytest.approx(r.technique_ms /
                                                                 r.fetch_floor_ms)
        assert r.filter_ratio == pytest.approx(r.filter_ms / r.filter_floor_ms)
        assert r.technique_ms + r.filter_ms <= r.chain_ms + 1e-9
    hmc = [r for r in report.records if r.technique == "HemisphereMC"][0]
    # the background mask and the technique's pass, then the filter's
    assert sorted(v for k, v in hmc.fetches.items() if "HemisphereMC" in k) == [1, 34]
    um = [r for r in report.records if r.technique == "UnsharpMask"][0]
    # two passes of the technique (blur X; blur Y with the darkening), one of
    # NoFilter
    assert len(um.floors) == 3
    assert sorted(um.fetches.values()) == [1, 19, 20]


def test_json_record_has_the_issue_fields(report):
    d = report.as_json()
    assert d["timing"] == report.timing and d["renderer"] == shared_context().renderer
    assert d["baseline"]["frame_ms"] > 0
    for rec in d["records"]:
        for key in ("technique", "filter", "chain_ms", "frame_ms", "passes", "fetch_floor_ms",
                    "ratio"):
            assert key in rec
        assert isinstance(rec["passes"], dict)
    json.dumps(d)


def test_ogre_targets():
    assert ogre_target("cornell", (800, 600), "HemisphereMC", "NoFilter") == \
        (43.5, pytest.approx(26.1))
    ogre, target = ogre_target("cornell", (800, 600), "Crytek", "CrossBilateralFilter", 20.0)
    assert target == pytest.approx(20.0 + 0.6 * 25.0)
    assert ogre_target("nave", (800, 600), "HemisphereMC", "NoFilter") == (None, None)
    assert ogre_target("cornell", (200, 150), "HemisphereMC", "NoFilter") == (None, None)


def test_cli_json(capsys):
    rc = main(["bench", "--sample", "cornell", "--size", "48x32", "--frames", "1",
               "--techniques", "Crytek", "--filters", "BoxFilter", "--set",
               "cSampleCount=16", "--json"])
    out = capsys.readouterr().out
    assert rc == 0
    d = json.loads(out)
    (rec,) = d["records"]
    assert (rec["technique"], rec["filter"]) == ("Crytek", "BoxFilter")
    # --set reaches the fetch declarations: the background mask (1 depth
    # fetch), then 1 + 16 depth fetches, the normal and the rotation
    tech = [v for k, v in rec["fetches"].items() if k.startswith("SSAO/Crytek")]
    assert tech == [1, 19]


def test_cli_table(capsys):
    rc = main(["bench", "--sample", "cornell", "--size", "48x32", "--frames", "1",
               "--techniques", "Volumetric", "--filters", "NoFilter"])
    out = capsys.readouterr().out
    assert rc == 0
    assert "scene only" in out and "Volumetric" in out and "ratio" in out


@pytest.mark.parametrize("argv,message", [
    (["--techniques", "Nope"], "unknown technique Nope"),
    (["--filters", "Nope"], "unknown filter Nope"),
    (["--frames", "0"], "--frames must be at least 1"),
    (["--size", "0x3"], "--size must be positive"),
    (["--set", "cSampleCount"], "NAME=VALUE"),
])
def test_cli_usage_errors(capsys, argv, message):
    rc = main(["bench", "--size", "16x16", "--frames", "1"] + argv)
    err = capsys.readouterr().err
    assert rc == 2 and message in err


def test_cli_unknown_parameter_is_a_clear_error(capsys):
    rc = main(["bench", "--size", "16x16", "--frames", "1", "--techniques", "Crytek",
               "--filters", "NoFilter", "--set", "cNoSuchThing=1"])
    err = capsys.readouterr().err
    assert rc == 2 and "unknown parameter 'cNoSuchThing'" in err


def test_a_users_technique_is_benchmarked_without_a_floor(tmp_path, capsys):
    """A user's SSAO/<Name> compositor is a technique like the sample's; its
    fetches are not declared, so it gets no floor and no ratio."""
    (tmp_path / "My.compositor").write_text("""
compositor SSAO/Flat
{
    technique
    {
        texture_ref occlusion SSAO/GBuffer occlusion
        target occlusion
        {
            input none
            pass clear
            {
                buffers colour
                colour_value 0.5 0.5 0.5 1
            }
        }
    }
}
""")
    rc = main(["bench", "--location", str(tmp_path), "--size", "32x24", "--frames", "1",
               "--techniques", "Flat", "--filters", "NoFilter", "--json"])
    assert rc == 0
    (rec,) = json.loads(capsys.readouterr().out)["records"]
    assert rec["technique"] == "Flat" and rec["ratio"] is None and rec["fetch_floor_ms"] == 0
    assert rec["filter_ratio"] is not None and rec["frame_ms"] > 0
