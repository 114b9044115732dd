"""Argument values every front end spells alike: ``WxH`` sizes.

The CLI's commands (:mod:`compositor.commands._common`), the viewer's bench
and the ``tools/`` benchmarks all take ``--size 800x600``; one parser here,
below all of them, so the viewer needs nothing of ``commands`` for it.
"""
from __future__ import annotations

from compositor.errors import UsageError


def parse_size(text: str) -> tuple[int, int]:
    """``WxH`` -> (W, H), both positive."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise UsageError(f"--size expects WIDTHxHEIGHT such as 800x600, got '{text}'") from None
    if w <= 0 or h <= 0:
        raise UsageError(f"--size must be positive, got '{text}'")
    return w, h
