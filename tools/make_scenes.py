"""Write the built-in scenes (media/meshes/*.glb).

    python -m tools.make_scenes            # write media/meshes/*.glb and the cathedral's texture
    python -m tools.make_scenes --check    # compare with the checked-in files
    python -m tools.make_scenes --stats    # triangles, bounds, closedness, depth range

The scenes are built from primitives (``compositor.scene.primitives``) by
``tools/scene_cornell.py``, ``tools/scene_nave.py`` and
``tools/scene_cathedral.py`` (with its stone texture,
media/textures/cathedral_stone_64x64.png), deterministically: a rerun writes
the same bytes. Their cameras live in ``samples.cfg``.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Callable

if __package__ in (None, ""):          # run as a file: make the repository importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from compositor.scene.export import glb_bytes  # noqa: E402
from compositor.scene.model import Scene  # noqa: E402
from tools import scene_cathedral, scene_cornell, scene_nave  # noqa: E402
from tools.png8 import encode_rgba8, write_rgba8  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_OUT = ROOT / "media" / "meshes"

#: file name -> builder
SCENES: dict[str, Callable[[], Scene]] = {
    "cornell.glb": scene_cornell.build,
    "nave.glb": scene_nave.build,
    "cathedral.glb": scene_cathedral.build,
}
TEXTURES = ROOT / "media" / "textures"
#: texture file name -> generator of its pixels
IMAGES: dict[str, Callable[[], np.ndarray]] = {
    "cathedral_stone_64x64.png": scene_cathedral.stone_texture,
}


def generate(out_dir: str | Path = DEFAULT_OUT) -> list[Path]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, build in SCENES.items():
        path = out_dir / name
        path.write_bytes(glb_bytes(build().meshes))
        written.append(path)
    return written


def generate_textures(out_dir: str | Path = TEXTURES) -> list[Path]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, make in IMAGES.items():
        written.append(write_rgba8(out_dir / name, make()))
    return written


def check(out_dir: str | Path = DEFAULT_OUT) -> list[str]:
    """Differences between the generators and the files: compared as loaded
    arrays (a trimesh upgrade may change a GLB's JSON bytes, not its data)."""
    from compositor.scene.load import load_mesh

    problems = []
    for name, build in SCENES.items():
        path = Path(out_dir) / name
        if not path.is_file():
            problems.append(f"{path}: missing")
            continue
        want = {m.name: m for m in build().meshes}
        got = {m.name: m for m in load_mesh(path).meshes}
        if set(want) != set(got):
            problems.append(f"{path}: meshes {sorted(got)} != {sorted(want)}")
            continue
        for key, w in want.items():
            g = got[key]
            if (w.uvs is None) != (g.uvs is None) or g.material != w.material or (
                    w.uvs is not None and not np.allclose(g.uvs, w.uvs, atol=1e-6)):
                problems.append(f"{path}: mesh '{key}' texture coordinates or material differ")
        for key, w in want.items():
            g = got[key]
            same = (g.vertices.shape == w.vertices.shape and g.faces.shape == w.faces.shape
                    and np.array_equal(g.vertices, w.vertices)
                    and np.array_equal(g.faces, w.faces)
                    and np.allclose(g.normals, w.normals, atol=1e-6))
            if not same:
                problems.append(f"{path}: mesh '{key}' differs from the generator's output")
    for name, make in IMAGES.items():
        path = TEXTURES / name
        if not path.is_file() or path.read_bytes() != encode_rgba8(make()):
            problems.append(f"{path}: missing or differs from the generator's output")
    return problems


def stats(scene: Scene) -> str:
    import trimesh

    lo, hi = scene.bounds()
    lines = [f"{scene.name}: {len(scene.meshes)} meshes, {scene.triangle_count} triangles, "
             f"bounds {np.round(lo, 3).tolist()} .. {np.round(hi, 3).tolist()}"]
    for m in scene.meshes:
        tm = trimesh.Trimesh(m.vertices, m.faces, process=True)   # welded, for topology
        lines.append(f"  {m.name:16s} {len(m.faces):6d} triangles, {len(m.vertices):6d} vertices, "
                     f"watertight {tm.is_watertight}, winding consistent "
                     f"{tm.is_winding_consistent}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.make_scenes", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 if a file differs from the generator")
    parser.add_argument("--stats", action="store_true", help="print what each scene holds")
    args = parser.parse_args(argv)
    if args.check:
        problems = check(args.out)
        for p in problems:
            print(p, file=sys.stderr)
        if not problems:
            print(f"{len(SCENES)} scenes in {args.out} and {len(IMAGES)} textures match the "
                  "generators")
        return 1 if problems else 0
    if args.stats:
        for build in SCENES.values():
            print(stats(build()))
        return 0
    for path in [*generate(args.out), *generate_textures()]:
        print(f"wrote {path} ({path.stat().st_size} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
