"""``compositor scenes``: the built-in scenes, or what a mesh file loads as.

    compositor scenes [--json]                       every scene of samples.cfg
    compositor scenes --sample NAME [--json]         one scene, mesh by mesh
    compositor scenes FILE | --mesh FILE [--camera ...]   what load_mesh makes of a file
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from compositor.scene.args import add_scene_arguments, scene_from_args
from compositor.scene.model import Scene


def register(subparsers) -> None:
    p = subparsers.add_parser("scenes", help="list the built-in scenes or inspect a mesh file",
                              description=__doc__.split("\n\n")[0])
    add_scene_arguments(p, default_sample=None)
    p.add_argument("file", nargs="?", metavar="FILE", type=Path, default=None,
                   help="a mesh file to inspect (the same as --mesh FILE)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def describe(scene: Scene) -> dict:
    """A JSON-able summary of a scene."""
    lo, hi = scene.bounds()
    cam = scene.camera
    return {
        "name": scene.name,
        "source": scene.source,
        "triangles": scene.triangle_count,
        "vertices": int(sum(len(m.vertices) for m in scene.meshes)),
        "bounds": [lo.round(6).tolist(), hi.round(6).tolist()],
        "camera": {"position": list(cam.position), "target": list(cam.target),
                   "up": list(cam.up), "fovy": cam.fovy, "near": cam.near, "far": cam.far},
        "background": list(scene.background),
        "meshes": [{"name": m.name, "triangles": int(len(m.faces)),
                    "vertices": int(len(m.vertices)), "material": m.material,
                    "uvs": m.uvs is not None, "attributes": sorted(m.attributes)}
                   for m in scene.meshes],
        "notes": list(scene.notes),
    }


def _fmt(v) -> str:
    return ",".join(f"{x:g}" for x in v)


def run(args) -> int:
    from compositor.errors import UsageError
    from compositor.scene.presets import load_sample, sample_names, sample_spec

    if args.file is not None:
        if args.sample is not None or args.mesh is not None:
            raise UsageError("give a mesh FILE, --mesh FILE or --sample NAME, not two")
        args.mesh = args.file
    if args.sample is None and args.mesh is None:
        rows = []
        for name in sample_names(args.samples_cfg):
            spec = sample_spec(name, args.samples_cfg)
            scene = load_sample(name, args.samples_cfg)
            if args.camera is not None:
                scene.camera = args.camera
            rows.append((describe(scene), spec.description))
        if args.json:
            json.dump([dict(d, description=text) for d, text in rows], sys.stdout, indent=2)
            print()
            return 0
        for d, text in rows:
            c = d["camera"]
            print(f"{d['name']:10s} {d['triangles']:7d} triangles  {len(d['meshes'])} meshes  "
                  f"camera {_fmt(c['position'])} -> {_fmt(c['target'])} fovy {c['fovy']:g} "
                  f"near {c['near']:g} far {c['far']:g}")
            if text:
                print(f"{'':10s} {text}")
        return 0
    scene = scene_from_args(args)
    d = describe(scene)
    if args.json:
        json.dump(d, sys.stdout, indent=2)
        print()
        return 0
    c = d["camera"]
    print(f"{d['name']}: {d['triangles']} triangles, {d['vertices']} vertices, "
          f"{len(d['meshes'])} meshes, from {d['source']}")
    print(f"  bounds {_fmt(d['bounds'][0])} .. {_fmt(d['bounds'][1])}")
    print(f"  camera {_fmt(c['position'])} -> {_fmt(c['target'])} up {_fmt(c['up'])} "
          f"fovy {c['fovy']:g} near {c['near']:g} far {c['far']:g}")
    for m in d["meshes"]:
        print(f"  {m['name']:24s} {m['triangles']:7d} triangles {m['vertices']:7d} vertices"
              f"  {m['material']}" + ("  uv" if m["uvs"] else "")
              + "".join(f"  {a}" for a in m["attributes"]))
    for note in d["notes"]:
        print(f"  note: {note}")
    return 0
