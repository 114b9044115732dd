"""Frame times measured elsewhere, to compare a run with.

A baseline file is in the shape ``compositor bench --json`` prints: ours from
an earlier run or another machine, or a peer renderer's figures written in
that shape (``scene``, ``size``, optional ``label`` and ``baseline.frame_ms``,
and ``records`` of ``technique``, ``filter``, ``frame_ms``). Nothing is ever
compared without one: a figure measured elsewhere is not this run's.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from compositor.errors import UsageError


@dataclass
class Baseline:
    """Frame times to compare with, read from a file (:func:`load_baseline`)."""

    path: Path
    label: str                                  # who measured what, as the file says
    scene: str | None
    size: tuple[int, int] | None
    scene_only_ms: float | None                 # the plain scene, if the file has it
    frames: dict[tuple[str, str], float]        # (technique, filter) -> frame ms


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0


def load_baseline(path: str | Path) -> Baseline:
    """A ``bench --json`` report (ours from another run or machine, or a peer's
    figures written in that shape: ``scene``, ``size``, optional ``label`` and
    ``baseline.frame_ms``, and ``records`` of ``technique``, ``filter``,
    ``frame_ms``). Errors are one line naming the file (and the JSON position)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise UsageError(f"--baseline '{path}': {exc.strerror or exc}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise UsageError(f"{path}:{exc.lineno}:{exc.colno}: error: not JSON: {exc.msg}") \
            from None
    if not isinstance(data, dict) or not isinstance(data.get("records"), list):
        raise UsageError(f"{path}: error: expected a 'compositor bench --json' report "
                         f"(an object with 'records')")
    frames: dict[tuple[str, str], float] = {}
    for i, rec in enumerate(data["records"]):
        if not (isinstance(rec, dict) and isinstance(rec.get("technique"), str)
                and isinstance(rec.get("filter"), str) and _number(rec.get("frame_ms"))):
            raise UsageError(f"{path}: error: record {i} needs 'technique', 'filter' and a "
                             f"positive 'frame_ms'")
        frames[(rec["technique"], rec["filter"])] = float(rec["frame_ms"])
    size = data.get("size")
    size_t = (int(size[0]), int(size[1])) if (isinstance(size, list) and len(size) == 2
                                            and all(_number(v) for v in size)) else None
    plain = data["baseline"].get("frame_ms") if isinstance(data.get("baseline"), dict) else None
    label = data.get("label") or data.get("renderer") or path.name
    scene = data.get("scene")
    return Baseline(path, str(label), scene if isinstance(scene, str) else None, size_t,
                    float(plain) if _number(plain) else None, frames)


def check_baseline(baseline: Baseline, scene: str, size: tuple[int, int]) -> None:
    """Refuse a baseline of another scene or size: its ratios would mean nothing."""
    if baseline.scene is not None and baseline.scene != scene:
        raise UsageError(f"--baseline '{baseline.path}' was measured on scene "
                         f"'{baseline.scene}'; this run renders '{scene}'")
    if baseline.size is not None and tuple(baseline.size) != tuple(size):
        raise UsageError(f"--baseline '{baseline.path}' was measured at "
                         f"{baseline.size[0]}x{baseline.size[1]}; this run is "
                         f"{size[0]}x{size[1]}")


