"""tools/ao_gap_points.py: points parsed, each scored against its reference
and the best constant-thickness limit, one markdown row per point."""
from __future__ import annotations

import json

import pytest

from compositor.errors import UsageError
from tools.ao_gap_points import main, parse_points


def test_points_name_scenes_and_radii():
    assert parse_points("cornell:0.5, nave:2") == [("cornell", 0.5), ("nave", 2.0)]
    for bad in ("cornell", "cornell:", "cornell:0", "cornell:-1", "cornell:nan", ":1", ","):
        with pytest.raises(UsageError, match="--points"):
            parse_points(bad)


def test_it_prints_one_row_per_point_with_gaps(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path / "cache"))
    out = tmp_path / "scores.json"
    rc = main(["--size", "48x36", "--rays", "8", "--points", "cornell:1,cornell:0.5",
               "--thickness", "1,0.5", "--json", str(out),
               "GTAO/NoFilter", "GTAO/EdgeAwareFilter:cRadiusTolerance=0"])
    assert rc == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].count("|") == 5 and "GTAO/NoFilter" in lines[1]
    rows = [line for line in lines if line.startswith("| cornell")]
    assert [r.split("|")[1].strip() for r in rows] == ["cornell, 1", "cornell, 0.5"]
    data = json.loads(out.read_text())
    for row, line in zip(data["rows"], rows):
        assert row["limit_thickness"] in (1.0, 0.5)
        assert 5.0 < row["limit"] < 80.0
        cells = [c.strip() for c in line.split("|")[3:5]]
        for s, cell in zip(row["scores"], cells):
            assert cell == f"{s:.2f} ({s - row['limit']:+.2f})"


def test_a_bad_point_is_one_line(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path / "cache"))
    assert main(["--size", "48x36", "--rays", "8", "--points", "cornell:x", "GTAO/NoFilter"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cornell:x" in err[0]
