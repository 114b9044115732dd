"""A progress bar on stderr for long bakes: tqdm when it is installed, else our own.

Our own bar redraws in place on a terminal (at most ten times a second) and,
when stderr is a file or a pipe, writes a plain line at every 10% so logs
stay short. ``enabled=None`` means "only when stderr is a terminal".
"""
from __future__ import annotations

import sys
import time
from typing import TextIO


def _tqdm_class():
    try:
        from tqdm import tqdm  # optional dependency
    except ImportError:
        return None
    return tqdm


def _format_seconds(s: float) -> str:
    if s < 60.0:
        return f"{s:.1f}s"
    m, s = divmod(int(s + 0.5), 60)
    return f"{m}m{s:02d}s"


class Progress:
    """``with Progress(total, "baking AO") as bar: bar.update(n)``."""

    def __init__(self, total: int, desc: str, unit: str = "px",
                 enabled: bool | None = None, stream: TextIO | None = None,
                 use_tqdm: bool = True) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = self.tty if enabled is None else enabled
        self.total = max(int(total), 0)
        self.desc = desc
        self.unit = unit
        self.done = 0
        self._start = time.perf_counter()
        self._last_draw = 0.0
        self._last_decile = -1
        self._tqdm = None
        if self.enabled and use_tqdm:
            cls = _tqdm_class()
            if cls is not None:
                self._tqdm = cls(total=self.total, desc=desc, unit=unit, file=self.stream,
                                 unit_scale=True, leave=True)

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def update(self, n: int) -> None:
        self.done += n
        if not self.enabled:
            return
        if self._tqdm is not None:
            self._tqdm.update(n)
            return
        now = time.perf_counter()
        if self.tty:
            if now - self._last_draw >= 0.1 or self.done >= self.total:
                self._last_draw = now
                self.stream.write("\r" + self._line(now))
                self.stream.flush()
        else:
            decile = (10 * self.done) // self.total if self.total else 10
            if decile > self._last_decile:
                self._last_decile = decile
                self.stream.write(self._line(now) + "\n")
                self.stream.flush()

    def _line(self, now: float) -> str:
        elapsed = now - self._start
        frac = self.done / self.total if self.total else 1.0
        width = 30
        fill = int(round(frac * width))
        eta = elapsed * (1.0 - frac) / frac if frac > 0 else 0.0
        return (f"{self.desc} {100 * frac:5.1f}% |{'#' * fill}{' ' * (width - fill)}| "
                f"{self.done}/{self.total} {self.unit} {_format_seconds(elapsed)} "
                f"eta {_format_seconds(eta)}")

    def close(self) -> None:
        if not self.enabled:
            return
        if self._tqdm is not None:
            self._tqdm.close()
            self._tqdm = None
            return
        if self.tty:
            self.stream.write("\r" + self._line(time.perf_counter()) + "\n")
            self.stream.flush()
        self.enabled = False

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self._start
