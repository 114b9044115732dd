"""``compositor dump [PATHS | --resources CFG] [--json]``: print definitions.

``--json`` prints every definition with the field names of OGRE's own model
dump (see :mod:`compositor.library.dump` for where ours differs by design);
without it, a short outline. Diagnostics are part of the JSON; the exit
status is 0 unless the scripts cannot be read at all.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from compositor.commands import _scripts
from compositor.library.dump import dump_libraries, outline
from compositor.commands._output import check, refuse_inputs, resource_files, write_text


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "dump", help="print the compiled definitions (--json: OGRE's model field names)",
        description="Compile scripts and print their definitions.")
    _scripts.add_arguments(p)
    p.add_argument("--json", action="store_true",
                   help="JSON with the field names of OGRE's model dump")
    p.add_argument("-o", "--output", type=Path, metavar="FILE",
                   help="write to FILE instead of standard output")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.output is not None:
        check(args.output)
        config = _scripts.resource_config(args)
        refuse_inputs(args.output, [*args.paths, config.path,
                                    *resource_files(config.groups.values())])
    libs = list(_scripts.load(args).values())
    text = json.dumps(dump_libraries(libs), indent=1) if args.json else outline(libs)
    if args.output is not None:
        write_text(args.output, text + "\n")
    else:
        sys.stdout.write(text + "\n")
    return 0
