"""The progress bar of long bakes (our own; tqdm is used instead when installed)."""
from __future__ import annotations

import io

import numpy as np

from compositor.eval.progress import Progress
from compositor.eval.reference import bake_reference
from compositor.eval.shapes import cornell_standin


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_pipe_gets_one_line_per_tenth():
    out = io.StringIO()
    with Progress(1000, "baking", enabled=True, stream=out, use_tqdm=False) as bar:
        for _ in range(100):
            bar.update(10)
    lines = out.getvalue().splitlines()
    assert 10 <= len(lines) <= 11
    assert lines[-1].startswith("baking 100.0% |" + "#" * 30 + "| 1000/1000 px")
    assert "\r" not in out.getvalue()


def test_a_terminal_gets_a_bar_redrawn_in_place():
    out = _Tty()
    with Progress(50, "AO", enabled=None, stream=out, use_tqdm=False) as bar:
        bar.update(25)
        bar.update(25)
    text = out.getvalue()
    assert text.startswith("\rAO") and text.endswith("\n") and "50/50 px" in text
    assert text.count("\n") == 1


def test_disabled_and_auto_on_a_pipe_write_nothing():
    for enabled in (False, None):
        out = io.StringIO()
        with Progress(10, "x", enabled=enabled, stream=out, use_tqdm=False) as bar:
            bar.update(10)
        assert out.getvalue() == "" and bar.done == 10


def test_the_baker_reports_every_pixel(capsys):
    res = bake_reference(cornell_standin(), (40, 30), 2.0, 8, cache=False, progress=True,
                         threads=2, batch_rays=64)
    err = capsys.readouterr().err
    pixels = int(np.isfinite(res.ao).sum())
    assert f"{pixels}/{pixels} px" in err.splitlines()[-1]
