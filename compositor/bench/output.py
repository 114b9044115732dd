"""What the benchmarks print: JSON, rounded figures, the machine's load."""
from __future__ import annotations

import json
import os
import sys
from typing import Any, Mapping, TextIO


def round_ms(value: float | None, digits: int = 3) -> float | None:
    """A figure as the reports print it (None stays None: no figure)."""
    return None if value is None else round(value, digits)


def round_all(values: Mapping[str, float], digits: int = 3) -> dict[str, float]:
    """Every figure of a mapping rounded, in its order."""
    return {k: round(v, digits) for k, v in values.items()}


def print_json(data: Any, indent: int = 1, stream: TextIO | None = None) -> None:
    """``data`` as indented JSON and a newline (what ``--json`` prints)."""
    out = sys.stdout if stream is None else stream
    json.dump(data, out, indent=indent)
    out.write("\n")


def load_average() -> float:
    """The one-minute load average (0 where the system has none): printed
    beside the figures, as the machine is shared."""
    try:
        return os.getloadavg()[0]
    except (AttributeError, OSError):
        return 0.0
