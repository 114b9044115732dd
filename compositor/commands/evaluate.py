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

``--scenes FILE`` evaluates every scene (and radius) of a scene set
(:mod:`compositor.eval.scene_set`: TOML, JSON or a samples.cfg) into one
report: a table per scene and radius, and the aggregate per technique x
filter (mean time and metrics, worst PSNR and where), whose means are what
``pareto.png`` plots (:mod:`compositor.eval.set_report`).

``--scheduler ADDRESS`` (or ``$DASK_SCHEDULER_ADDRESS``) runs the reference
tiles, the tuning and the renders on a Dask cluster
(:mod:`compositor.eval.scene_eval`); the report is the in-process one but
for the measured times, and ``settings.timed_on`` names the worker that
timed each scene's chains (all of one scene on one worker).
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
    from compositor.eval.cluster import add_scheduler_argument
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
    p.add_argument("--scenes", metavar="FILE", type=Path, default=None,
                   help="evaluate every scene of this scene set (TOML, JSON or samples.cfg; "
                        "see compositor.eval.scene_set) into one report, per scene and "
                        "aggregated")
    add_scheduler_argument(p)
    p.add_argument("--tile-rows", metavar="N", type=int, default=None,
                   help="rows per reference tile on a --scheduler (default: about 8 Mrays "
                        "a tile)")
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
    if args.screen_radius is not None:
        return RadiusSpec.screen(args.screen_radius)
    if args.radius is not None:
        return RadiusSpec.world(args.radius)
    from compositor.api import Resources
    from compositor.ssao.choices import sample_default

    # The sample's sample length, as the project's materials set it.
    return RadiusSpec.world(sample_default(Resources.from_cfg().catalog, WORLD_LENGTH))


def _check_sets(sets: list[tuple[str, Any]]) -> None:
    from compositor.eval.radius import RADIUS_PARAMS

    for name, _ in sets:
        if name.rpartition(":")[2] in RADIUS_PARAMS:
            raise UsageError(f"--set {name}: the radius is the reference's too; give it with "
                             f"--radius R or --screen-radius F")


