"""``compositor check [PATHS | --resources CFG]``: compile scripts, report.

Prints every error and warning as ``FILE:LINE:COL: error: MESSAGE`` with the
source line and a caret, then a summary; exit status 1 if there was any
error. Naming script files checks those files (their folder is the group, so
that imports and references resolve) and reports only their diagnostics.
Program sources and textures the definitions name are looked up as the graph
will look them up, so a missing one is reported at the line naming it. At
most ``--max-per-file`` diagnostics of a file and ``--max-total`` in all are
printed; the rest are counted.
"""
from __future__ import annotations

import argparse
import sys

from compositor.commands import _scripts
from compositor.errors import MAX_PER_FILE, MAX_TOTAL, ScriptError, format_capped
from compositor.library import link
from compositor.frontend.files import missing_files
from compositor.library.load import load_config


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "check", help="compile scripts and report errors (exit status 1 on any error)",
        description="Compile .material, .compositor, .program and .chain scripts and print "
                    "every error and warning as FILE:LINE:COL: error: MESSAGE.")
    _scripts.add_arguments(p)
    p.add_argument("-q", "--quiet", action="store_true", help="print errors only, no warnings")
    p.add_argument("--no-excerpt", action="store_true",
                   help="one line per diagnostic, without the source line and caret")
    p.add_argument("--max-per-file", type=int, default=MAX_PER_FILE, metavar="N",
                   help=f"print at most N diagnostics per file, count the rest (default "
                        f"{MAX_PER_FILE}; 0 prints all)")
    p.add_argument("--max-total", type=int, default=MAX_TOTAL, metavar="N",
                   help=f"print at most N diagnostics in all, count the rest (default "
                        f"{MAX_TOTAL}; 0 prints all)")
    p.add_argument("--no-file-check", action="store_true",
                   help="do not report program sources and textures missing from their "
                        "group (to study scripts whose media are not at hand)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    cfg = _scripts.resource_config(args)
    libs = load_config(cfg, cache=not args.no_cache)
    if not args.no_file_check:
        for name, missing in missing_files(libs, cfg.groups).items():
            lib = libs[name]
            lib.diagnostics = link.sort_diagnostics(lib.diagnostics + missing, lib.files)
    only = _scripts.selected_files(args)
    errors = warnings = scripts = 0
    out = sys.stdout
    printed: list[ScriptError] = []
    for lib in libs.values():
        scripts += len(lib.files) if only is None else len(only & set(lib.files))
        for d in lib.diagnostics:
            if only is not None and d.loc.file not in only:
                continue
            if d.severity == "error":
                errors += 1
            else:
                warnings += 1
                if args.quiet:
                    continue
            printed.append(d)
    per_file = args.max_per_file if args.max_per_file > 0 else None
    total = args.max_total if args.max_total > 0 else None
    for text in format_capped(printed, per_file, excerpt=not args.no_excerpt, total=total):
        print(text, file=out)
    counts = {k: sum(len(getattr(lib, k)) for lib in libs.values())
              for k in ("materials", "compositors", "programs", "chains")}
    groups = len(libs)
    print(f"checked {scripts} script{'s' if scripts != 1 else ''} in {groups} resource "
          f"group{'s' if groups != 1 else ''}: "
          + ", ".join(f"{n} {k}" for k, n in counts.items())
          + f"; {errors} error{'s' if errors != 1 else ''}, "
            f"{warnings} warning{'s' if warnings != 1 else ''}", file=out)
    return 1 if errors else 0
