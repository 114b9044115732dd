"""The ``compositor`` command: one entry point, thin.

Each subcommand lives in ``compositor/commands/<name>.py`` with
``register(subparsers)`` (adds its parser, sets ``func``). User errors
(:class:`CompositorError`) print as one clear message and exit with status 1
(2 for usage errors); a traceback means a bug in this program.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from compositor.errors import CompositorError, ScriptErrors, UsageError, format_capped

#: Subcommand modules, in the order ``--help`` lists them.
COMMANDS = (
    "check",
    "dump",
    "reference",
    "scenes",
    "render",
    "graph",
    "view",
    "evaluate",
    "stability",
    "bench",
    "sheet",
    "cache",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="compositor",
        description="OGRE-style compositor scripts: check, dump, render, evaluate SSAO.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMANDS:
        module = importlib.import_module(f"compositor.commands.{name}")
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except UsageError as exc:
        print(f"compositor {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except ScriptErrors as exc:
        for text in format_capped(exc.errors):
            print(text, file=sys.stderr)
        return 1
    except CompositorError as exc:
        print(f"compositor {args.command}: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:
        # A file the user named could not be read or written: say which and why.
        what = f"'{exc.filename}': " if exc.filename else ""
        print(f"compositor {args.command}: error: {what}{exc.strerror or exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
