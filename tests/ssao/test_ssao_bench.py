"""``compositor bench`` and the benchmark behind it: structure and sanity at a
small size with few frames (speed is measured by running it, not asserted)."""
from __future__ import annotations

import json

import pytest

from compositor.cli import main
from compositor.gl.context import shared_context
from compositor.errors import UsageError
from compositor.bench.baseline import load_baseline
from compositor.ssao.bench import compare, run_bench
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


def test_no_figure_from_elsewhere_without_a_baseline(report):
    # A figure measured on another renderer or machine is never printed as
    # this run's (issue 14: an OGRE Cornell figure appeared for any scene).
    text = json.dumps(report.as_json()).lower()
    assert "ogre" not in text and "target_frame" not in text
    assert all(r.baseline_frame_ms is None for r in report.records)


def test_a_baseline_file_compares_by_technique_and_filter(report, tmp_path):
    peer = report.as_json()
    peer["label"] = "a peer's machine"
    peer["records"] = [dict(r, frame_ms=r["frame_ms"] * 2) for r in peer["records"]
                       if r["filter"] == "NoFilter"]
    path = tmp_path / "peer.json"
    path.write_text(json.dumps(peer))
    base = load_baseline(path)
    assert base.label == "a peer's machine" and base.size == (64, 48)
    compare(report, base)
    for r in report.records:
        if r.filter == "NoFilter":
            assert r.baseline_frame_ms == pytest.approx(2 * r.frame_ms, rel=1e-3)
            assert r.as_json()["vs_baseline"] == pytest.approx(0.5, abs=2e-3)
        else:
            assert r.baseline_frame_ms is None and "vs_baseline" not in r.as_json()
    assert report.as_json()["baseline"]["file"] == str(path)
    for r in report.records:          # the module-scoped report serves other tests
        r.baseline_frame_ms = None
    report.compared = None


@pytest.mark.parametrize("text, message", [
    ("{\n  \"records\": [,]\n}", ":2:15: error: not JSON"),
    ("[1, 2]", "expected a 'compositor bench --json' report"),
    ('{"records": [{"technique": "Crytek", "filter": "NoFilter"}]}', "record 0 needs"),
])
def test_a_bad_baseline_file_is_one_located_line(tmp_path, text, message):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(UsageError) as info:
        load_baseline(path)
    assert message in str(info.value) and str(path) in str(info.value)
    assert "\n" not in str(info.value)


def test_a_baseline_of_another_scene_or_size_is_refused(report, tmp_path):
    for change, message in (({"scene": "nave"}, "scene 'nave'"),
                            ({"size": [800, 600]}, "800x600")):
        path = tmp_path / "other.json"
        path.write_text(json.dumps(dict(report.as_json(), **change)))
        with pytest.raises(UsageError, match=message):
            compare(report, load_baseline(path))


def test_cli_baseline(tmp_path, capsys):
    argv = ["bench", "--sample", "cornell", "--size", "48x32", "--frames", "1",
            "--techniques", "Crytek", "--filters", "NoFilter"]
    assert main(argv + ["--json"]) == 0
    before = tmp_path / "before.json"
    before.write_text(capsys.readouterr().out)
    assert main(argv + ["--baseline", str(before)]) == 0
    out = capsys.readouterr().out
    assert "x base" in out and "baseline: " in out and str(before) in out
    # another size: refused before any frame is rendered
    rc = main(["bench", "--sample", "cornell", "--size", "40x30", "--frames", "1",
               "--techniques", "Crytek", "--filters", "NoFilter", "--baseline", str(before)])
    assert rc == 2 and "48x32" in capsys.readouterr().err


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


def test_the_documented_ogre_baseline_loads():
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "docs" / "baselines" / \
        "ogre-1.12-cornell-800x600.json"
    base = load_baseline(path)
    assert base.scene == "cornell" and base.size == (800, 600)
    assert set(base.frames) == {(t, "NoFilter") for t in ("HemisphereMC", "Crytek",
                                                          "HorizonBased", "Volumetric",
                                                          "UnsharpMask")}


def test_a_half_resolution_variant_counts_its_passes(res, cornell):
    """HalfRes/<T> is benched by name: no floor (its passes declare no
    fetches), but its technique time is the sum of its own passes (background
    mask, technique at half size, upsample), not zero."""
    (cell,) = grid(res.catalog, "HalfRes/HorizonBased", "NoFilter")
    rep = run_bench(res, cornell, [cell], (64, 48), frames=2)
    (rec,) = rep.records
    own = [ms for name, ms in rec.passes.items() if name.startswith("SSAO/HalfRes/HorizonBased")]
    assert len(own) == 3
    assert rec.technique_ms == pytest.approx(sum(own))
    assert rec.technique_ms > 0 and rec.ratio is None


def test_a_compute_filter_counts_its_passes(res, cornell):
    """A filter without fetch declarations (the cross-bilateral filter's
    compute form: two dispatches and a copy) gets no floor, but its time is
    the sum of its own passes, not zero."""
    (cell,) = grid(res.catalog, "Crytek", "CrossBilateralFilterBlockCS")
    rep = run_bench(res, cornell, [cell], (64, 48), frames=2)
    (rec,) = rep.records
    own = [ms for name, ms in rec.passes.items()
           if name.startswith("SSAO/Post/CrossBilateralFilterBlockCS:")]
    assert len(own) == 3
    assert rec.filter_ms == pytest.approx(sum(own))
    assert rec.filter_ms > 0 and rec.filter_ratio is None


@pytest.mark.parametrize("scene", ["cornell", "cathedral"])
def test_the_ogre_plain_scene_baselines_load(scene):
    """tools/ogre_bench.py's plain-scene files: the scene, size and OGRE's
    plain frame, no technique records (OGRE's SSAO programs are not here)."""
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "docs" / "baselines" / \
        f"ogre-1.12-plain-{scene}-800x600.json"
    base = load_baseline(path)
    assert base.scene == scene and base.size == (800, 600)
    assert base.frames == {} and base.scene_only_ms is not None and base.scene_only_ms > 0


def test_the_edge_filter_is_floored_by_its_gathers(res, cornell):
    """The EdgeAwareFilter chains' filter column: its pass has a floor made
    of the 36 gathers its shader reads (compositor/ssao/fetches.py)."""
    (r,) = run_bench(res, cornell, grid(res.catalog, "GTAO", "EdgeAwareFilter"), (64, 48),
                     frames=2).records
    post = {k: v for k, v in r.fetches.items() if k.startswith("SSAO/Post/EdgeAwareFilter")}
    assert list(post.values()) == [36]
    (name,) = post
    assert r.floors[name] > 0 and r.filter_floor_ms == pytest.approx(r.floors[name])
    assert r.filter_ratio == pytest.approx(r.filter_ms / r.filter_floor_ms)
