"""``compositor view``: the interactive browser of chains (a glfw window).

    compositor view                                   # the SSAO sample on the Cornell box
    compositor view --location my_scripts --chain MyChain   # a user's own chain, its sliders
    compositor view --sample nave --technique Crytek --filter CrossBilateralFilter
    compositor view --mesh model.glb --camera 0,1,5,0,1,0,45
    compositor view --chain "SSAO/GBuffer,SSAO/ShowNormals"
    compositor view --frames 10 --screenshot out.png  # scripted: 10 frames, save, exit

The window runs the same render graph as ``compositor render``; keys, the
parameter panel and hot reload are described in ``docs/viewer.md`` (F1 in
the window lists the keys). Needs a display: on a machine without one, run
it under a virtual X server (``xvfb-run -a compositor view ...``).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

EXTRAS = ("viewer",)


def register(subparsers: argparse._SubParsersAction) -> None:
    from compositor.commands.render import add_chain_arguments
    from compositor.scene.args import add_scene_arguments

    p = subparsers.add_parser(
        "view", help="interactive browser: any chain, its parameters' sliders, hot reload",
        description="Open a window on any chain or compositor of the resource groups (the "
                    "SSAO sample by default): free-look camera, a chain picker, technique/"
                    "filter/scene switching for the SSAO sample, a slider for every parameter "
                    "of the chain's materials (ranges declared in the scripts with '//!', "
                    "else guessed), an overlay of per-pass times, and hot reload of scripts "
                    "and shaders.")
    add_chain_arguments(p)
    p.set_defaults(chain=None)
    add_scene_arguments(p, default_sample=None)
    # --technique, --filter and --modulate come with the chain arguments.
    p.add_argument("--debug-view", metavar="NAME", default=None,
                   help="start on a G-buffer view (ShowDepth, ShowNormals, ShowViewPos)")
    w = p.add_argument_group("window")
    w.add_argument("--frames", type=int, default=None, metavar="N",
                   help="render N frames and exit (scripted use and tests)")
    w.add_argument("--screenshot", type=Path, default=None, metavar="FILE.png",
                   help="save the last frame there (with --frames; default 1 frame)")
    w.add_argument("--screenshot-dir", type=Path, default=Path("."), metavar="DIR",
                   help="where the screenshot key saves PNGs (default: the current folder)")
    w.add_argument("--vsync", action=argparse.BooleanOptionalAction, default=True,
                   help="wait for the display's refresh (default on; V toggles it)")
    w.add_argument("--ui", action=argparse.BooleanOptionalAction, default=True,
                   help="the parameter panel and overlay (default on; Tab toggles them)")
    w.add_argument("--watch", action=argparse.BooleanOptionalAction, default=True,
                   help="hot reload of edited scripts, shaders and images (default on)")
    w.add_argument("--hidden", action="store_true", help="do not show the window (scripted use)")
    w.add_argument("--gl-api", choices=("auto", "egl", "native"), default="auto",
                   help="how the window's OpenGL context is made (default: EGL, else GLX)")
    w.add_argument("--json", action="store_true",
                   help="on exit, print the last frame's stats, the reloads and the shutdown "
                        "check as JSON")
    p.set_defaults(func=run)


def options_from_args(args: argparse.Namespace):
    from compositor.commands.render import parse_sets, size_from_args
    from compositor.errors import UsageError
    from compositor.viewer.app import ViewerOptions

    if args.chain and (args.technique or args.filter or args.debug_view):
        raise UsageError("give either --chain or --technique/--filter/--debug-view, not both")
    if args.screenshot is not None and args.screenshot.suffix.lower() != ".png":
        raise UsageError(f"--screenshot '{args.screenshot}' must end in .png")
    if args.screenshot is not None and args.screenshot.exists():
        from compositor.commands._common import resources_from_args
        from compositor.commands._output import refuse_inputs, resource_files
        res = resources_from_args(args)
        refuse_inputs(args.screenshot, [res.config.path, args.mesh,
                                        *resource_files(res.groups.values())], "--screenshot")
    return ViewerOptions(
        resources=args.resources, locations=list(args.location), chain=args.chain or None,
        picks={"technique": args.technique, "filter": args.filter, "modulate": args.modulate,
               "debug_view": args.debug_view}, sample=args.sample, mesh=args.mesh, camera=args.camera,
        samples_cfg=args.samples_cfg, size=size_from_args(args), sets=parse_sets(args.sets),
        timing=args.timing, vsync=args.vsync, ui=args.ui, visible=not args.hidden,
        watch=args.watch, screenshot_dir=args.screenshot_dir, context_api=args.gl_api)


def _row(row) -> dict:
    """A slider of the panel, as --json reports it."""
    spec = row.spec
    return {"uniform": row.uniform, "group": row.group, "label": spec.label, "kind": spec.kind,
            "lo": spec.lo, "hi": spec.hi, "scale": spec.scale, "default": row.default,
            "declared": spec.declared}


def run(args: argparse.Namespace) -> int:
    from compositor.viewer.app import ViewerApp

    options = options_from_args(args)
    frames = args.frames
    if frames is None and args.screenshot is not None:
        frames = 1
    app = ViewerApp(options)
    try:
        status = app.run(frames=frames, screenshot=args.screenshot)
        stats = app.last_frame.stats if app.last_frame is not None else None
    finally:
        report = app.close()
    if args.json:
        json.dump({"frames": app.frames, "stats": stats, "reloads": app.reloads,
                   "chain": app.state.chain_label, "chains": app.state.chains,
                   "params": [_row(r) for r in app.rows],
                   "screenshots": [str(p) for p in app.screenshots],
                   "shutdown": None if report is None else {
                       "tracker": report.tracker, "driver": report.driver,
                       "gl_error": report.gl_error, "clean": report.clean,
                       "failed_compiles": report.failed_compiles}},
                  sys.stdout, indent=2)
        print()
    return status
