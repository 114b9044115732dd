"""``--tune``: the compass search, the tuned parameters, and the search on real renders."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from compositor.api import Resources
from compositor.cli import main
from compositor.errors import UsageError
from compositor.eval.evaluate import render_target, sample_targets, tune_objective
from compositor.eval.radius import RadiusSpec
from compositor.eval.reference import bake_reference
from compositor.eval.tune import Axis, compass_search, tune_technique, tuning_axes
from compositor.scene.presets import load_sample


@pytest.fixture(scope="module")
def res():
    r = Resources.from_cfg()
    yield r
    r.release()


# -- the search -----------------------------------------------------------------

def test_finds_the_minimum_of_a_bowl_inside_the_box():
    axes = [Axis("a", 0.0, 10.0), Axis("b", -1.0, 1.0, scale=2.0)]   # b's uniform: -2..2
    calls = []

    def f(v):
        calls.append(dict(v))
        return (v["a"] - 7.3) ** 2 + 3.0 * (v["b"] + 0.9) ** 2

    out = compass_search(f, axes, {"a": 1.0, "b": 0.0}, budget=200)
    assert out.best["a"] == pytest.approx(7.3, abs=10.0 / 64)
    assert out.best["b"] == pytest.approx(-0.9, abs=4.0 / 64)
    assert out.best_mse < out.start_mse and out.start == {"a": 1.0, "b": 0.0}
    assert out.renders == len(calls) == len({tuple(c.values()) for c in calls})  # no revisits
    assert out.best_mse == min(t.mse for t in out.trials)


def test_respects_the_bounds_and_the_budget():
    axes = [Axis("x", 0.0, 1.0)]
    out = compass_search(lambda v: -v["x"], axes, {"x": 0.5}, budget=5)
    assert out.renders <= 5
    assert all(0.0 <= t.values["x"] <= 1.0 for t in out.trials)
    assert out.best["x"] == 1.0             # the minimum is on the upper bound
    with pytest.raises(UsageError):
        compass_search(lambda v: 0.0, axes, {"x": 0.5}, budget=0)


def test_nan_is_never_the_best():
    axes = [Axis("x", 0.0, 1.0)]
    out = compass_search(lambda v: math.nan if v["x"] > 0.6 else 1.0 - v["x"], axes,
                         {"x": 0.5}, budget=50)
    assert out.best["x"] <= 0.6 and math.isfinite(out.best_mse)


def test_start_outside_the_range_is_clipped():
    out = compass_search(lambda v: v["x"] ** 2, [Axis("x", 0.0, 1.0)], {"x": 5.0}, budget=3)
    assert out.start == {"x": 1.0}


# -- what is tuned ---------------------------------------------------------------

@pytest.fixture(scope="module")
def specs():
    """The sample's sliders as the project's materials declare them."""
    from compositor.api import Resources
    from compositor.ssao.choices import sample_specs

    return sample_specs(Resources.from_cfg().catalog)


def test_default_axes_are_the_techniques_shape_parameters(specs):
    hmc, notes = tuning_axes("HemisphereMC", {"cSampleLengthExponent": 1.0,
                                              "cSampleLengthWorldSpace": 2.0,
                                              "cSampleCount": 32.0}, specs=specs)
    assert [a.uniform for a in hmc] == ["cSampleLengthExponent"] and not notes
    assert (hmc[0].lo, hmc[0].hi) == (0.0, 5.0)
    crytek, _ = tuning_axes("Crytek", {"cOffsetScale": 0.01, "cEdgeHighlight": 0.0,
                                       "cDefaultAccessibility": 0.5, "cSampleCount": 32.0,
                                       "cIterativeScaling": 0.0}, specs=specs)
    assert {a.uniform for a in crytek} == {"cOffsetScale", "cEdgeHighlight",
                                           "cDefaultAccessibility"}
    offset = next(a for a in crytek if a.uniform == "cOffsetScale")
    assert offset.to_uniform(1.0) == pytest.approx(1.0)      # 100 % of the sample length
    assert offset.from_uniform(0.01) == pytest.approx(0.01)
    vol, notes = tuning_axes("Volumetric", {"cSampleLengthWorldSpace": 2.0,
                                            "cSampleCount": 32.0}, specs=specs)
    assert [a.uniform for a in vol] == ["cSampleLengthWorldSpace"]
    assert "calibration" in notes[0]


def test_named_axes_are_checked(specs):
    defaults = {"cLambda": 5.0, "cDirection": (1.0, 0.0), "cSampleInScreenspace": 0.0}
    axes, _ = tuning_axes("UnsharpMask", defaults, ["cLambda"], specs)
    assert axes[0].uniform == "cLambda" and (axes[0].lo, axes[0].hi) == (0.0, 10.0)
    with pytest.raises(UsageError, match="no such parameter"):
        tuning_axes("UnsharpMask", defaults, ["cLamda"])
    with pytest.raises(UsageError, match="components"):
        tuning_axes("UnsharpMask", defaults, ["cDirection"])
    with pytest.raises(UsageError, match="switch"):
        tuning_axes("UnsharpMask", defaults, ["cSampleInScreenspace"], specs)
    with pytest.raises(UsageError, match="no tunable parameter"):
        tuning_axes("Mine", {"x": 1.0})


# -- on real renders ---------------------------------------------------------------

def test_tuning_lowers_the_error_and_its_result_reproduces(res):
    scene = load_sample("cornell")
    size = (64, 48)
    ref = bake_reference(scene, size, 2.0, 64).ao
    radius = RadiusSpec.world(2.0)
    out = tune_technique(res, scene, ref, "HemisphereMC", "BoxFilter", size, radius=radius,
                         budget=12, frames=1)
    assert 1 < out.search.renders <= 12
    assert out.search.best_mse <= out.search.start_mse
    assert out.best_rmse == pytest.approx(math.sqrt(out.search.best_mse), rel=1e-6)
    assert out.default_rmse == pytest.approx(math.sqrt(out.search.start_mse), rel=1e-6)
    assert out.default_ms > 0 and out.best_ms > 0
    # rendering the best settings afresh gives the same error
    t = sample_targets(res.catalog, ["HemisphereMC"], ["BoxFilter"])[0]
    again = render_target(res, t, scene, size, radius=radius,
                          sets=list(out.search.best.items()), frames=1)
    assert tune_objective(again.image, ref) == pytest.approx(out.search.best_mse, rel=1e-6)
    np.testing.assert_array_equal(again.image, out.best_image)
    d = out.to_json()
    assert d["best"]["params"] == out.search.best and len(d["trials"]) == out.search.renders
    assert "| best |" in out.markdown() and "default:" in out.summary()


def test_evaluate_tune_writes_it_into_the_report(tmp_path, capsys):
    out = tmp_path / "rep"
    rc = main(["evaluate", "--sample", "cornell", "--techniques", "Crytek", "--filters",
               "NoFilter", "--size", "48x36", "--rays", "16", "--frames", "1",
               "--tune", "Crytek", "--tune-filter", "BoxFilter", "--tune-renders", "8",
               "--no-progress", "-o", str(out)])
    text = capsys.readouterr().out
    assert rc == 0
    data = json.loads((out / "report.json").read_text())
    tune = data["tune"]
    assert tune["technique"] == "Crytek" and tune["filter"] == "BoxFilter"
    assert tune["renders"] <= 8 and tune["best"]["mse"] <= tune["default"]["mse"]
    assert {p["uniform"] for p in tune["parameters"]} == {
        "cOffsetScale", "cEdgeHighlight", "cDefaultAccessibility"}
    labels = [(r["technique"], r["filter"]) for r in data["records"]]
    assert labels == [("Crytek", "NoFilter"), ("Crytek (tuned)", "BoxFilter")]
    tuned = data["records"][1]
    assert tuned["rmse"] == pytest.approx(tune["best"]["rmse"], rel=1e-6)
    # the tuned chain's record carries all its settings, the tuned ones among them
    assert tune["best"]["params"].items() <= tuned["params"].items()
    assert tuned["params"]["cSampleLengthWorldSpace"] == 2.0
    md = (out / "report.md").read_text()
    assert "## Tuning Crytek / BoxFilter" in md and "| default |" in md
    assert "tuned Crytek / BoxFilter" in text and "best:" in text


def test_tune_rejects_what_it_cannot_tune(tmp_path, capsys):
    rc = main(["evaluate", "--sample", "cornell", "--techniques", "Crytek", "--filters",
               "NoFilter", "--size", "16x12", "--rays", "4", "--frames", "1",
               "--tune", "Crytek", "--tune-params", "cOffsetScal", "--no-progress",
               "-o", str(tmp_path / "r")])
    assert rc == 2 and "cOffsetScale" in capsys.readouterr().err
