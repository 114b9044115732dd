"""Error of each technique against ray-traced AO, on an analytic room.

    .venv/bin/python tests/shaders/ssao_reference_error.py [WIDTH HEIGHT]

The room (with a sphere and a board) is ray cast into a G-buffer
(ssao_scenes), each technique runs on it with its defaults (r = 2 world
units), and its raw and 4x4-box-filtered accessibility is compared at every
covered pixel with the reference of compositor.eval.reference (Embree, 512
cosine-distributed rays per pixel, same points and normals) for the three
distance falloffs: binary visibility within r ("none"), linear and quadratic.
Prints the mean, the mean absolute error and the bias. A figure script, not
a test (it needs the reference baker and takes a few seconds).
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compositor.eval import shapes  # noqa: E402
from compositor.eval.reference import ambient_occlusion  # noqa: E402
from compositor.gl.context import shared_context  # noqa: E402
from compositor.scene.model import Scene  # noqa: E402
from ssao_harness import ShaderRunner  # noqa: E402
from ssao_scenes import CORNELL_CAMERA, Quad, Sphere, render, room  # noqa: E402
from ssao_techniques import TECHNIQUES, run_filter, run_technique  # noqa: E402

FALLOFFS = ("none", "linear", "quadratic")
RADIUS = 2.0


def main(argv: list[str]) -> int:
    w, h = (int(argv[0]), int(argv[1])) if len(argv) >= 2 else (200, 150)
    runner = ShaderRunner(shared_context().ctx)
    prims = room() + [Sphere((2.0, 1.5, 1.0), 1.5),
                      Quad((-2.5, 3.0, -1.0), (1.0, 0.0, 0.0), (0.0, 3.0, 0.0))]
    meshes = [shapes.quad(f"q{i}", q.centre, q.u, q.v) for i, q in enumerate(prims)
              if isinstance(q, Quad)]
    meshes.append(shapes.sphere("sphere", (2.0, 1.5, 1.0), 1.5, subdivisions=6))
    scene = Scene("ssao-reference-error", meshes, CORNELL_CAMERA)

    gbuf = render(CORNELL_CAMERA, w, h, prims)
    hit = gbuf.hit
    inv = np.linalg.inv(CORNELL_CAMERA.view_matrix())
    pv = gbuf.position[..., :3][hit].astype(np.float64)
    nv = gbuf.normal_depth[..., :3][hit].astype(np.float64)
    points = pv @ inv[:3, :3].T + inv[:3, 3]
    normals = nv @ inv[:3, :3].T
    refs = {f: ambient_occlusion(scene, points, normals, radius=RADIUS, rays=512, falloff=f,
                                 threads=2) for f in FALLOFFS}
    print(f"{w}x{h}, r = {RADIUS}; reference means: "
          + ", ".join(f"{f} {refs[f].mean():.3f}" for f in FALLOFFS))
    # the crease kernel is in pixels: keep its default footprint of 800x600
    overrides = {"CreaseShading": {"cKernelSize": 3.0 * w / 800}}
    print(f"{'technique':14s} {'mean':>6s}  " + "  ".join(
        f"{f + ' mae raw/box, bias':>30s}" for f in FALLOFFS))
    for name in TECHNIQUES:
        raw = run_technique(runner, name, gbuf, **overrides.get(name, {}))
        box = run_filter(runner, "BoxFilter", raw, gbuf)
        cells = []
        for f in FALLOFFS:
            ref = refs[f]
            cells.append(f"{np.abs(raw[hit] - ref).mean():.3f}/{np.abs(box[hit] - ref).mean():.3f}, "
                         f"{(box[hit] - ref).mean():+.3f}")
        print(f"{name:14s} {raw[hit].mean():6.3f}  " + "  ".join(f"{c:>30s}" for c in cells))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
