"""``compositor stability``: every technique x filter, and issue 13's chains, on the
numerical extremes.

    compositor stability --quick                  the tests' sweep (about 25 cases, 64x48)
    compositor stability                          the full sweep (about 70 cases, 160x120)
    compositor stability --json > cases.json      one record per case and chain
    compositor stability --techniques Crytek --filters NoFilter --group crytek-scaling
    compositor stability --no-chains              the technique x filter cells only
    compositor stability --techniques GTAO --chain SSAO/GTAO/Temporal/EdgeAwareFilter/RatioOfSums

Besides the sample's technique x filter cells, the sweep runs the chains of
:data:`compositor.eval.stability_cases.CHAINS` (issue 13's ratio-of-sums and
temporal chains, the half-resolution edge-aware filter) unless
``--techniques``, ``--filters`` or ``--no-chains`` narrow it; ``--chain``
names others (repeatable). A chain with a history (a temporal accumulation)
runs several frames per case, a still camera and a moved one among them
(:mod:`compositor.eval.stability`).

Each case renders one frame of each chain it applies to and counts NaN,
Inf and values outside [0, 1] in the output (each must be 0), and, where a
reference is defined, the RMSE against the ray-traced reference, which must
stay within the case's bound (:mod:`compositor.eval.stability` says how the
bound is set). The exit status is 1 when any case fails.

``--json`` prints ``{"cases": [...], "viewport": ..., "failed": N}`` with one
record per case x chain: ``technique``, ``filter``, ``case``, ``nan``,
``inf``, ``out_of_range``, ``error`` (null where no reference is defined),
and ``group``, ``bound``, ``passed``, ``size``, ``reference``, ``note``,
``frames`` (frames rendered) and ``history`` (non-finite values in the
chain's history surfaces over those frames, which must be 0). A chain's
records name it (and the parameters it sets) in ``technique``, with an empty
``filter``.

``--scheduler ADDRESS`` (or ``$DASK_SCHEDULER_ADDRESS``) runs one task per
case on a Dask cluster; the records are judged here in case order, so they
are the same as in-process.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from compositor.commands._output import write_text
from compositor.commands._common import add_resource_arguments

EXTRAS = ("eval",)


def register(subparsers: argparse._SubParsersAction) -> None:
    from compositor.eval.cluster import add_scheduler_argument

    p = subparsers.add_parser(
        "stability", help="NaN/Inf/range and error growth of every technique x filter on "
                          "extreme cases",
        description="Sweep every SSAO technique x filter over numerical extremes (radius, "
                    "near/far, grazing angles, background, discontinuities, broken normals, "
                    "float16 G-buffer, sample counts, viewports, screen-space radius, "
                    "Crytek's sample scaling) and check each output.")
    add_resource_arguments(p)
    p.add_argument("--techniques", metavar="A,B", default=None,
                   help="SSAO techniques (default: all)")
    p.add_argument("--filters", metavar="A,B", default=None,
                   help="SSAO/Post filters (default: all)")
    p.add_argument("--chain", metavar="CHAIN", action="append", default=None,
                   help="also sweep this chain (a declared chain's name or compositors "
                        "separated by commas; repeatable; default: issue 13's chains, "
                        "unless --techniques or --filters is given)")
    p.add_argument("--no-chains", action="store_true",
                   help="sweep the technique x filter cells only")
    p.add_argument("--quick", action="store_true",
                   help="the extremes of every group only, at 64x48 (what the tests run)")
    p.add_argument("--group", metavar="G", action="append", default=None,
                   help="only the cases of this group (repeatable; see --list)")
    p.add_argument("--case", metavar="TEXT", action="append", default=None,
                   help="only the cases whose name contains TEXT (repeatable)")
    p.add_argument("--list", action="store_true", help="list the cases and exit")
    p.add_argument("--size", metavar="WxH", default=None,
                   help="viewport of the cases without their own size "
                        "(default 64x48 with --quick, else 160x120)")
    p.add_argument("--rays", metavar="N", type=int, default=None,
                   help="reference rays per pixel (default 64 with --quick, else 256)")
    p.add_argument("--max-bytes", metavar="MIB", type=float, default=None,
                   help="memory for the GL-maximum viewport cases (textures, read-back and "
                        "reference), MiB (default 48 with --quick, else 2048; capped at half "
                        "the free memory)")
    p.add_argument("--margin", metavar="E", type=float, default=None,
                   help="error margin above a case's allowance (default 0.1)")
    p.add_argument("--json", action="store_true", help="print the records as JSON")
    p.add_argument("-o", "--output", metavar="FILE.md", type=Path, default=None,
                   help="also write a Markdown summary per case and the full table")
    p.add_argument("--no-cache", action="store_true", help="bake references afresh")
    add_scheduler_argument(p)
    prog = p.add_mutually_exclusive_group()
    prog.add_argument("--progress", dest="progress", action="store_true", default=None,
                      help="one line per case on stderr (default: when stderr is a terminal)")
    prog.add_argument("--no-progress", dest="progress", action="store_false")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from compositor.commands._common import parse_names, parse_size, resources_from_args
    from compositor.errors import UsageError
    from compositor.eval.stability import (SweepSettings, format_table, markdown_summary,
                                           run_sweep)
    from compositor.eval.stability_cases import CHAINS, SweptChain, cases, select
    from compositor.ssao.choices import SampleChoices

    all_cases = cases()
    if args.group:
        groups = sorted({c.group for c in all_cases})
        unknown = [g for g in args.group if g not in groups]
        if unknown:
            raise UsageError(f"--group {unknown[0]}: no such group; groups: {', '.join(groups)}")
    for text in args.case or ():
        if not any(text.lower() in c.name.lower() for c in all_cases):
            raise UsageError(f"--case {text}: no case name contains it; cases: "
                             + ", ".join(c.name for c in all_cases))
    chosen = select(all_cases, quick=args.quick, names=args.case, groups=args.group)
    if not chosen and not args.list:
        raise UsageError("no case is selected by " + " ".join(
            [f"--case {t}" for t in args.case or ()] + [f"--group {g}" for g in args.group or ()]
            + (["--quick"] if args.quick else [])) + "; see --list")
    if args.output is not None:
        from compositor.commands._output import check
        check(args.output)
    if args.list:
        for c in chosen:
            print(f"{c.group:<15} {c.name:<40} {c.what}" + ("  [quick]" if c.quick else ""))
        return 0
    settings = SweepSettings.quick() if args.quick else SweepSettings.full()
    if args.size is not None:
        settings.size = parse_size(args.size)
    if args.rays is not None:
        if args.rays < 1:
            raise UsageError("--rays must be at least 1")
        settings.rays = args.rays
    if args.max_bytes is not None:
        if not 0 < args.max_bytes < float("inf"):
            raise UsageError("--max-bytes must be a positive number of MiB")
        settings.max_bytes = int(args.max_bytes * (1 << 20))
    if args.margin is not None:
        if not 0 <= args.margin < float("inf"):
            raise UsageError("--margin must be a finite number >= 0")
        settings.margin = args.margin
    settings.cache = not args.no_cache
    progress = sys.stderr.isatty() if args.progress is None else args.progress

    def log(text: str) -> None:
        print(text, file=sys.stderr, flush=True)

    from compositor.eval.cluster import open_runner
    from compositor.eval.worker import ResourceSpec

    res = resources_from_args(args)
    from compositor.commands._output import refuse_inputs, resource_files
    refuse_inputs(args.output, [res.config.path, *resource_files(res.groups.values())])
    with res:
        choices = SampleChoices.from_catalog(res.catalog)
        techniques = parse_names(args.techniques, "--techniques") or list(choices.techniques)
        filters = parse_names(args.filters, "--filters") or choices.picture_filters
        if args.no_chains:
            if args.chain:
                raise UsageError("--chain and --no-chains: give one of them")
            chains: list[SweptChain] = []
        elif args.chain:
            chains = [SweptChain(c) for c in args.chain]
        else:
            chains = [] if args.techniques or args.filters else list(CHAINS)
        for c in chains:
            res.chain(c.chain)           # an unknown chain is a usage error, before the sweep
        with open_runner(args.scheduler) as runner:
            result = run_sweep(res, chosen, techniques, filters, settings,
                               log=log if progress else None, runner=runner,
                               spec=ResourceSpec.from_args(args), progress=progress,
                               chains=chains)
    failed = result.failed
    if args.json:
        out = {"cases": [r.to_json() for r in result.records],
               "viewport": result.viewport.describe() if result.viewport else None,
               "size": list(settings.size), "rays": settings.rays,
               "margin": settings.margin, "failed": len(failed),
               "seconds": result.seconds}
        json.dump(out, sys.stdout, indent=1, allow_nan=False)
        print()
    elif not args.quiet:
        print(format_table(result.records))
        print()
        if result.viewport:
            print(result.viewport.describe())
    if args.output is not None:
        text = ["# Numerical stability", "",
                f"{len(result.records)} case x chain records, {len(failed)} failed; "
                f"{settings.size[0]}x{settings.size[1]}, reference {settings.rays} rays/px, "
                f"margin {settings.margin:g}; {result.seconds:.0f} s.", ""]
        if result.viewport:
            text += [result.viewport.describe(), ""]
        text += [markdown_summary(result, chosen), "", "```", format_table(result.records),
                 "```", ""]
        write_text(args.output, "\n".join(text))
    summary = (f"{len(result.records)} records, {len(failed)} failed "
               f"({result.seconds:.1f} s)")
    if not args.quiet:
        print(summary, file=sys.stderr if args.json else sys.stdout)
    for r in failed:
        what = f"{r.technique} / {r.filter}" if r.filter else r.technique
        print(f"FAILED: {r.case}: {what}: nan {r.nan}, inf {r.inf}, "
              f"out of range {r.out_of_range}, history {r.history}, error {r.error}, "
              f"bound {r.bound}"
              + (f" ({r.note})" if r.note else ""), file=sys.stderr)
    return 1 if failed else 0
