"""``compositor bench``: the SSAO sample's speed, per technique x filter.

    compositor bench --sample cornell
    compositor bench --sample nave --techniques HemisphereMC,Crytek --filters NoFilter --json
    compositor bench --mesh model.glb --camera 0,1,5,0,1,0 --size 640x480 --frames 9
    compositor bench --sample cornell --json > before.json    # ... change something, then
    compositor bench --sample cornell --baseline before.json   # frame, base, ours / base

For every technique x filter: median per pass and per chain (the render
graph's timing mode: fenced wall clock on llvmpipe, GL queries on GPUs),
the wall-clock time of a whole finished frame (scene included), the fetch
floor of each pass (the same texture fetches with no arithmetic,
``shaders/Bench/FetchFloorFP.glsl``) and the ratio; the plain scene without
any compositor as the baseline. ``--json`` prints one record per technique x
filter (``technique``, ``filter``, ``chain_ms``, ``frame_ms``, ``passes``,
``fetch_floor_ms``, ``ratio``, and more) with the timing mode and renderer.

``--baseline FILE`` compares with frame times measured elsewhere (an earlier
``--json``, another machine's, or another renderer's figures written in that
shape, see :func:`compositor.bench.baseline.load_baseline`): each record gains
``baseline_frame_ms`` and ``vs_baseline`` (ours / theirs). The file must be
of the same scene and size. Without it nothing is compared.

The output is PF_BYTE_RGBA by default, as a window's framebuffer (what
OGRE's frame writes); ``--output-format PF_FLOAT32_RGBA`` times the float
output that ``render`` writes. A speed is a measurement, not a test: run
it on a quiet machine, and compare figures of one run.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from compositor.errors import UsageError
from compositor.commands._common import add_resource_arguments


def register(subparsers: argparse._SubParsersAction) -> None:
    from compositor.scene.args import add_scene_arguments

    p = subparsers.add_parser(
        "bench", help="time the SSAO techniques x filters against their fetch floors",
        description="Benchmark the SSAO sample: per technique x filter, pass and frame times "
                    "next to the fetch floor of each pass.")
    add_resource_arguments(p)
    add_scene_arguments(p)
    p.add_argument("--size", metavar="WxH", default="800x600", help="viewport size (800x600)")
    p.add_argument("--techniques", metavar="A,B", default=None,
                   help="techniques to run (default: all the scripts have)")
    p.add_argument("--filters", metavar="A,B", default=None,
                   help="filters to run (default: all the scripts have)")
    p.add_argument("--frames", type=int, default=5, metavar="N",
                   help="timed frames per chain, after 2 warm-up frames (default 5; medians)")
    p.add_argument("--set", metavar="NAME=VALUE", action="append", default=[], dest="sets",
                   help="override a material parameter in every chain (repeatable)")
    p.add_argument("--timing", choices=("auto", "query", "fenced"), default="auto",
                   help="how passes are timed (auto: fenced on software GL, query elsewhere)")
    p.add_argument("--output-format", default="PF_BYTE_RGBA", metavar="PF",
                   help="pixel format of the chain's output (default PF_BYTE_RGBA, a window's)")
    p.add_argument("--baseline", metavar="FILE", type=Path, default=None,
                   help="compare each frame with this bench --json report (same scene and "
                        "size): an earlier run, another machine's or another renderer's")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from compositor.commands._common import parse_sets, parse_size, resources_from_args
    from compositor.scene.args import scene_from_args
    from compositor.bench.baseline import check_baseline, load_baseline
    from compositor.bench.output import print_json
    from compositor.ssao.bench import compare, format_report, run_bench
    from compositor.ssao.chains import grid

    if args.frames < 1:
        raise UsageError("--frames must be at least 1")
    size = parse_size(args.size)
    sets = parse_sets(args.sets)
    args.resources = Path(args.resources) if args.resources else None
    args.location = [Path(p) for p in args.location]
    baseline = load_baseline(args.baseline) if args.baseline is not None else None
    res = resources_from_args(args)
    scene = scene_from_args(args)
    if baseline is not None:
        check_baseline(baseline, scene.name, size)      # before the work, not after
    with res:
        cells = grid(res.catalog, args.techniques, args.filters)
        progress = None if args.json or args.quiet else (lambda label: print(f"  {label} ...",
                                                               file=sys.stderr, flush=True))
        report = run_bench(res, scene, cells, size, frames=args.frames, sets=sets,
                           timing=args.timing, output_format=args.output_format,
                           progress=progress)
    if baseline is not None:
        compare(report, baseline)
    if args.json:
        print_json(report.as_json())
    else:
        print(format_report(report))
    return 0
