"""``compositor evaluate``: every technique x filter's error against ray-traced AO, and its time.

    compositor evaluate --sample cornell -o report/
    compositor evaluate --sample nave --techniques HemisphereMC,HorizonBased \\
        --filters NoFilter,CrossBilateralFilter --size 800x600 --rays 512 -o report/
    compositor evaluate --mesh model.glb --camera 0,1,5,0,1,0 --chain MyAO -o report/
    compositor evaluate --sample cornell --techniques Crytek --tune Crytek -o report/

For each SSAO technique x filter (default: all that the scripts hold) and
each ``--chain`` (any chain; its output's red channel is taken as AO), the
median GPU ms per frame (``--frames`` timed frames after a warm-up, in the
render graph's timing mode) and RMSE, MAE, PSNR, SSIM and FLIP against the
reference baked with the same camera, size and radius, written to the
output folder as ``report.json``, ``report.md``, ``pareto.png`` and
``sheet.png`` (reference, each result, its error heat map).

The radius: ``--radius R`` (default: the OGRE sample's world-space sample
length, 2) is given to every technique as ``cSampleLengthWorldSpace`` (with
``cSampleInScreenspace`` 0) and to the baker as its radius of influence;
``--screen-radius F`` gives the techniques ``cSampleInScreenspace`` 1 and
``cSampleLengthScreenSpace`` F, and the baker the same per-pixel radius
``F * 2 z tan(fovy/2)`` (:mod:`compositor.eval.radius`). Chains without these
uniforms are compared against the same reference as they are.

``--tune TECHNIQUE`` then searches that technique's parameters (with
``--tune-filter``) for the least MSE against the reference
(:mod:`compositor.eval.tune`), prints the default's and the best settings'
time and error, and adds both to the report (the best as
``TECHNIQUE (tuned)``).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from compositor.commands._output import (check_replaceable, refuse_inputs_inside,
                                         replaced_folder, resource_files)
from compositor.errors import UsageError
from compositor.commands._common import add_resource_arguments

EXTRAS = ("eval",)

DEFAULT_SIZE = "400x300"
DEFAULT_RAYS = 256


def register(subparsers: argparse._SubParsersAction) -> None:
    from compositor.eval.evaluate import DEFAULT_FRAMES
    from compositor.eval.reference import FALLOFFS
    from compositor.scene.args import add_scene_arguments

    p = subparsers.add_parser(
        "evaluate", help="error against ray-traced AO and GPU time of every technique x filter",
        description="Render every SSAO technique x filter (or any --chain), time it, and "
                    "measure it against the ray-traced reference AO baked with the same "
                    "camera, size and radius: report.json, report.md, pareto.png, sheet.png.")
    add_resource_arguments(p)
    add_scene_arguments(p, default_sample="cornell")
    p.add_argument("--techniques", metavar="A,B", default=None,
                   help="SSAO techniques (default: all; none when --chain is given)")
    p.add_argument("--filters", metavar="A,B", default=None,
                   help="SSAO/Post filters (default: all)")
    p.add_argument("--chain", metavar="NAME", action="append", default=[],
                   help="also evaluate this chain (a script chain's name or A,B,C); its "
                        "output's red channel is the AO (repeatable)")
    p.add_argument("--size", metavar="WxH", default=DEFAULT_SIZE,
                   help=f"viewport and reference size (default {DEFAULT_SIZE})")
    p.add_argument("--rays", metavar="N", type=int, default=DEFAULT_RAYS,
                   help=f"reference rays per pixel (default {DEFAULT_RAYS})")
    radius = p.add_mutually_exclusive_group()
    radius.add_argument("--radius", metavar="R", type=float, default=None,
                        help="radius of influence in scene units, for the techniques and "
                             "the reference (default: the sample's 2)")
    radius.add_argument("--screen-radius", metavar="F", type=float, default=None,
                        help="radius as a fraction of the screen height at each pixel's "
                             "depth (techniques in screen-space mode)")
    p.add_argument("--falloff", choices=FALLOFFS, default="none",
                   help="the reference's distance falloff (default none: binary visibility "
                        "within r; the point-sampling techniques estimate 'linear')")
    p.add_argument("--set", metavar="NAME=VALUE", action="append", default=[], dest="sets",
                   help="override a parameter wherever a chain has it (repeatable)")
    p.add_argument("--frames", metavar="N", type=int, default=DEFAULT_FRAMES,
                   help=f"timed frames per chain, after one warm-up (default {DEFAULT_FRAMES})")
    p.add_argument("--timing", choices=("auto", "query", "fenced", "off"), default="auto",
                   help="how passes are timed (auto: fenced on software GL)")
    p.add_argument("--metric", choices=("rmse", "mae", "psnr", "ssim", "flip"),
                   default="rmse", help="the error of the Pareto plot and front (default rmse)")
    p.add_argument("--space", choices=("linear", "display"), default="linear",
                   help="compare AO values as they are (linear, default) or sRGB-encoded")
    tune = p.add_argument_group("tuning")
    tune.add_argument("--tune", metavar="TECHNIQUE", default=None,
                      help="search this technique's parameters for the least MSE")
    tune.add_argument("--tune-filter", metavar="FILTER", default=None,
                      help="the filter it is tuned with (default: the first of --filters, "
                           "else CrossBilateralFilter)")
    tune.add_argument("--tune-params", metavar="A,B", default=None,
                      help="the uniforms to tune (default: the technique's shape parameters "
                           "of the OGRE sample)")
    tune.add_argument("--tune-renders", metavar="N", type=int, default=None,
                      help="most renders the search may make (default 60)")
    sweep = p.add_argument_group("error against time")
    sweep.add_argument("--sweep", action="store_true",
                       help="each technique over its cost settings (sample counts, slices x "
                            "steps) with one filter instead of the technique x filter grid; "
                            "sweep.png draws the curves (with --limit, the limit as lines)")
    sweep.add_argument("--sweep-filter", metavar="FILTER", default="EdgeAwareFilter",
                       help="the filter of the sweep (default EdgeAwareFilter)")
    limit = p.add_argument_group("screen-space limit")
    limit.add_argument("--limit", action="store_true",
                       help="also score the screen-space limit (rays marched against the "
                            "G-buffer, constant thickness) and each technique's gap to it")
    limit.add_argument("--limit-rays", metavar="N", type=int, default=128,
                       help="the limit's rays per pixel (default 128)")
    limit.add_argument("--limit-thickness", metavar="A,B", default=None,
                       help="thicknesses as fractions of r, inf = infinite "
                            "(default 1,0.5,0.25,inf)")
    p.add_argument("--no-cache", action="store_true", help="bake the reference afresh")
    prog = p.add_mutually_exclusive_group()
    prog.add_argument("--progress", dest="progress", action="store_true", default=None,
                      help="progress on stderr (default: when stderr is a terminal)")
    prog.add_argument("--no-progress", dest="progress", action="store_false")
    p.add_argument("-o", "--output", metavar="DIR", type=Path, required=True,
                   help="report folder (made if needed)")
    p.set_defaults(func=run)


def radius_from_args(args: argparse.Namespace):
    """The :class:`~compositor.eval.radius.RadiusSpec` of --radius / --screen-radius."""
    from compositor.eval.radius import RadiusSpec, WORLD_LENGTH
    from compositor.ssao.sample import SPECS

    if args.screen_radius is not None:
        return RadiusSpec.screen(args.screen_radius)
    if args.radius is not None:
        return RadiusSpec.world(args.radius)
    return RadiusSpec.world(SPECS[WORLD_LENGTH].default_uniform)


def _check_sets(sets: list[tuple[str, Any]]) -> None:
    from compositor.eval.radius import RADIUS_PARAMS

    for name, _ in sets:
        if name.rpartition(":")[2] in RADIUS_PARAMS:
            raise UsageError(f"--set {name}: the radius is the reference's too; give it with "
                             f"--radius R or --screen-radius F")


def run(args: argparse.Namespace) -> int:
    from compositor.commands._common import (parse_names, parse_sets, parse_size,
                                             resources_from_args)
    from compositor.eval.evaluate import (Rendered, Target, chain_targets, check_sets,
                                          evaluate_targets, sample_targets, settable_names)
    from compositor.eval.radius import bake_matching_reference
    from compositor.eval.report import markdown_table, write_report
    from compositor.scene.args import scene_from_args
    from compositor.ssao.sample import SampleChoices

    check_replaceable(args.output, "report.json")
    size = parse_size(args.size)
    if args.rays < 1:
        raise UsageError("--rays must be at least 1")
    if args.frames < 1:
        raise UsageError("--frames must be at least 1")
    if args.tune_renders is not None and args.tune_renders < 1:
        raise UsageError("--tune-renders must be at least 1")
    spec = radius_from_args(args)
    if args.limit and args.limit_rays < 1:
        raise UsageError("--limit-rays must be at least 1")
    if args.limit:
        from compositor.eval.limit import parse_thicknesses

        thicknesses = parse_thicknesses(args.limit_thickness)
    sets = parse_sets(args.sets)
    _check_sets(sets)
    progress = sys.stderr.isatty() if args.progress is None else args.progress

    def say(text: str) -> None:
        if progress:
            print(text, file=sys.stderr, flush=True)

    res = resources_from_args(args)
    refuse_inputs_inside(args.output, [res.config.path, getattr(args, "mesh", None),
                                       *resource_files(res.groups.values())])
    scene = scene_from_args(args)
    with res:
        choices = SampleChoices.from_catalog(res.catalog)
        techniques = parse_names(args.techniques, "--techniques")
        if techniques is None:
            techniques = [] if args.chain else list(choices.techniques)
        asked = parse_names(args.filters, "--filters")
        filters = asked or list(choices.filters)
        if args.tune_filter is None:
            # Tuned with a filter the user did not ask for, the tuned row would not
            # compare with the rows beside it.
            args.tune_filter = asked[0] if asked else "CrossBilateralFilter"
        if args.sweep:
            from compositor.eval.sweep import sweep_targets

            targets = (sweep_targets(res.catalog, techniques, args.sweep_filter)
                       if techniques else [])
        else:
            targets = (sample_targets(res.catalog, techniques, filters) if techniques else [])
        targets += chain_targets(args.chain)
        if not targets and not args.tune:
            raise UsageError("nothing to evaluate: give --techniques or --chain")
        # Every chain must build, and every --set name exist, before the bake.
        tune_target = (sample_targets(res.catalog, [args.tune], [args.tune_filter])
                       if args.tune else [])
        plans = [res.plan(t.chain, size) for t in targets + tune_target]
        if sets:
            check_sets(sets, [settable_names(p) for p in plans])
        say(f"baking the reference: {scene.name}, {size[0]}x{size[1]}, {args.rays} rays/px, "
            f"{spec.describe()}")
        ref = bake_matching_reference(scene, size, spec, args.rays, falloff=args.falloff,
                                      progress=progress, cache=not args.no_cache)

        tuned = None
        if args.tune:
            from compositor.eval.tune import DEFAULT_BUDGET, tune_technique

            say(f"tuning {args.tune} / {args.tune_filter}")
            tuned = tune_technique(res, scene, ref.ao, args.tune, args.tune_filter, size,
                                   radius=spec, sets=sets, names=parse_names(args.tune_params, "--tune-params"),
                                   budget=args.tune_renders or DEFAULT_BUDGET,
                                   frames=args.frames, timing=args.timing,
                                   log=say if progress else None)
            # The best settings are one more chain of the evaluation, timed in
            # the same round-robin as the others, so its time compares.
            t = tune_target[0]
            targets.append(Target(f"{args.tune} (tuned)", args.tune_filter, t.chain,
                                  settings=tuple(tuned.search.best.items())))

        def on_result(r: Rendered, rec) -> None:
            say(f"  {rec.label}: {rec.gpu_ms:.2f} ms, RMSE {rec.rmse:.4f}")

        ev = evaluate_targets(res, scene, targets, ref.ao, size=size, radius=spec,
                              rays=args.rays, scene_name=scene.name, sets=sets,
                              frames=args.frames, timing=args.timing, space=args.space,
                              on_result=on_result)
        records, results = list(ev.records), ev.results()
        limit_text = None
        lrecs: list = []
        technique_records = list(records)
        if args.limit:
            from compositor.eval.evaluate import evaluate_images
            from compositor.eval.limit import gap_markdown, render_limits

            say(f"the screen-space limit: {args.limit_rays} rays/px")
            limits = render_limits(res, scene, size, radius=spec, rays=args.limit_rays,
                                   thicknesses=thicknesses, timing=args.timing)
            lrecs = evaluate_images(ref.ao, limits, scene=scene.name, radius=spec.value,
                                    rays=args.rays, space=args.space)
            limit_text = gap_markdown(records, lrecs)
            records += lrecs
            results += [(r.label, x.image) for r, x in zip(lrecs, limits)]
    title = (f"SSAO error against run time: {scene.name}, {size[0]}x{size[1]}, "
             f"{spec.describe()}, {args.rays} rays")
    settings = _settings(args, scene, size, spec, ref)
    # The report is made whole in a folder of its own, then swapped in: a
    # failure leaves the previous report as it was, not half of each.
    plot = None
    with replaced_folder(args.output) as folder:
        files = write_report(records, folder, reference=ref.ao, results=results,
                             metric=args.metric, title=title)
        _augment_json(files.json, settings, tuned)
        _augment_markdown(files.markdown, settings, tuned)
        if limit_text:
            text = files.markdown.read_text(encoding="utf-8")
            files.markdown.write_text(text.rstrip("\n") + "\n\n" + limit_text,
                                      encoding="utf-8")
        if args.sweep:
            from compositor.eval.limit import thickness_label
            from compositor.eval.sweep import sweep_markdown, sweep_plot

            lines = [r for r in lrecs if r.filter != thickness_label(0.0)]
            plot = sweep_plot(technique_records, folder / "sweep.png",
                              metric=args.metric if args.metric != "rmse" else "psnr",
                              limits=lines, title=title)
            text = files.markdown.read_text(encoding="utf-8")
            files.markdown.write_text(text.rstrip("\n") + "\n\n"
                                      + sweep_markdown(technique_records, lines),
                                      encoding="utf-8")
    if args.quiet:
        return 0
    print(markdown_table(records, args.metric))
    if limit_text:
        print(limit_text)
    if tuned is not None:
        print(tuned.summary())
    for path in (files.json, files.markdown, files.pareto, files.sheet, plot):
        if path is not None:
            print(f"wrote {args.output / path.name}")
    return 0


def _baseline(ref, space: str) -> dict[str, float]:
    """The metrics of "no occlusion found" (accessibility 1 everywhere): the
    score a technique must beat to have found any occlusion at all."""
    import numpy as np

    from compositor.eval.metrics import compare

    m = compare(np.ones_like(ref.ao, dtype=np.float32), ref.ao, space=space)
    return {"rmse": m.rmse, "mae": m.mae, "psnr": m.psnr, "ssim": m.ssim, "flip": m.flip}


def _settings(args: argparse.Namespace, scene, size, spec, ref) -> dict[str, Any]:
    cam = scene.camera
    return {
        "scene": scene.name, "source": scene.source, "size": list(size),
        "radius_mode": spec.mode, "radius": spec.value, "radius_meaning": spec.describe(),
        "rays": args.rays, "falloff": args.falloff, "frames": args.frames,
        "space": args.space, "sets": {k: v for k, v in (s.split("=", 1) for s in args.sets)},
        "camera": {"position": list(cam.position), "target": list(cam.target),
                   "up": list(cam.up), "fovy": cam.fovy, "near": cam.near, "far": cam.far},
        "reference": {"cached": ref.cached, "seconds": ref.seconds, "key": ref.key,
                      "pixels": int(ref.mask.sum())},
        "no_occlusion": _baseline(ref, args.space),
    }


def _augment_json(path: Path, settings: dict[str, Any], tuned) -> None:
    """Add the evaluation's settings and the tuning to report.json (readers of
    the records ignore keys they do not know)."""
    from compositor.eval.records import _finite_or_none

    data = json.loads(path.read_text(encoding="utf-8"))
    data["settings"] = settings
    if tuned is not None:
        data["tune"] = tuned.to_json()
    path.write_text(json.dumps(_finite_or_none(data), indent=2, allow_nan=False) + "\n",
                    encoding="utf-8")


def _augment_markdown(path: Path, settings: dict[str, Any], tuned) -> None:
    text = path.read_text(encoding="utf-8")
    how = ["## How this was measured", "",
           f"Reference: ray-traced AO, {settings['rays']} rays per pixel, "
           f"{settings['radius_meaning']}, falloff {settings['falloff']}, at the primary hits "
           f"of the G-buffer's camera and pixels. Each technique is given the same radius "
           + ("(cSampleInScreenspace 0, cSampleLengthWorldSpace = r); "
              if settings["radius_mode"] == "world" else
              "(cSampleInScreenspace 1, cSampleLengthScreenSpace = the fraction); ")
           + "CreaseShading and UnsharpMask have no radius and keep their own scale. "
           f"Time: median of {settings['frames']} frames after a warm-up, summed over the "
           "chain's passes (G-buffer included).", "",
           "No occlusion found (accessibility 1 everywhere) would score "
           + ", ".join(f"{k.upper()} {v:.4f}" for k, v in settings["no_occlusion"].items())
           + ": the bar a technique has to clear.", ""]
    extra = "\n".join(how)
    if tuned is not None:
        extra += "\n" + tuned.markdown()
    path.write_text(text.rstrip("\n") + "\n\n" + extra + "\n", encoding="utf-8")
