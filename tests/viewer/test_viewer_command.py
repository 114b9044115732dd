"""``compositor view``'s command line (no window)."""
from __future__ import annotations

from pathlib import Path

import pytest

from compositor.cli import build_parser, main
from compositor.commands.view import options_from_args
from compositor.errors import UsageError


def parse(*argv: str):
    return build_parser().parse_args(["view", *argv])


def test_options_map_to_the_viewer():
    args = parse("--technique", "Crytek", "--filter", "BoxFilter", "--modulate", "--sample",
                 "nave", "--size", "320x200", "--set", "cLambda=2", "--no-vsync", "--no-ui",
                 "--timing", "off", "--camera", "0,1,5,0,1,0,50", "--hidden",
                 "--screenshot-dir", "shots", "--gl-api", "native")
    o = options_from_args(args)
    assert o.picks == {"technique": "Crytek", "filter": "BoxFilter", "modulate": True,
                       "debug_view": None} and o.sample == "nave"
    assert o.size == (320, 200) and o.sets == [("cLambda", 2.0)]
    assert (o.vsync, o.ui, o.visible, o.timing, o.context_api) == (False, False, False, "off",
                                                                   "native")
    assert o.camera.fovy == 50.0 and o.screenshot_dir == Path("shots")
    assert o.chain is None and o.watch is True


def test_defaults():
    o = options_from_args(parse())
    assert (o.chain, o.picks["technique"], o.sample, o.mesh, o.size, o.vsync, o.ui) == \
        (None, None, None, None, (800, 600), True, True)


def test_contradictions_are_usage_errors():
    with pytest.raises(UsageError, match="either --chain or --technique"):
        options_from_args(parse("--chain", "A,B", "--technique", "Crytek"))
    with pytest.raises(UsageError, match="must end in .png"):
        options_from_args(parse("--screenshot", "x.jpg"))
    with pytest.raises(UsageError, match="--size"):
        options_from_args(parse("--size", "big"))


def test_no_display_is_a_message(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view", "--frames", "1"]) == 1
    err = capsys.readouterr().err
    assert "no display" in err and "xvfb-run" in err


def test_view_is_a_command():
    help_text = build_parser().format_help()
    assert "view" in help_text
