"""The overlay's numbers: frame rate, per-pass times, texture memory, chain.

Plain data and text, no UI library: :class:`FrameHistory` keeps the last
frames' wall-clock intervals and stats, :func:`overlay_lines` turns them into
the lines the window shows (and tests read). Per-pass times are medians over
the history, so the numbers hold still enough to read; they are GPU times
from the graph's timing mode (``fenced`` on llvmpipe, whose timer queries do
not measure its work, ``query`` on real GPUs), and CPU times when timing is
``off``.
"""
from __future__ import annotations

import statistics
from collections import deque
from dataclasses import dataclass, field
from typing import Any


@dataclass
class FrameHistory:
    length: int = 30
    intervals: deque = field(default_factory=deque)
    stats: deque = field(default_factory=deque)
    _last: float | None = None

    def push(self, now: float, stats: dict[str, Any] | None) -> None:
        if self._last is not None:
            self.intervals.append(now - self._last)
            while len(self.intervals) > self.length:
                self.intervals.popleft()
        self._last = now
        if stats is not None:
            self.stats.append(stats)
            while len(self.stats) > self.length:
                self.stats.popleft()

    def clear_stats(self) -> None:
        """The graph changed: its old passes are no longer the ones shown."""
        self.stats.clear()

    @property
    def fps(self) -> float:
        total = sum(self.intervals)
        return len(self.intervals) / total if total > 0 else 0.0

    @property
    def frame_ms(self) -> float:
        return statistics.median(self.intervals) * 1e3 if self.intervals else 0.0

    def pass_times(self) -> tuple[str, list[tuple[str, float]], float | None]:
        """(timing mode, [(pass, median ms)], median total) of the frames kept;
        GPU ms where the mode measures them, else CPU ms."""
        if not self.stats:
            return "", [], None
        last = self.stats[-1]
        timing = last.get("timing", "")
        key = "gpu_ms" if timing in ("fenced", "query") else "cpu_ms"
        same = [s for s in self.stats if list(s["passes"]) == list(last["passes"])]
        rows = []
        for name in last["passes"]:
            values = [s["passes"][name][key] for s in same
                      if s["passes"][name].get(key) is not None]
            rows.append((name, statistics.median(values) if values else float("nan")))
        totals = [sum(s["passes"][n][key] or 0.0 for n in s["passes"]) for s in same]
        return timing, rows, statistics.median(totals) if totals else None


def _mib(n: float) -> str:
    return f"{n / (1 << 20):.2f} MiB"


def overlay_lines(history: FrameHistory, *, chain: str, compositors: list[str], scene: str,
                  size: tuple[int, int], vsync: bool, camera: str, speed: float) -> list[str]:
    lines = [f"{history.fps:5.1f} fps  {history.frame_ms:6.1f} ms/frame  "
             f"vsync {'on' if vsync else 'off'}",
             f"chain: {chain}"]
    if compositors and ",".join(compositors) != chain:
        lines.append("  " + " > ".join(compositors))
    lines.append(f"scene: {scene}  {size[0]}x{size[1]}")
    timing, rows, total = history.pass_times()
    if rows:
        what = "GPU" if timing in ("fenced", "query") else "CPU"
        lines.append(f"{what} ms per pass ({timing} timing):")
        width = max(len(n) for n, _ in rows)
        for name, ms in rows:
            lines.append(f"  {name:<{width}}  {ms:7.2f}")
        if total is not None:
            lines.append(f"  {'total':<{width}}  {total:7.2f}")
    if history.stats:
        t = history.stats[-1]["textures"]
        lines.append(f"textures: {_mib(t['allocated_bytes'])} in {t['physical_textures']} "
                     f"({_mib(t['declared_bytes'])} declared, {t['allocated_surfaces']}/"
                     f"{t['declared_surfaces']} surfaces)")
    lines.append(f"camera: {camera}  speed {speed:.3g}/s")
    return lines
