"""``compositor cache info|clear``: the on-disk cache of compiled scripts and bakes.

    compositor cache info [--json]     where it is, its size per namespace, the limit
    compositor cache clear             delete every entry (only the project's own folders)
"""
from __future__ import annotations

import argparse
import json
import sys

from compositor import cachedir


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("cache", help="show or clear the cache of compiled scripts "
                                            "and reference bakes",
                              description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="action", metavar="ACTION")
    sub.required = True
    info = sub.add_parser("info", help="where the cache is, its size and its limit")
    info.add_argument("--json", action="store_true", help="machine-readable output")
    sub.add_parser("clear", help="delete every cache entry")
    p.set_defaults(func=run)


def _mib(n: int) -> str:
    return f"{n / (1024 * 1024):.1f} MiB"


def run(args: argparse.Namespace) -> int:
    root = cachedir.cache_dir()
    limit = cachedir.max_bytes()
    if args.action == "clear":
        if root is None:
            print("the cache is off (COMPOSITOR_CACHE_DIR=off): nothing to clear")
            return 0
        files, size = cachedir.clear(root)
        print(f"removed {files} file{'s' if files != 1 else ''} ({_mib(size)}) from {root}")
        return 0
    spaces = cachedir.usage(root) if root is not None else {}
    total = sum(b for _, b in spaces.values())
    if getattr(args, "json", False):
        json.dump({"folder": None if root is None else str(root),
                   "enabled": root is not None, "limit_bytes": limit, "total_bytes": total,
                   "namespaces": {k: {"files": f, "bytes": b} for k, (f, b) in spaces.items()}},
                  sys.stdout, indent=2)
        print()
        return 0
    if root is None:
        print("cache: off (COMPOSITOR_CACHE_DIR=off)")
        return 0
    print(f"cache: {root}")
    for name, (files, size) in spaces.items():
        print(f"  {name}: {files} file{'s' if files != 1 else ''}, {_mib(size)}")
    print(f"total: {_mib(total)}; limit: "
          + (_mib(limit) if limit is not None else "none")
          + " (COMPOSITOR_CACHE_MAX_MB; least recently used entries go first)")
    return 0
