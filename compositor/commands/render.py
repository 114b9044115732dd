"""``compositor render``: render a chain to a PNG or a float32 .npy.

    compositor render --chain SSAO/GBuffer,SSAO/Crytek,SSAO/Post/NoFilter \\
        --sample cornell --size 800x600 -o out.png --stats
    compositor render --chain "B&W" --mesh model.glb --camera 0,1,5,0,1,0,45 -o out.npy --json

``--resources`` defaults to the project's own ``resources.cfg``; a chain is
compositor names separated by commas, or the name of a script ``chain``;
without ``--chain`` the plain scene is rendered. ``.npy`` writes the output
as float32 H x W x C (top row first) for exact checks; ``--texture NAME[:MRT]``
writes a texture of the graph instead of the output. ``--json`` prints the
frame stats (per-pass GPU and CPU ms with the timing mode, culled passes,
texture bytes allocated against declared); ``--stats`` prints them as a
table. ``--set NAME=VALUE`` overrides a material parameter (``NAME`` or
``material:NAME``; ``VALUE`` one number or several separated by commas).

``--technique T [--filter F] [--modulate]`` is the SSAO sample's chain
``SSAO/GBuffer,SSAO/T,SSAO/Post/F[,SSAO/Post/Modulate]`` (F defaults to
NoFilter).

The helpers here (:func:`add_chain_arguments`, :func:`chain_from_args`,
:func:`scene_or_empty`) are shared with other commands; the options every
command takes are in :mod:`compositor.commands._common`.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from compositor.commands._common import (add_resource_arguments, parse_sets,
                                         resources_from_args, size_from_args)
from compositor.errors import UsageError


def add_chain_arguments(p: argparse.ArgumentParser, required: bool = False) -> None:
    add_resource_arguments(p)
    p.add_argument("--chain", metavar="A,B,C", default=None if required else "",
                   required=required,
                   help="compositors separated by commas, or a script chain's name "
                        "(default: no compositor, the plain scene)")
    ssao = p.add_argument_group("SSAO sample (instead of --chain)")
    ssao.add_argument("--technique", metavar="NAME", default=None,
                      help="SSAO/GBuffer, SSAO/NAME, SSAO/Post/FILTER [, SSAO/Post/Modulate]")
    ssao.add_argument("--filter", metavar="NAME", default=None,
                      help="the SSAO/Post filter with --technique (default NoFilter)")
    ssao.add_argument("--modulate", action="store_true",
                      help="with --technique: darken the lit scene by the occlusion")
    p.add_argument("--size", metavar="WxH", default="800x600", help="viewport size (800x600)")
    p.add_argument("--set", metavar="NAME=VALUE", action="append", default=[], dest="sets",
                   help="override a material parameter (repeatable)")
    p.add_argument("--timing", choices=("auto", "query", "fenced", "off"), default="auto",
                   help="how passes are timed (auto: fenced on software GL, query elsewhere)")


def chain_from_args(args: argparse.Namespace, res):
    """``--chain``, or the SSAO sample's chain of ``--technique/--filter/--modulate``
    (the scripts' declared ``chain SSAO/T/F`` when there is one, as the viewer
    and the bench take it)."""
    technique = getattr(args, "technique", None)
    if technique is None:
        if getattr(args, "filter", None) or getattr(args, "modulate", False):
            raise UsageError("--filter and --modulate go with --technique")
        return args.chain or ""
    if args.chain:
        raise UsageError("give --chain or --technique, not both")
    from compositor.ssao.choices import sample_chain
    return sample_chain(res.catalog, technique, args.filter or "NoFilter", args.modulate)


def scene_or_empty(args: argparse.Namespace):
    """The scene of --sample/--mesh; without either an empty scene (with
    --camera if given), which is what quad-only chains need."""
    from compositor.scene.model import Scene
    if getattr(args, "mesh", None) is not None or getattr(args, "sample", None):
        from compositor.scene.args import scene_from_args
        return scene_from_args(args)
    scene = Scene("empty")
    if getattr(args, "camera", None) is not None:
        scene.camera = args.camera
    return scene


def register(subparsers: argparse._SubParsersAction) -> None:
    from compositor.scene.args import add_scene_arguments
    p = subparsers.add_parser(
        "render", help="render a chain to PNG or float32 .npy",
        description="Render a chain of compositors on a scene and write the output.")
    add_chain_arguments(p)
    add_scene_arguments(p, default_sample=None)
    p.add_argument("-o", "--output", metavar="FILE", type=Path, required=True,
                   help="out.png (8-bit) or out.npy (float32 H x W x C)")
    p.add_argument("--texture", metavar="NAME[:MRT]", default=None,
                   help="write this texture of the graph (Compositor:tex or a unique name; "
                        "MRT index or 'depth') instead of the output")
    p.add_argument("--frames", type=int, default=1, metavar="N",
                   help="render N frames, write and report the last (default 1)")
    p.add_argument("--time", type=float, default=None, metavar="SECONDS",
                   help="the scene time of every frame, for the time auto constants "
                        "(time, time_0_x, sintime_0_x, ...); default: seconds since the "
                        "graph was built. --time 0 is the time ../shared/ogre-renders froze")
    p.add_argument("--stats", action="store_true", help="print per-pass times and memory")
    p.add_argument("--json", action="store_true", help="print the frame stats as JSON")
    p.add_argument("--allow-ignored", action="store_true",
                   help="render even when the scripts use what is ignored here (a compositor "
                        "logic no one registered, a texture unit with no texture), with a "
                        "warning each")
    p.add_argument("--output-format", default="PF_FLOAT32_RGBA", metavar="PF",
                   help="pixel format of the output (default PF_FLOAT32_RGBA)")
    p.set_defaults(func=run)


def _texture_arg(text: str) -> tuple[str, int | str]:
    name, sep, mrt = text.rpartition(":")
    if sep and (mrt.isdigit() or mrt == "depth"):
        return name, int(mrt) if mrt.isdigit() else "depth"
    return text, 0


def run(args: argparse.Namespace) -> int:
    from compositor.gl.readback import save_image
    if args.frames < 1:
        raise UsageError("--frames must be at least 1")
    if args.time is not None and not math.isfinite(args.time):
        raise UsageError(f"--time {args.time}: expected a finite number of seconds")
    from compositor.commands._output import check, refuse_inputs, script_files
    check(args.output, (".png", ".npy"))
    res = resources_from_args(args)
    # The scripts are all read; of the other files of the resource group only
    # those the graph records (images, shaders) are, checked once it is built:
    # an image written into a --location folder is no input of the next run.
    refuse_inputs(args.output, [res.config.path, getattr(args, "mesh", None),
                                *script_files(res.groups.values())])
    scene = scene_or_empty(args)
    sets = parse_sets(args.sets)
    keep = []
    tex = None
    if args.texture:
        tex = _texture_arg(args.texture)
        keep.append(tex[0])
    with res:
        graph = res.compile(chain_from_args(args, res), size_from_args(args), keep=keep,
                            timing=args.timing, output_format=args.output_format,
                            allow_ignored=args.allow_ignored)
        from compositor.viewer.deps import graph_dependencies
        refuse_inputs(args.output, graph_dependencies(graph.plan, scene=scene).files)
        for name, value in sets:
            graph.set_param(name, value)
        for w in () if args.quiet else graph.plan.warnings:
            print(str(w), file=sys.stderr)
        frame = None
        for _ in range(args.frames):
            frame = graph.render(scene, time=args.time)
        assert frame is not None
        for w in graph.executor.scene_warnings:
            print(f"warning: {w}", file=sys.stderr)
        for note in getattr(scene, "notes", []) if scene is not None else []:
            print(f"note: {note}", file=sys.stderr)
        image = frame.texture(*tex) if tex else frame.image
        save_image(image, args.output)
        stats = frame.stats
    if args.json:
        json.dump(stats, sys.stdout, indent=2)
        print()
    elif args.stats:
        print(format_stats(stats))
    return 0


def format_stats(stats: dict) -> str:
    """The frame stats as a table for people."""
    lines = [f"{'pass':<60} {'gpu ms':>8} {'cpu ms':>8}"]
    for name, p in stats["passes"].items():
        gpu = "-" if p["gpu_ms"] is None else f"{p['gpu_ms']:.2f}"
        lines.append(f"{name:<60} {gpu:>8} {p['cpu_ms']:>8.2f}")
    total = "-" if stats["gpu_ms"] is None else f"{stats['gpu_ms']:.2f}"
    lines.append(f"{'total (' + stats['timing'] + ')':<60} {total:>8} {stats['cpu_ms']:>8.2f}")
    lines.append(f"frame: {stats['frame_ms']:.2f} ms wall clock on {stats['renderer']}")
    for c in stats["culled"]:
        lines.append(f"culled: {c['name']}: {c['reason']}")
    t = stats["textures"]
    lines.append(f"textures: {t['allocated_bytes']} bytes allocated in "
                 f"{t['physical_textures']} textures, {t['declared_bytes']} declared "
                 f"({t['allocated_surfaces']} of {t['declared_surfaces']} surfaces); "
                 f"output {t['output_bytes']} bytes")
    return "\n".join(lines)
