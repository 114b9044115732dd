"""Options and argument parsing that several commands share.

One definition of ``--resources``/``--location``, of ``WxH`` sizes, of
``--set NAME=VALUE`` and of comma-separated name lists, so every command
spells and checks them alike.
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from compositor.argtypes import parse_size  # noqa: F401 (every command's --size)
from compositor.errors import UsageError


def add_resource_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--resources", metavar="CFG", type=Path, default=None,
                   help="a resources.cfg (default: the project's own)")
    p.add_argument("--location", metavar="DIR", type=Path, action="append", default=[],
                   help="add a folder of your own scripts and shaders to the General group "
                        "(repeatable)")


def resources_from_args(args: argparse.Namespace):
    """The :class:`~compositor.api.Resources` of ``--resources`` and ``--location``."""
    from compositor.api import Resources
    from compositor.resource_groups import default_resources_cfg
    cfg = args.resources if args.resources is not None else default_resources_cfg()
    if not Path(cfg).is_file():
        raise UsageError(f"resource config '{cfg}' does not exist")
    res = Resources.from_cfg(cfg)
    for loc in getattr(args, "location", []) or []:
        res.add_location(loc)
    return res


def size_type(text: str) -> tuple[int, int]:
    """:func:`parse_size` as an argparse ``type`` (a bad size is a usage error)."""
    try:
        return parse_size(text)
    except UsageError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def size_from_args(args: argparse.Namespace) -> tuple[int, int]:
    return parse_size(args.size)


def parse_value(text: str) -> Any:
    """A parameter value: one number, or several separated by commas."""
    parts = [t.strip() for t in text.split(",")]
    try:
        values = [float(t) for t in parts]
    except ValueError:
        raise UsageError(f"--set value must be numbers separated by commas, got '{text}'") \
            from None
    if not all(math.isfinite(v) for v in values):
        raise UsageError(f"--set value must be finite numbers, got '{text}'")
    return values[0] if len(values) == 1 else tuple(values)


def parse_sets(items: list[str]) -> list[tuple[str, Any]]:
    """``--set NAME=VALUE`` items -> [(name, value)], in order."""
    out = []
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise UsageError(f"--set expects NAME=VALUE, got '{item}'")
        out.append((name.strip(), parse_value(value)))
    return out


def parse_names(text: str | None, option: str) -> list[str] | None:
    """``A,B,C`` -> [A, B, C]; None when the option was not given."""
    if text is None:
        return None
    names = [t.strip() for t in text.split(",") if t.strip()]
    if not names:
        raise UsageError(f"{option} expects names separated by commas, got '{text}'")
    return names
