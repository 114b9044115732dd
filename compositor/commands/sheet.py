"""``compositor sheet``: every SSAO technique x filter in one labelled image.

    compositor sheet --sample cornell -o sheet.png
    compositor sheet --sample nave --size 400x300 --filters NoFilter,CrossBilateralFilter \\
        --reference --rays 256 -o nave.png
    compositor sheet --mesh model.glb --camera 0,1,5,0,1,0 --modulate -o lit.png

One row per technique, one column per filter (the seed's Figures 3 and 4),
each cell the chain's output at ``--size`` (default 320x240 per cell).
``--modulate`` shows the lit scene darkened by the accessibility;
``--set NAME=VALUE`` overrides a parameter in every chain; ``--reference``
adds the ray-traced reference as a last column (baked with ``--radius``,
default the world-space sample length, and ``--rays``; the bake cache makes
it cheap the second time).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from compositor.errors import UsageError
from compositor.commands._output import check, refuse_inputs, resource_files
from compositor.commands._common import add_resource_arguments


def register(subparsers: argparse._SubParsersAction) -> None:
    from compositor.scene.args import add_scene_arguments

    p = subparsers.add_parser(
        "sheet", help="every SSAO technique x filter in one labelled image",
        description="Render every SSAO technique x filter of the sample on a scene and lay "
                    "them out in one labelled contact sheet (PNG).")
    add_resource_arguments(p)
    add_scene_arguments(p)
    p.add_argument("--size", metavar="WxH", default="320x240",
                   help="size of each cell (default 320x240)")
    p.add_argument("--techniques", metavar="A,B", default=None,
                   help="rows: techniques (default: all the scripts have)")
    p.add_argument("--filters", metavar="A,B", default=None,
                   help="columns: filters (default: all the scripts have)")
    p.add_argument("--modulate", action="store_true",
                   help="show the lit scene darkened by the accessibility")
    p.add_argument("--set", metavar="NAME=VALUE", action="append", default=[], dest="sets",
                   help="override a material parameter in every chain (repeatable)")
    p.add_argument("--reference", action="store_true",
                   help="add the ray-traced reference AO as a last column")
    p.add_argument("--radius", type=float, default=None, metavar="R",
                   help="reference radius (default: the materials' cSampleLengthWorldSpace)")
    p.add_argument("--rays", type=int, default=256, metavar="N",
                   help="reference rays per pixel (default 256)")
    p.add_argument("-o", "--output", metavar="FILE", type=Path, required=True,
                   help="the sheet, .png")
    prog = p.add_mutually_exclusive_group()
    prog.add_argument("--progress", dest="progress", action="store_true", default=None,
                      help="one line per chain on stderr (default: when stderr is a terminal)")
    prog.add_argument("--no-progress", dest="progress", action="store_false")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from PIL import Image

    from compositor.commands._common import parse_sets, parse_size, resources_from_args
    from compositor.scene.args import scene_from_args
    from compositor.ssao.chains import grid
    from compositor.ssao.sheet import REFERENCE, make_sheet, reference_radius

    check(args.output, (".png",))
    if args.reference:
        from compositor.extras import require

        require("sheet --reference", "eval")
    if args.rays < 1:
        raise UsageError("--rays must be at least 1")
    size = parse_size(args.size)
    sets = parse_sets(args.sets)
    args.resources = Path(args.resources) if args.resources else None
    args.location = [Path(p) for p in args.location]
    res = resources_from_args(args)
    refuse_inputs(args.output, [res.config.path, getattr(args, "mesh", None),
                                *resource_files(res.groups.values())])
    scene = scene_from_args(args)
    title = f"{scene.name}  {size[0]}x{size[1]} per cell" + (
        "  " + " ".join(f"{n}={v}" for n, v in sets) if sets else "")
    progress = sys.stderr.isatty() if args.progress is None else args.progress
    with res:
        cells = grid(res.catalog, args.techniques, args.filters, args.modulate,
                     pictures=True)
        say = ((lambda label: print(f"  {label} ...", file=sys.stderr, flush=True))
               if progress else None)
        reference = None
        if args.reference:
            from compositor.eval.reference import bake_reference

            radius = (args.radius if args.radius is not None
                      else reference_radius(res.catalog, sets))
            if not (radius > 0.0):
                raise UsageError(f"--radius must be positive, got {radius}")
            if say:
                say(REFERENCE)
            reference = bake_reference(scene, size, radius, args.rays, progress=None).ao
        sheet = make_sheet(res, scene, cells, size, sets=sets, reference=reference,
                           title=title, progress=say)
    from compositor.cachedir import atomic_write
    img = Image.fromarray(sheet.image)
    atomic_write(args.output, lambda f: img.save(f, format="PNG"), output=True)
    h, w = sheet.image.shape[:2]
    if not args.quiet:
        print(f"wrote {args.output} ({w}x{h}: {len(sheet.techniques)} techniques x "
          f"{len(sheet.columns)} columns)")
    return 0
