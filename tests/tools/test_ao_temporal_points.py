"""tools/ao_temporal_points.py: frame counts and orbits parsed, a temporal chain
scored after each N (and a plain one once), an orbit scored frame by frame."""
from __future__ import annotations

import json

import numpy as np
import pytest

from compositor.errors import UsageError
from compositor.scene.camera import Camera
from tools.ao_temporal_points import (TEMPORAL_EAF, is_temporal, main, orbit_camera,
                                      parse_frames, parse_orbit)


def test_arguments_parse_or_say_what_they_expect():
    assert parse_frames("8,1,4,4") == [1, 4, 8]
    assert parse_orbit("0.5:32") == (0.5, 32)
    with pytest.raises(UsageError, match="counts >= 1"):
        parse_frames("0,4")
    with pytest.raises(UsageError, match="list of frame counts"):
        parse_frames("1,x")
    with pytest.raises(UsageError, match="DEGREES:FRAMES"):
        parse_orbit("0.5")
    assert is_temporal(TEMPORAL_EAF) and not is_temporal("SSAO/GTAO/EdgeAwareFilter")
    assert is_temporal("SSAO/GTAO/Temporal/EdgeAwareFilter/RatioOfSums")
    assert not is_temporal("SSAO/GTAO/EdgeAwareFilter/RatioOfSums")


def test_an_orbit_turns_about_the_target_at_its_distance():
    cam = Camera()
    turned = orbit_camera(cam, 90.0)
    assert turned.target == cam.target
    np.testing.assert_allclose(np.subtract(turned.position, turned.target), (20.0, 0.0, 0.0),
                               atol=1e-9)
    assert orbit_camera(cam, 0.0).position == pytest.approx(cam.position)


def test_a_temporal_chain_is_scored_after_each_n(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path / "cache"))
    out = tmp_path / "scores.json"
    rc = main(["--points", "cornell:1", "--size", "48x36", "--rays", "8", "--frames", "1,3",
               "--thickness", "1", "--json", str(out), "GTAO/NoFilter:cSequence=1",
               f"{TEMPORAL_EAF}:cSequence=1:cTemporalNoise=1"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "| N = 1 | N = 3 |" in text and "| cornell, 1 |" in text
    data = json.loads(out.read_text())
    plain, temporal = data["rows"][0]["scores"]
    assert set(plain) == {"1"} and set(temporal) == {"1", "3"}
    assert all(5.0 < v < 60.0 for v in temporal.values())


def test_an_orbit_is_scored_frame_by_frame(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path / "cache"))
    rc = main(["--points", "cornell:1", "--size", "48x36", "--orbit", "1:3", "--orbit-rays", "8",
               f"{TEMPORAL_EAF}:cSequence=1:cTemporalNoise=1"])
    assert rc == 0
    rows = [l for l in capsys.readouterr().out.splitlines() if l.startswith("| ")]
    assert [r.split("|")[1].strip() for r in rows[1:]] == ["1", "2", "3",
                                                          "mean of the last half"]
