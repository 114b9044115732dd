"""The report writer on synthetic records and images."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from compositor.errors import UsageError
from compositor.eval.metrics import compare
from compositor.eval.pareto import pareto_front, record_front
from compositor.eval.plots import (BACKGROUND_COLOUR, NONFINITE_COLOUR, contact_sheet,
                                   downsample, error_scale, nice_ceiling, pareto_plot)
from compositor.eval.records import EvalRecord, read_report_json, write_report_json
from compositor.eval.report import markdown_table, write_report

TECHNIQUES = ("Crytek", "HemisphereMC", "HorizonBased")
FILTERS = ("NoFilter", "BoxFilter", "CrossBilateral")


def _reference(h=60, w=80):
    y, x = np.mgrid[0:h, 0:w]
    ref = 0.55 + 0.4 * np.sin(x / 9.0) * np.cos(y / 7.0)
    ref[:10] = np.nan
    return ref


def _synthetic(seed=0):
    """(reference, records, results): noise of different strength per technique x filter."""
    rng = np.random.default_rng(seed)
    ref = _reference()
    records, results = [], []
    for t in TECHNIQUES:
        for f in FILTERS:
            img = np.clip(ref + rng.normal(0.0, rng.uniform(0.01, 0.2), ref.shape), 0, 1)
            img[~np.isfinite(ref)] = 0.7
            rec = EvalRecord.from_metrics(t, f, float(rng.uniform(0.5, 12.0)), compare(img, ref),
                                          scene="synthetic", size=(80, 60), radius=2.0, rays=256,
                                          timing="wall-clock")
            records.append(rec)
            results.append((rec.label, img))
    return ref, records, results


def _dominated(p, q) -> bool:
    """q dominates p."""
    return q[0] <= p[0] and q[1] <= p[1] and (q[0] < p[0] or q[1] < p[1])


finite = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False)
coords = st.one_of(finite, st.sampled_from([math.nan, math.inf]), st.integers(0, 3).map(float))


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(coords, coords), max_size=25))
def test_pareto_front_is_exactly_the_non_dominated_points(points):
    front = set(pareto_front(points))
    ok = [i for i, (x, y) in enumerate(points) if math.isfinite(x) and math.isfinite(y)]
    for i in ok:
        dominated = any(_dominated(points[i], points[j]) for j in ok if j != i)
        assert (i in front) == (not dominated), (i, points)
    assert front <= set(ok)


def test_pareto_front_order_and_ties():
    pts = [(3.0, 1.0), (1.0, 3.0), (2.0, 2.0), (2.0, 2.0), (2.5, 2.5), (1.0, 4.0)]
    assert pareto_front(pts) == [1, 2, 3, 0]


def test_front_uses_the_right_direction_for_each_metric():
    base = dict(technique="t", filter="f", rmse=0.1, mae=0.1, flip=0.1, scene="s",
                size=(4, 4), radius=1.0, rays=8)
    slow_good = EvalRecord(gpu_ms=10.0, psnr=40.0, ssim=0.99, **base)
    fast_bad = EvalRecord(gpu_ms=1.0, psnr=20.0, ssim=0.5, **base)
    slow_bad = EvalRecord(gpu_ms=10.0, psnr=10.0, ssim=0.2, **base)
    recs = [slow_good, fast_bad, slow_bad]
    assert sorted(record_front(recs, "psnr")) == [0, 1]
    assert sorted(record_front(recs, "ssim")) == [0, 1]


def test_records_round_trip_through_json(tmp_path):
    _, records, _ = _synthetic()
    perfect = EvalRecord("Ideal", "", 1.0, 0.0, 0.0, math.inf, 1.0, 0.0, "s", (8, 6), 1.0, 16,
                         params={"samples": 32})
    tiny = EvalRecord("Tiny", "Box", 1.0, 0.1, 0.1, 20.0, math.nan, 0.1, "s", (3, 2), 1.0, 16)
    path = write_report_json(tmp_path / "report.json", records + [perfect, tiny])
    data = json.loads(path.read_text())       # strict JSON: no NaN/Infinity tokens
    assert data["format"] == "ogre-compositor/eval-report" and data["version"] == 1
    assert data["records"][-2]["psnr"] is None and data["records"][-1]["ssim"] is None
    for key in ("technique", "filter", "gpu_ms", "rmse", "mae", "psnr", "ssim", "flip",
                "scene", "size", "radius", "rays"):
        assert key in data["records"][0]
    back = read_report_json(path)
    assert back[:-2] == records
    assert back[-2].psnr == math.inf and back[-2].params == {"samples": 32}
    assert math.isnan(back[-1].ssim) and back[-1].size == (3, 2)


def test_reading_bad_reports_is_a_usage_error(tmp_path):
    p = tmp_path / "r.json"
    p.write_text("{ not json")
    with pytest.raises(UsageError, match=r"r\.json:1:3"):
        read_report_json(p)
    p.write_text(json.dumps({"format": "other"}))
    with pytest.raises(UsageError, match="not an evaluation report"):
        read_report_json(p)
    p.write_text(json.dumps({"format": "ogre-compositor/eval-report", "version": 1,
                             "records": [{"technique": "x"}]}))
    with pytest.raises(UsageError, match="record 0: missing filter, gpu_ms"):
        read_report_json(p)
    good = json.loads(json.dumps(EvalRecord("t", "f", 1, 0.1, 0.1, 20, 0.9, 0.1, "s", (4, 4), 1.0,
                                            8).to_json()))
    good["rmse"] = "lots"
    p.write_text(json.dumps({"format": "ogre-compositor/eval-report", "version": 1,
                             "records": [good]}))
    with pytest.raises(UsageError, match="record 0: bad value"):
        read_report_json(p)
    with pytest.raises(UsageError, match="cannot read"):
        read_report_json(tmp_path / "missing.json")


def test_markdown_table_marks_best_values_and_the_front():
    _, records, _ = _synthetic()
    md = markdown_table(records)
    rows = [ln for ln in md.splitlines() if ln.startswith("| ") and "---" not in ln][1:]
    assert len(rows) == len(records)
    front = set(record_front(records, "rmse"))
    for k, (row, rec) in enumerate(zip(rows, records)):
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert cells[0] == rec.technique and cells[1] == rec.filter
        assert (cells[-1] == "yes") == (k in front)
        assert cells[3].strip("*") == f"{rec.rmse:.4f}"
    best = min(records, key=lambda r: r.rmse)
    assert f"**{best.rmse:.4f}**" in md
    best_psnr = max(records, key=lambda r: r.psnr)
    assert f"**{best_psnr.psnr:.2f}**" in md
    assert "## synthetic, 80x60" in md and "radius 2, 256 rays" in md and "wall-clock" in md


def test_markdown_groups_scenes_and_shows_undefined_values():
    _, records, _ = _synthetic()
    other = EvalRecord("Crytek", "NoFilter", math.nan, 0.0, 0.0, math.inf, math.nan, 0.0, "nave",
                       (80, 60), 2.0, 256, nonfinite=7)
    md = markdown_table(records + [other])
    assert md.count("## ") == 2 and "## nave, 80x60" in md
    line = [ln for ln in md.splitlines() if ln.startswith("| Crytek (NaN/Inf: 7 px)")][0]
    assert "n/a" in line and "inf" in line
    with pytest.raises(UsageError):
        markdown_table(records, metric="speed")


def _png(path):
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"))


def _has_colour(img, hex_colour, tol=8):
    rgb = np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)])
    return bool(np.any(np.all(np.abs(img.astype(int) - rgb) <= tol, axis=-1)))


def test_pareto_plot_draws_points_and_the_front(tmp_path):
    _, records, _ = _synthetic()
    img = _png(pareto_plot(records, tmp_path / "p.png"))
    assert img.shape == (660, 1140, 3)                  # 9.5 x 5.5 in at 120 dpi (legends right)
    assert _has_colour(img, "#dc143c", tol=30)          # the crimson front
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50
    # without any finite record it still writes a figure
    empty = [EvalRecord("x", "y", math.nan, math.nan, math.nan, math.nan, math.nan, math.nan,
                        "s", (1, 1), 1.0, 1)]
    assert pareto_plot(empty, tmp_path / "e.png").is_file()
    assert pareto_plot(records, tmp_path / "psnr.png", metric="psnr").is_file()


def test_contact_sheet_layout_and_colours(tmp_path):
    ref, _, results = _synthetic()
    broken = results[0][1].copy()
    broken[30:40, 30:40] = np.nan                           # NaN where there is geometry
    res = [("broken", broken)] + results[1:3]
    img = _png(contact_sheet(ref, res, tmp_path / "s.png", pairs_per_row=2))
    # 2 pairs per row -> 4 panels of 3 in at 100 dpi; (1 + 3) cells -> 2 rows
    assert img.shape[1] == 1200
    assert img.shape[0] == int(round(100 * (2 * (3.0 * 60 / 80 + 0.45) + 0.4)))
    assert _has_colour(img, BACKGROUND_COLOUR)
    assert _has_colour(img, NONFINITE_COLOUR)
    clean = _png(contact_sheet(ref, results[1:3], tmp_path / "c.png", pairs_per_row=2))
    assert not _has_colour(clean, NONFINITE_COLOUR)


def test_heat_map_scale_helpers():
    assert [nice_ceiling(x) for x in (0.013, 0.2, 0.21, 3.0, 7.5)] == [0.02, 0.2, 0.5, 5.0, 10.0]
    ref = _reference()
    res = np.where(np.isfinite(ref), ref + 0.03, np.nan)
    assert error_scale(ref, [res]) == pytest.approx(0.05)
    a = np.arange(16.0).reshape(4, 4)
    a[0, 0] = np.nan
    d = downsample(a, 2)
    assert d.shape == (2, 2) and d[0, 0] == pytest.approx((1 + 4 + 5) / 3)
    assert downsample(a, 10) is a


def test_write_report_writes_every_file(tmp_path):
    ref, records, results = _synthetic()
    files = write_report(records, tmp_path / "out", reference=ref, results=results)
    for p in (files.json, files.markdown, files.pareto, files.sheet):
        assert p.is_file() and p.stat().st_size > 0
    md = files.markdown.read_text()
    assert "![pareto](pareto.png)" in md and "![sheet](sheet.png)" in md
    assert read_report_json(files.json) == records
    no_images = write_report(records, tmp_path / "out2")
    assert no_images.sheet is None and not (tmp_path / "out2" / "sheet.png").exists()
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(UsageError, match="cannot create"):
        write_report(records, blocker / "sub")