def run(args: argparse.Namespace) -> int:
    from compositor.commands._common import (parse_names, parse_sets, parse_size,
                                             resources_from_args)
    from compositor.eval.cluster import open_runner
    from compositor.eval.evaluate import (chain_targets, check_sets, sample_targets,
                                          settable_names)
    from compositor.eval.report import markdown_table, write_report
    from compositor.eval.scene_eval import EvalOptions, TuneRequest, evaluate_cases
    from compositor.eval.worker import ResourceSpec
    from compositor.ssao.choices import SampleChoices

    check_replaceable(args.output, "report.json")
    size = parse_size(args.size)
    if args.rays < 1:
        raise UsageError("--rays must be at least 1")
    if args.frames < 1:
        raise UsageError("--frames must be at least 1")
    if args.tune_renders is not None and args.tune_renders < 1:
        raise UsageError("--tune-renders must be at least 1")
    if args.tile_rows is not None and args.tile_rows < 1:
        raise UsageError("--tile-rows must be at least 1")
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

    if args.scenes is not None and args.limit:
        raise UsageError("--limit scores one scene: give --sample or --mesh, not --scenes")
    cases = _cases(args, spec)
    res = resources_from_args(args)
    refuse_inputs_inside(args.output, [res.config.path, getattr(args, "mesh", None),
                                       args.scenes, *(c.scene.source or None for c in cases),
                                       *resource_files(res.groups.values())])
    with res:
        choices = SampleChoices.from_catalog(res.catalog)
        techniques = parse_names(args.techniques, "--techniques")
        if techniques is None:
            techniques = [] if args.chain else list(choices.techniques)
        asked = parse_names(args.filters, "--filters")
        filters = asked or choices.picture_filters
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
        tune = None
        if args.tune:
            from compositor.eval.tune import DEFAULT_BUDGET

            names = parse_names(args.tune_params, "--tune-params")
            tune = TuneRequest(args.tune, args.tune_filter,
                               tuple(names) if names is not None else None,
                               args.tune_renders or DEFAULT_BUDGET)
        opts = EvalOptions(size=size, rays=args.rays, falloff=args.falloff,
                           sets=tuple(sets), frames=args.frames, timing=args.timing,
                           space=args.space, cache=not args.no_cache,
                           tile_rows=args.tile_rows, tune=tune)
        with open_runner(args.scheduler) as runner:
            results = evaluate_cases(runner, ResourceSpec.from_args(args), res, cases,
                                     targets, opts,
                                     tune_target=tune_target[0] if tune_target else None,
                                     progress=progress, log=say if progress else None)
        limits = None
        if args.limit:
            from compositor.eval.evaluate import evaluate_images
            from compositor.eval.limit import render_limits

            # Rendered here, not on a worker: the limit is a bound to read the
            # techniques against, and its time is not compared with theirs.
            cr = results[0]
            say(f"the screen-space limit: {args.limit_rays} rays/px")
            rendered = render_limits(res, cr.case.scene, size, radius=spec,
                                     rays=args.limit_rays, thicknesses=thicknesses,
                                     timing=args.timing)
            limits = (rendered, evaluate_images(cr.reference.ao, rendered,
                                                scene=cr.case.name, radius=spec.value,
                                                rays=args.rays, space=args.space))
    for cr in results:
        for rec in cr.evaluation.records:
            say(f"  {cr.case.name}: {rec.label}: {rec.gpu_ms:.2f} ms, RMSE {rec.rmse:.4f}")
    if args.scenes is not None:
        return _write_set(args, results, size, spec)
    cr = results[0]
    scene, ref, tuned = cr.case.scene, cr.reference, cr.tuned
    records, images = list(cr.evaluation.records), cr.evaluation.results()
    limit_text = None
    lrecs: list = []
    technique_records = list(records)
    if limits is not None:
        from compositor.eval.limit import gap_markdown

        rendered, lrecs = limits
        limit_text = gap_markdown(records, lrecs)
        records += lrecs
        images += [(r.label, x.image) for r, x in zip(lrecs, rendered)]
    title = (f"SSAO error against run time: {scene.name}, {size[0]}x{size[1]}, "
             f"{spec.describe()}, {args.rays} rays")
    settings = _settings(args, scene, size, spec, ref)
    settings["timed_on"] = cr.timed_on
    # The report is made whole in a folder of its own, then swapped in: a
    # failure leaves the previous report as it was, not half of each.
    plot = None
    with replaced_folder(args.output) as folder:
        files = write_report(records, folder, reference=ref.ao, results=images,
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


def _cases(args: argparse.Namespace, spec) -> list:
    """The scene set of --scenes, or the one scene of --sample / --mesh."""
    from compositor.errors import SourceLoc
    from compositor.eval.scene_set import SceneCase, load_scene_set
    from compositor.scene.args import scene_from_args

    if args.scenes is not None:
        if args.sample is not None or args.mesh is not None or args.camera is not None:
            raise UsageError("--scenes gives the scenes and their cameras: leave out "
                             "--sample, --mesh and --camera")
        return load_scene_set(args.scenes, spec)
    scene = scene_from_args(args)
    return [SceneCase(scene.name, scene, spec, SourceLoc("<command line>"))]


def _write_set(args: argparse.Namespace, results, size, spec) -> int:
    from compositor.eval.set_report import aggregate, aggregate_markdown, write_set_report

    scenes = []
    for cr in results:
        s = _settings(args, cr.case.scene, size, cr.case.radius, cr.reference)
        s["timed_on"] = cr.timed_on
        scenes.append(s)
    settings = {"scene_set": str(args.scenes), "size": list(size), "rays": args.rays,
                "falloff": args.falloff, "frames": args.frames, "space": args.space,
                "sets": {k: v for k, v in (s.split("=", 1) for s in args.sets)},
                "scenes": scenes}
    machines = sorted({cr.timed_on for cr in results})
    how = ("## How this was measured\n\n"
           f"Each case's reference: ray-traced AO, {args.rays} rays per pixel, falloff "
           f"{args.falloff}, with the case's radius (given to the techniques as well). "
           f"Time: median of {args.frames} frames after a warm-up, summed over the chain's "
           "passes. Every chain of a case was timed in one run on one machine, in turns "
           "frame by frame, so the times of one case compare. "
           + (f"The cases were timed on {len(machines)} workers ({', '.join(machines)}); "
              "times of different cases may come from different machines, so compare "
              "techniques within a case, or by the aggregate, whose every mean is over the "
              "same cases and machines."
              if len(machines) > 1 or machines != ["in-process"] else
              "Every case was timed in this one process."))
    title = (f"SSAO error against run time: {len(results)} cases of {Path(args.scenes).name}, "
             f"{size[0]}x{size[1]}, {args.rays} rays")
    with replaced_folder(args.output) as folder:
        files = write_set_report(results, folder, metric=args.metric, title=title,
                                 settings=settings, how=how)
        if args.sweep:
            from compositor.eval.sweep import sweep_markdown, sweep_plot

            # The curves of the set: each setting's means over the cases.
            means = [a.as_record(size, args.rays) for a in
                     aggregate([r for cr in results for r in cr.evaluation.records])]
            files["sweep"] = sweep_plot(means, folder / "sweep.png",
                                        metric=args.metric if args.metric != "rmse" else "psnr",
                                        title=f"{title}: mean over the cases")
            text = files["markdown"].read_text(encoding="utf-8")
            files["markdown"].write_text(text.rstrip("\n") + "\n\n" + sweep_markdown(means)
                                         .replace("## Error against time: the sweep",
                                                  "## Error against time: the sweep, mean "
                                                  "over the cases"), encoding="utf-8")
    if getattr(args, "quiet", False):
        return 0
    print(aggregate_markdown(aggregate([r for cr in results for r in cr.evaluation.records]),
                             args.metric))
    for cr in results:
        if cr.tuned is not None:
            print(f"{cr.case.label}: {cr.tuned.summary()}")
    for key in ("json", "markdown", "pareto", "sheet", "sweep"):
        if key in files:
            print(f"wrote {args.output / files[key].name}")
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
           "chain's passes (G-buffer included)."
           + ("" if settings.get("timed_on", "in-process") == "in-process" else
              f" Every chain was timed on one Dask worker ({settings['timed_on']}), in "
              "turns, so the times compare with each other; the tuning's own default and "
              "best times come from its task, on whichever worker ran it."), "",
           "No occlusion found (accessibility 1 everywhere) would score "
           + ", ".join(f"{k.upper()} {v:.4f}" for k, v in settings["no_occlusion"].items())
           + ": the bar a technique has to clear.", ""]
    extra = "\n".join(how)
    if tuned is not None:
        extra += "\n" + tuned.markdown()
    path.write_text(text.rstrip("\n") + "\n\n" + extra + "\n", encoding="utf-8")
