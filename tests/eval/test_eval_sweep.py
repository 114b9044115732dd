"""evaluate --sweep: each technique over its cost settings, and the curves' plot."""
from __future__ import annotations

import json

import numpy as np
import pytest

from compositor import Resources
from compositor.cli import main
from compositor.eval.distributions import DISTRIBUTIONS, SHARED_DISTRIBUTION, distribution_of
from compositor.eval.records import EvalRecord
from compositor.eval.sweep import (SWEEPS, base_technique, curve_of, sweep_markdown, sweep_plot,
                                   sweep_targets)


@pytest.fixture(scope="module")
def catalog():
    with Resources.from_cfg() as res:
        yield res.catalog


def test_every_setting_of_every_swept_technique_is_a_target(catalog):
    targets = sweep_targets(catalog, ["GTAO", "HemisphereMC", "UnsharpMask"], "NoFilter")
    names = [t.technique for t in targets]
    assert names[:len(SWEEPS["GTAO"])] == [f"GTAO {label}" for label, _ in SWEEPS["GTAO"]]
    assert "UnsharpMask" in names                      # no cost settings: one point
    t = targets[names.index("HemisphereMC 64")]
    assert dict(t.settings) == {"cSampleCount": 64.0} and t.filter == "NoFilter"


def _rec(technique: str, ms: float, psnr: float) -> EvalRecord:
    return EvalRecord(technique, "NoFilter", ms, 0.1, 0.1, psnr, 0.9, 0.1, "s", (4, 4), 1.0, 8)


def test_records_group_by_their_technique(tmp_path):
    recs = [_rec("GTAO 1x4", 2.0, 20.0), _rec("GTAO 2x8", 4.0, 24.0), _rec("UnsharpMask", 1.0, 12.0)]
    assert [base_technique(r) for r in recs] == ["GTAO", "GTAO", "UnsharpMask"]
    # the shared sequence and HemisphereMC's marching are curves of their own
    assert [curve_of(_rec(t, 1.0, 1.0)) for t in ("GTAO 2x8", "GTAO 2x8 R2",
                                                 "HemisphereMC 32 march 4", "HemisphereMC 32")
            ] == ["GTAO", "GTAO (shared R2)", "HemisphereMC (march)", "HemisphereMC"]
    path = sweep_plot(recs, tmp_path / "sweep.png", limits=[_rec("limit", 1.0, 30.0)])
    assert path.stat().st_size > 1000
    text = sweep_markdown(recs)
    assert "| GTAO | 2x8 | 4.00 | 24.00 |" in text and "| UnsharpMask | default |" in text


def test_sweep_command_writes_the_curves(tmp_path, monkeypatch):
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path / "cache"))
    out = tmp_path / "report"
    rc = main(["evaluate", "--sample", "cornell", "--size", "48x36", "--rays", "16",
               "--techniques", "GTAO,UnsharpMask", "--sweep", "--sweep-filter", "NoFilter",
               "--frames", "1", "--limit", "--limit-rays", "8", "--limit-thickness", "1",
               "--no-progress", "-o", str(out)])
    assert rc == 0
    assert (out / "sweep.png").is_file()
    data = json.loads((out / "report.json").read_text())
    techniques = [r["technique"] for r in data["records"]]
    assert techniques.count("UnsharpMask") == 1
    assert sum(t.startswith("GTAO ") for t in techniques) == len(SWEEPS["GTAO"])
    assert "Screen-space limit" in techniques
    md = (out / "report.md").read_text()
    assert "## Error against time: the sweep" in md and "## The screen-space limit" in md
    assert np.isfinite([r["psnr"] for r in data["records"] if r["psnr"] is not None]).all()
    # every record says where its directions came from; the shared settings say so
    by_name = {r["technique"]: r for r in data["records"]}
    assert by_name["GTAO 2x8"]["distribution"] == DISTRIBUTIONS["GTAO"]
    assert by_name["GTAO 2x8 R2"]["distribution"] == SHARED_DISTRIBUTION
    assert by_name["GTAO 2x8 R2"]["params"]["cSequence"] == 1.0
    assert by_name["UnsharpMask"]["distribution"] == DISTRIBUTIONS["UnsharpMask"]
    assert f"| GTAO | 2x8 R2 |" in md and SHARED_DISTRIBUTION in md


def test_the_slice_techniques_are_swept_with_both_distributions_at_equal_budgets():
    for t in ("GTAO", "VisibilityBitmask", "VisibilityBitmaskBackFaces"):
        own = {label: dict(v) for label, v in SWEEPS[t] if not label.endswith(" R2")}
        shared = {label[:-3]: dict(v) for label, v in SWEEPS[t] if label.endswith(" R2")}
        assert own and own.keys() == shared.keys()
        for label, values in own.items():
            assert shared[label] == {**values, "cSequence": 1.0}


def test_distribution_of_reads_the_parameters_and_variants():
    assert distribution_of("GTAO", {}) == DISTRIBUTIONS["GTAO"]
    assert distribution_of("GTAO", {"cSequence": 0.0}) == DISTRIBUTIONS["GTAO"]
    assert distribution_of("GTAO 4x8", {"cSequence": 1.0}) == SHARED_DISTRIBUTION
    assert distribution_of("HalfRes/VisibilityBitmask", {}) == DISTRIBUTIONS["VisibilityBitmask"]
    assert distribution_of("HemisphereMC 32 march 4", {}) == DISTRIBUTIONS["HemisphereMC"]
    assert distribution_of("MyOwn", {"cSequence": "x"}) == "its own"
    # a set report's means keep no params: the setting's label still tells
    text = sweep_markdown([_rec("GTAO 2x8 R2", 4.0, 24.0), _rec("GTAO 2x8", 4.0, 23.0)])
    assert f"| GTAO | 2x8 R2 | 4.00 | 24.00 | 0.1000 | {SHARED_DISTRIBUTION} |" in text
    assert f"| GTAO | 2x8 | 4.00 | 23.00 | 0.1000 | {DISTRIBUTIONS['GTAO']} |" in text


def test_the_report_table_says_where_directions_came_from():
    from compositor.eval.report import markdown_table

    recs = [_rec("GTAO 2x8", 4.0, 23.0), _rec("GTAO 2x8 R2", 4.0, 24.0),
            _rec("SSAO/GBuffer,SSAO/HalfResFiltered/GTAO,SSAO/Post/NoFilter", 2.0, 20.0)]
    for r in recs:
        r.distribution = distribution_of(r.technique, {"cSequence": 1.0} if "R2" in r.technique
                                         else {})
    text = markdown_table(recs)
    assert f"- GTAO: {DISTRIBUTIONS['GTAO']}" in text
    assert f"- GTAO: {SHARED_DISTRIBUTION}" in text
    # records without the field (older reports) print no such lines
    assert "Sample directions" not in markdown_table([_rec("GTAO 2x8", 4.0, 23.0)])
