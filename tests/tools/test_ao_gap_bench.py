"""tools/ao_gap_bench.py: configurations parsed, scored against the reference
and the limit, and timed side by side."""
from __future__ import annotations

import pytest

from compositor.errors import UsageError
from tools.ao_gap_bench import chain_of, main, parse_config


def test_configurations_name_chains_and_parameters():
    assert parse_config("GTAO/EdgeAwareFilter:cSequence=1:cStepsPerSide=16") == (
        "SSAO/GTAO/EdgeAwareFilter", {"cSequence": 1.0, "cStepsPerSide": 16.0})
    assert chain_of("HalfResFiltered/GTAO/NoFilter") == \
        "SSAO/GBuffer,SSAO/HalfResFiltered/GTAO,SSAO/Post/NoFilter"
    assert chain_of("SSAO/GBuffer,SSAO/GTAO,SSAO/Post/NoFilter").count(",") == 2
    with pytest.raises(UsageError, match="NAME=VALUE"):
        parse_config("GTAO/NoFilter:cSequence")
    with pytest.raises(UsageError, match="number"):
        parse_config("GTAO/NoFilter:cSequence=yes")


def test_it_prints_scores_gaps_and_ratios(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path / "cache"))
    rc = main(["--size", "48x36", "--rays", "8", "--frames", "2",
               "HemisphereMC/NoFilter", "GTAO/EdgeAwareFilter:cSequence=1"])
    assert rc == 0
    lines = capsys.readouterr().out.splitlines()
    assert "limit (t = 1r)" in lines[0]
    first, second = lines[2].split(), lines[3].split()
    assert first[0] == "HemisphereMC/NoFilter" and float(first[-1]) == 1.0
    assert second[0] == "GTAO/EdgeAwareFilter:cSequence=1"
    psnr, gap, ms = (float(v) for v in second[1:4])
    assert 5.0 < psnr < 60.0 and gap < 5.0 and ms > 0.0


def test_a_bad_parameter_is_one_line(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path / "cache"))
    assert main(["--size", "48x36", "--rays", "8", "GTAO/NoFilter:cNope=1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cNope" in err[0]


def test_ratios_to_two_baselines_and_cpu_time(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path / "cache"))
    rc = main(["--size", "48x36", "--rays", "8", "--frames", "2", "--baselines", "2", "--cpu",
               "HemisphereMC/NoFilter", "HemisphereMC/CrossBilateralFilter", "GTAO/NoFilter"])
    assert rc == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].count("/ #1") == 2 and lines[1].count("/ #2") == 2 and "cpu ms" in lines[1]
    rows = [line.split() for line in lines[2:5]]
    for row in rows:
        ms, r1, r2, cpu, c1, c2 = (float(v) for v in row[3:9])
        assert ms > 0.0 and cpu > 0.0
        # each ratio is the row's figure over the baseline row's (both printed rounded)
        assert r1 == pytest.approx(ms / float(rows[0][3]), rel=0.02, abs=0.01)
        assert r2 == pytest.approx(ms / float(rows[1][3]), rel=0.02, abs=0.01)
        assert c1 == pytest.approx(cpu / float(rows[0][6]), rel=0.02, abs=0.01)
        assert c2 == pytest.approx(cpu / float(rows[1][6]), rel=0.02, abs=0.01)
    assert rows[0][4] == "1.00" and rows[1][5] == "1.00" and rows[0][7] == "1.00"
