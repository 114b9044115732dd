"""The benchmark cathedral: the nave made as heavy as the scenes users bring.

The nave of ``tools/scene_nave.py`` (14k triangles) with what a production
interior adds: an uneven flagstone floor (a seeded height field, 0.2-unit
grid: 66k triangles, textured with ``cathedral_stone_64x64.png``) and two
blocks of pews in the nave (seeded offsets). About 84k triangles; the camera
stands in the nave looking east, so geometry covers the whole frame (no
background pixel): every full-screen pass runs on every pixel, which the
Cornell box (half background) never shows.

Deterministic: the same seed writes the same bytes (``tools/make_scenes.py``).
"""
from __future__ import annotations

import numpy as np

from compositor.scene.camera import Camera
from compositor.scene.model import Mesh, Scene
from compositor.scene.primitives import MeshBuilder, box
from tools import scene_nave as nave

SEED = 14
#: material of the textured meshes (materials/Scenes/Cathedral.material)
STONE = "Cathedral/Stone"
GRID = 0.2                        # floor grid spacing (5 cells per flagstone)
TILE = 1.0                        # flagstone size
RELIEF = 0.03                     # highest flagstone top above y = 0
JOINT = 0.004                     # the joints' height: above the nave's flat floor

CAMERA = Camera(position=(-1.5, 1.8, 27.0), target=(1.0, 3.2, -30.0), fovy=45.0,
                near=0.1, far=400.0)


def _floor(rng: np.random.Generator) -> Mesh:
    """Flagstones as one smooth height field: each stone a seeded height and
    tilt, falling to the joints along the tile edges."""
    xs = np.arange(-nave.AISLE_OUT, nave.AISLE_OUT + GRID / 2, GRID)
    zs = np.arange(nave.Z_EAST, nave.Z_WEST + GRID / 2, GRID)
    nx_t = int(round(2 * nave.AISLE_OUT / TILE))
    nz_t = int(round((nave.Z_WEST - nave.Z_EAST) / TILE))
    top = rng.uniform(0.4, 1.0, (nx_t, nz_t)) * RELIEF
    tilt = rng.normal(0.0, 0.004, (nx_t, nz_t, 2))
    xx, zz = np.meshgrid(xs, zs, indexing="ij")
    fx = (xx + nave.AISLE_OUT) / TILE
    fz = (zz - nave.Z_EAST) / TILE
    ix = np.clip(np.floor(fx).astype(int), 0, nx_t - 1)
    iz = np.clip(np.floor(fz).astype(int), 0, nz_t - 1)
    ux, uz = fx - ix, fz - iz
    # on a tile edge (u = 0 or 1 up to rounding) the vertex is a joint
    edge = (np.minimum(ux, 1 - ux) < 1e-6) | (np.minimum(uz, 1 - uz) < 1e-6)
    h = top[ix, iz] + tilt[ix, iz, 0] * (ux - 0.5) + tilt[ix, iz, 1] * (uz - 0.5)
    h = np.where(edge, JOINT, np.maximum(h, 2 * JOINT))
    # normals from central differences of the height field
    gx = np.gradient(h, GRID, axis=0)
    gz = np.gradient(h, GRID, axis=1)
    heights = h

    def position(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return np.stack([u, heights, v], -1)

    def normal(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return np.stack([-gx, np.ones_like(gx), -gz], -1)

    b = MeshBuilder()
    b.surface(position, normal, xs, zs)
    mesh = b.mesh("floor", material=STONE)
    # one texture repeat per flagstone
    mesh.uvs = np.ascontiguousarray(mesh.vertices[:, [0, 2]] / TILE, dtype=np.float32)
    return mesh


def _pews(rng: np.random.Generator) -> Mesh:
    """Two blocks of pews either side of the nave's aisle, between the columns."""
    b = MeshBuilder()
    for k in range(16):
        z = 18.0 - 2.1 * k + rng.uniform(-0.08, 0.08)
        for side in (-1.0, 1.0):
            x0, x1 = sorted((side * 0.9, side * (nave.NAVE_HALF - 0.6 + rng.uniform(-0.1, 0.1))))
            box(b, (x0, 0.42, z - 0.25), (x1, 0.48, z + 0.25), faces="xXyYzZ")      # seat
            box(b, (x0, 0.48, z + 0.25), (x1, 0.95, z + 0.31), faces="xXyYzZ")      # back
            for x in (x0, x1 - 0.06):
                box(b, (x, 0.0, z - 0.28), (x + 0.06, 0.9, z + 0.33), faces="xXYzZ")  # ends
            box(b, (x0, 0.12, z - 0.2), (x1, 0.16, z - 0.1), faces="xXyYzZ")       # kneeler
    return b.mesh("pews")


def build() -> Scene:
    rng = np.random.default_rng(SEED)
    base = nave.build()
    meshes = [*base.meshes, _floor(rng), _pews(rng)]
    return Scene(name="cathedral", meshes=meshes, camera=CAMERA)


def stone_texture(size: int = 64, seed: int = SEED) -> np.ndarray:
    """(size, size, 4) uint8: a grey flagstone with seeded mottling and a dark
    joint along two edges (the texture repeats once per stone)."""
    rng = np.random.default_rng(seed)
    coarse = rng.uniform(0.0, 1.0, (size // 8, size // 8))
    mottle = np.kron(coarse, np.ones((8, 8)))
    fine = rng.uniform(0.0, 1.0, (size, size))
    grey = 0.62 + 0.12 * (mottle - 0.5) + 0.08 * (fine - 0.5)
    grey[:2, :] *= 0.45
    grey[:, :2] *= 0.45
    rgb = np.stack([grey * 1.02, grey, grey * 0.94], -1)
    out = np.empty((size, size, 4), dtype=np.uint8)
    out[..., :3] = np.clip(np.round(rgb * 255.0), 0, 255).astype(np.uint8)
    out[..., 3] = 255
    return out
