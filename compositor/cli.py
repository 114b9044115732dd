"""The ``compositor`` command: one entry point, thin.

Each subcommand lives in ``compositor/commands/<name>.py`` with
``register(subparsers)`` (adds its parser, sets ``func``). User errors
(:class:`CompositorError`) print as one clear message and exit with status 1
(2 for usage errors); a traceback means a bug in this program.

A module may set ``EXTRAS = ("eval", ...)``: the optional extras it needs,
checked before it runs (:mod:`compositor.extras`). Every subcommand takes
``-q/--quiet``: no progress, notes or "wrote" lines, only the result asked
for and the errors.
"""
from __future__ import annotations

import argparse
import importlib
import os
import re
import sys

from compositor.errors import CompositorError, ScriptErrors, UsageError, format_capped
from compositor.extras import MissingExtra, missing_extra, require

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


#: A comma list of numbers with a leading minus (``-3,7,0.5``, ``-1e-3``): a value,
#: though argparse takes anything but a lone negative number for an option.
_NUMBER_LIST = re.compile(
    r"-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?(,\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)*$")


def version() -> str:
    """The installed distribution's version (the source tree's when not installed)."""
    from importlib import metadata

    try:
        return metadata.version("ogre-compositor")
    except metadata.PackageNotFoundError:
        return "unknown (not installed)"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="compositor",
        description="OGRE-style compositor scripts: check, dump, render, evaluate SSAO.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMANDS:
        module = importlib.import_module(f"compositor.commands.{name}")
        module.register(sub)
        try:
            sub.choices[name].add_argument(
                "-q", "--quiet", action="store_true",
                help="no progress or notes: only the result asked for, and errors")
        except argparse.ArgumentError:
            pass                # the command has its own (check: errors only)
    return parser


def join_number_lists(argv: list[str]) -> list[str]:
    """``--camera -3,7,0.5`` -> ``--camera=-3,7,0.5``, so that a value with a leading
    minus is taken as the option's value rather than as an unknown option."""
    out: list[str] = []
    for token in argv:
        if (out and out[-1].startswith("-") and "=" not in out[-1] and out[-1] != "--"
                and _NUMBER_LIST.match(token) and "," in token):
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(join_number_lists(sys.argv[1:] if argv is None else list(argv)))
    if getattr(args, "quiet", False) and getattr(args, "progress", None) is None:
        args.progress = False
    try:
        module = sys.modules[f"compositor.commands.{args.command}"]
        require(args.command, *getattr(module, "EXTRAS", ()))
        return int(args.func(args) or 0)
    except MissingExtra as exc:
        print(str(exc), file=sys.stderr)
        return 1
    except ModuleNotFoundError as exc:
        extra = missing_extra(args.command, exc)
        if extra is None:
            raise
        print(str(extra), file=sys.stderr)
        return 1
    except BrokenPipeError:
        # The reader went away (``compositor dump --json | head``): stop quietly,
        # with the status of a process ended by SIGPIPE, and keep the interpreter
        # from failing again when it flushes stdout at exit.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + 13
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
