"""``compositor reference``: bake the ray-traced ground-truth AO of a scene.

    compositor reference [--sample NAME | --mesh FILE] [--camera ...] [--size WxH]
        --radius R [--rays N] [--falloff none|linear|quadratic] -o ref.npy|ref.png

The scene options are the shared ones of :mod:`compositor.scene.args`
(default ``--sample cornell``; ``--camera`` replaces the scene's camera).
Writes the reference as float32 H x W (``.npy``, NaN where no geometry).
With ``-o NAME.png`` it writes an 8-bit preview there and the float32 data
beside it as ``NAME.npy``. Bakes are cached (see :mod:`compositor.eval.cache`);
``--no-cache`` bakes afresh and stores nothing.

``--scheduler ADDRESS`` (or ``$DASK_SCHEDULER_ADDRESS``) bakes the image as
bands of rows (``--tile-rows N``; default about 8 Mrays a band) on a Dask
cluster (:mod:`compositor.eval.tiles`): the same image, bit for bit, as
in-process, and the same cache entry.
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

from compositor.commands._common import size_type
from compositor.errors import UsageError
from compositor.eval.reference import DEFAULT_RAYS, FALLOFFS, bake_reference
from compositor.scene.args import add_scene_arguments, scene_from_args
from compositor.commands._output import check, refuse_inputs
from compositor.eval.cluster import add_scheduler_argument, open_runner, scheduler_address

EXTRAS = ("eval",)


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "reference", help="bake ray-traced reference AO (float32 .npy, NaN = background)",
        description="Bake the ray-traced ground-truth AO of a scene: AO(p) = 1/pi * "
        "integral over the hemisphere of V(p,w) max(n.w,0) dw, V = 1 when nothing is hit "
        "within the radius. Writes float32 H x W (NaN = no geometry); with -o NAME.png also "
        "an 8-bit preview. Bakes are cached.")
    add_scene_arguments(p, default_sample="cornell")
    p.add_argument("--size", metavar="WxH", type=size_type, default=(800, 600),
                   help="image size (default 800x600)")
    p.add_argument("--radius", metavar="R", type=float, default=None,
                   help="radius of influence, scene units (inf: unlimited; default: the SSAO "
                        "sample's cSampleLengthWorldSpace, as evaluate)")
    p.add_argument("--rays", metavar="N", type=int, default=DEFAULT_RAYS,
                   help=f"rays per pixel (default {DEFAULT_RAYS})")
    p.add_argument("--falloff", choices=FALLOFFS, default="none",
                   help="distance falloff of occlusion (default none)")
    p.add_argument("--seed", type=int, default=0, help="sampling seed (default 0)")
    p.add_argument("--threads", type=int, default=None, help="threads (default: all cores)")
    p.add_argument("--no-cache", action="store_true", help="bake afresh, store nothing")
    add_scheduler_argument(p)
    p.add_argument("--tile-rows", metavar="N", type=int, default=None,
                   help="rows per tile when baking in tiles (default: about 8 Mrays a tile; "
                        "tiles are used on a --scheduler, or in-process when this is given)")
    prog = p.add_mutually_exclusive_group()
    prog.add_argument("--progress", dest="progress", action="store_true", default=None,
                      help="progress bar on stderr (default: when stderr is a terminal)")
    prog.add_argument("--no-progress", dest="progress", action="store_false")
    p.add_argument("-o", "--output", metavar="FILE", required=True,
                   help="output .npy (float32) or .png (preview, plus the .npy beside it)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    out = check(args.output, (".npy", ".png"))
    suffix = out.suffix.lower()
    npy = out.with_suffix(".npy")
    if args.tile_rows is not None and args.tile_rows < 1:
        raise UsageError("--tile-rows must be at least 1")
    refuse_inputs(out, [args.mesh])
    refuse_inputs(npy, [args.mesh])
    scene = scene_from_args(args)
    if args.radius is None:
        from compositor.eval.radius import WORLD_LENGTH
        from compositor.api import Resources
        from compositor.ssao.choices import sample_default

        # The sample's sample length, as its materials set it.
        args.radius = float(sample_default(Resources.from_cfg().catalog, WORLD_LENGTH))
    if scheduler_address(args.scheduler) is None and args.tile_rows is None:
        result = bake_reference(scene, args.size, args.radius, args.rays,
                                falloff=args.falloff, seed=args.seed,
                                threads=args.threads, progress=args.progress,
                                cache=not args.no_cache)
    else:
        from compositor.eval.tiles import bake_tiled

        with open_runner(args.scheduler) as runner:
            result = bake_tiled(runner, scene, args.size, args.radius, args.rays,
                                falloff=args.falloff, seed=args.seed,
                                cache=not args.no_cache, rows=args.tile_rows,
                                progress=args.progress)
    from compositor.cachedir import atomic_write
    atomic_write(npy, lambda f: np.save(f, result.ao, allow_pickle=False), output=True)
    written = [npy]
    if suffix == ".png":
        from compositor.eval.images import save_preview

        written.insert(0, save_preview(out, result.ao, scene.background))
    w, h = result.size
    pixels = int(result.mask.sum())
    how = ("from the cache" if result.cached else
           f"{result.rays_cast / 1e6:.1f} Mrays in {result.seconds:.2f} s")
    if "tiles" in result.info:
        how += f", {result.info['tiles']} tiles ({result.info['tiles_from_cache']} cached)"
    if args.quiet:
        return 0
    print(f"reference AO of '{scene.name}': {w}x{h}, {args.rays} rays/px, radius "
          f"{args.radius:g}, falloff {args.falloff}: {pixels} pixels with geometry, {how}")
    if result.cache_error:
        print(f"note: {result.cache_error}", file=sys.stderr)
    for path in written:
        print(f"wrote {path}")
    return 0

