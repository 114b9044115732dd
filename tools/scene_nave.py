"""A Romanesque nave: the harder scene, for what the Cornell box lacks.

A basilica 60 units long (z from +30 at the west wall to -30, then a
semicircular apse to z = -35.4), a nave 10.8 wide under a barrel vault (crown
at y = 19.4) and two side aisles 4.4 wide under flat ceilings (y = 9.5),
separated by arcades of 11 columns a side carrying round arches. It has

- columns on plinths with capitals and abaci (creases at every junction),
- round arches whose soffits meet the walls and capitals,
- vaulting shafts (thin half columns) running up the walls to transverse ribs
  under the vault: deep, narrow creases along the whole length,
- four steps up to a chancel platform and the apse, with a narrow slot
  between the platform and the column plinths,
- a balustrade of 24 thin balusters (0.14 wide) on the chancel: thin
  occluders that screen-space methods smear into halos,
- a large depth range: from the sample camera, by a column near the west end,
  depths run from 3.6 to 60 (1:17), so a world-space radius spans from a
  fifth of the screen to a few pixels.

Everything faces into the building (walls, vault, apse) or out of itself
(columns, ribs, steps), flat-shaded where flat and smooth where curved.
"""
from __future__ import annotations

import math

import numpy as np

from compositor.scene.camera import Camera
from compositor.scene.model import Mesh, Scene
from compositor.scene.primitives import MeshBuilder, box, cylinder, sphere_patch

# -- dimensions -------------------------------------------------------------
Z_WEST, Z_EAST = 30.0, -30.0          # the nave's ends; the apse is beyond Z_EAST
BAY = 5.0                             # support spacing along z
SUPPORTS = [Z_WEST - BAY * k for k in range(13)]   # 30 .. -30; 1..11 are columns
NAVE_HALF = 5.4                       # inner face of the arcade walls
WALL = 1.2                            # arcade wall thickness (outer face at 6.6)
AISLE_OUT = 11.0                      # outer aisle walls
COLUMN_X = NAVE_HALF + WALL / 2.0     # column axes at x = +-6
SPRING = 7.0                          # arch springing (top of the abaci)
ABACUS = 0.9                          # abacus half size
ARCH_R = BAY / 2.0 - ABACUS           # 1.6: arch radius, crown at 8.6
AISLE_TOP = 9.5                       # aisle ceiling
VAULT_SPRING = 14.0                   # top of the arcade walls, barrel vault springing
VAULT_R = NAVE_HALF                   # semicircular barrel vault
RIB = 0.3                             # rib depth below the vault and shaft radius
RIB_WIDTH = 0.6
PLATFORM_Y = 1.2                      # chancel platform, four steps of 0.3
PLATFORM_HALF = 5.0
STEP_RUN = 0.5
STEPS_FRONT = -22.0                   # front of the lowest step
PLATFORM_FRONT = STEPS_FRONT - 3 * STEP_RUN   # -23.5: the top step is the platform

SEG_VAULT = 48
SEG_ARCH = 24
SEG_COLUMN = 32
SEG_SHAFT = 12
SEG_BALUSTER = 12

CAMERA = Camera(position=(-4.0, 3.0, 24.2), target=(2.0, 5.2, -30.0), fovy=45.0,
                near=0.1, far=400.0)


def _columns() -> Mesh:
    b = MeshBuilder()
    for side in (-1.0, 1.0):
        x = side * COLUMN_X
        for z in SUPPORTS[1:-1]:
            box(b, (x - 0.8, 0.0, z - 0.8), (x + 0.8, 0.4, z + 0.8), faces="xXYzZ")
            cylinder(b, (x, 0.4, z), 0.55, 6.0, SEG_COLUMN, caps=(False, False))
            box(b, (x - 0.65, 6.4, z - 0.65), (x + 0.65, 6.6, z + 0.65), faces="xXyYzZ")
            box(b, (x - ABACUS, 6.6, z - ABACUS), (x + ABACUS, SPRING, z + ABACUS),
                faces="xXyYzZ")
        # the responds: piers of the arcade wall against the west wall and the apse
        for z, inner in ((Z_WEST, Z_WEST - ABACUS), (Z_EAST, Z_EAST + ABACUS)):
            lo = (min(x - WALL / 2, x + WALL / 2), 0.0, min(z, inner))
            hi = (max(x - WALL / 2, x + WALL / 2), SPRING, max(z, inner))
            box(b, lo, hi, faces="xX" + ("z" if inner < z else "Z"))
    return b.mesh("columns")


def _arch_angles() -> np.ndarray:
    """The angles of the arch's vertices: uniform steps plus the directions of
    the bay rectangles' top corners (of both wall faces), shared by the
    spandrels and the soffit so that their edges meet without slivers."""
    extra = []
    for top in (VAULT_SPRING, AISLE_TOP):
        corner = math.atan2(top - SPRING, BAY / 2.0)
        extra += [corner, math.pi - corner]
    return np.array(sorted(set(np.linspace(0.0, math.pi, SEG_ARCH + 1).tolist() + extra)))


def _spandrel(b: MeshBuilder, x: float, zc: float, top: float, facing: tuple) -> None:
    """The wall face of one bay above the springing, minus the arch opening:
    radial strips from the arch to the bay's rectangle (z in zc -+ BAY/2)."""
    half = BAY / 2.0
    angles = _arch_angles().tolist()

    def boundary(t: float) -> tuple[float, float]:
        c, s = math.cos(t), math.sin(t)
        # ray from the arch centre (zc, SPRING) in direction (c, s) to the rectangle
        hits = []
        if abs(c) > 1e-12:
            hits.append(half / abs(c))
        if s > 1e-12:
            hits.append((top - SPRING) / s)
        d = min(hits)
        return zc + d * c, SPRING + d * s

    for t0, t1 in zip(angles[:-1], angles[1:]):
        a0 = (zc + ARCH_R * math.cos(t0), SPRING + ARCH_R * math.sin(t0))
        a1 = (zc + ARCH_R * math.cos(t1), SPRING + ARCH_R * math.sin(t1))
        b0, b1 = boundary(t0), boundary(t1)
        # the rectangle's corners are among the angles: b0-b1 runs along one side
        b.polygon([(x, a0[1], a0[0]), (x, a1[1], a1[0]), (x, b1[1], b1[0]), (x, b0[1], b0[0])],
                  facing=facing)


def _arcades() -> Mesh:
    b = MeshBuilder()
    for side in (-1.0, 1.0):
        x_in, x_out = side * NAVE_HALF, side * (NAVE_HALF + WALL)
        for z0, z1 in zip(SUPPORTS[:-1], SUPPORTS[1:]):
            zc = (z0 + z1) / 2.0
            _spandrel(b, x_in, zc, VAULT_SPRING, (-side, 0.0, 0.0))
            _spandrel(b, x_out, zc, AISLE_TOP, (side, 0.0, 0.0))
            # the soffit of the arch: normals towards the arch's axis
            b.surface(lambda x, t, zc=zc: np.stack(
                          [x, SPRING + ARCH_R * np.sin(t), zc + ARCH_R * np.cos(t)], -1),
                      lambda x, t: np.stack([np.zeros_like(t), -np.sin(t), -np.cos(t)], -1),
                      np.array([min(x_in, x_out), max(x_in, x_out)]), _arch_angles())
    return b.mesh("arcades")


def _shafts_and_ribs() -> Mesh:
    b = MeshBuilder()
    for z in SUPPORTS[1:-1]:
        for side in (-1.0, 1.0):
            x = side * NAVE_HALF
            # half column against the wall, facing the nave: angles through -x for
            # the +x wall (90..270 degrees), through +x for the -x wall
            arc = (90.0, 270.0) if side > 0 else (-90.0, 90.0)
            cylinder(b, (x, SPRING, z), RIB, VAULT_SPRING - SPRING, SEG_SHAFT,
                     caps=(False, False), arc=arc)
        # transverse rib under the vault
        r_in = VAULT_R - RIB
        phis = np.linspace(0.0, math.pi, SEG_VAULT + 1)
        b.surface(lambda zz, p: np.stack([r_in * np.cos(p), VAULT_SPRING + r_in * np.sin(p), zz], -1),
                  lambda zz, p: np.stack([-np.cos(p), -np.sin(p), np.zeros_like(p)], -1),
                  np.array([z - RIB_WIDTH / 2, z + RIB_WIDTH / 2]), phis)
        for zz, facing in ((z - RIB_WIDTH / 2, (0, 0, -1)), (z + RIB_WIDTH / 2, (0, 0, 1))):
            for p0, p1 in zip(phis[:-1], phis[1:]):
                pts = [(r * math.cos(p), VAULT_SPRING + r * math.sin(p), zz)
                       for r, p in ((r_in, p0), (r_in, p1), (VAULT_R, p1), (VAULT_R, p0))]
                b.polygon(pts, facing=facing)
        for x0, x1 in ((r_in, VAULT_R), (-VAULT_R, -r_in)):
            b.quad((x0, VAULT_SPRING, z - RIB_WIDTH / 2), (x1, VAULT_SPRING, z - RIB_WIDTH / 2),
                   (x1, VAULT_SPRING, z + RIB_WIDTH / 2), (x0, VAULT_SPRING, z + RIB_WIDTH / 2),
                   facing=(0, -1, 0))
    return b.mesh("shafts_and_ribs")


def _vault() -> Mesh:
    b = MeshBuilder()
    b.surface(lambda z, p: np.stack([VAULT_R * np.cos(p), VAULT_SPRING + VAULT_R * np.sin(p), z], -1),
              lambda z, p: np.stack([-np.cos(p), -np.sin(p), np.zeros_like(p)], -1),
              np.array(SUPPORTS[::-1]), np.linspace(0.0, math.pi, SEG_VAULT + 1))
    # the apse: a half cylinder and a quarter sphere beyond the nave's east end
    cylinder(b, (0.0, PLATFORM_Y, Z_EAST), VAULT_R, VAULT_SPRING - PLATFORM_Y, SEG_VAULT,
             caps=(False, False), inward=True, arc=(0.0, 180.0))
    # the same steps as the vault's end (polar) and the apse wall's top (azimuth)
    sphere_patch(b, (0.0, VAULT_SPRING, Z_EAST), VAULT_R, (0.0, 90.0), (0.0, 180.0),
                 (SEG_VAULT // 2, SEG_VAULT), inward=True)
    return b.mesh("vault_and_apse")


def _shell() -> Mesh:
    """Floor, aisle ceilings, outer walls and end walls, all facing in."""
    b = MeshBuilder()
    xs = (-AISLE_OUT, -NAVE_HALF - WALL, -NAVE_HALF, NAVE_HALF, NAVE_HALF + WALL, AISLE_OUT)
    for z0, z1 in zip(SUPPORTS[:-1], SUPPORTS[1:]):
        for x0, x1 in zip(xs[:-1], xs[1:]):
            b.quad((x0, 0, z0), (x1, 0, z0), (x1, 0, z1), (x0, 0, z1), facing=(0, 1, 0))
    for side in (-1.0, 1.0):
        xo, xw = side * AISLE_OUT, side * (NAVE_HALF + WALL)
        b.quad((xo, AISLE_TOP, Z_WEST), (xw, AISLE_TOP, Z_WEST), (xw, AISLE_TOP, Z_EAST),
               (xo, AISLE_TOP, Z_EAST), facing=(0, -1, 0))
        b.quad((xo, 0, Z_WEST), (xo, AISLE_TOP, Z_WEST), (xo, AISLE_TOP, Z_EAST),
               (xo, 0, Z_EAST), facing=(-side, 0, 0))
        # east walls of the aisles
        b.quad((xo, 0, Z_EAST), (xw, 0, Z_EAST), (xw, AISLE_TOP, Z_EAST), (xo, AISLE_TOP, Z_EAST),
               facing=(0, 0, 1))
    # west wall: the aisles' height across, the arcade walls' height over the
    # nave, and the vault's half disk
    b.quad((-AISLE_OUT, 0, Z_WEST), (AISLE_OUT, 0, Z_WEST), (AISLE_OUT, AISLE_TOP, Z_WEST),
           (-AISLE_OUT, AISLE_TOP, Z_WEST), facing=(0, 0, -1))
    xw = NAVE_HALF + WALL
    b.quad((-xw, AISLE_TOP, Z_WEST), (xw, AISLE_TOP, Z_WEST), (xw, VAULT_SPRING, Z_WEST),
           (-xw, VAULT_SPRING, Z_WEST), facing=(0, 0, -1))
    disk = [(VAULT_R * math.cos(p), VAULT_SPRING + VAULT_R * math.sin(p), Z_WEST)
            for p in np.linspace(0.0, math.pi, SEG_VAULT + 1)]
    b.polygon(disk, facing=(0, 0, -1))
    return b.mesh("shell")


def _chancel() -> Mesh:
    """Steps, platform and apse floor."""
    b = MeshBuilder()
    h = PLATFORM_HALF
    rise = PLATFORM_Y / 4.0
    for k in range(4):
        zf = STEPS_FRONT - STEP_RUN * k
        y0, y1 = rise * k, rise * (k + 1)
        b.quad((-h, y0, zf), (h, y0, zf), (h, y1, zf), (-h, y1, zf), facing=(0, 0, 1))
        zb = zf - STEP_RUN if k < 3 else Z_EAST
        b.quad((-h, y1, zf), (h, y1, zf), (h, y1, zb), (-h, y1, zb), facing=(0, 1, 0))
        for side in (-1.0, 1.0):
            b.quad((side * h, 0, zf), (side * h, y1, zf), (side * h, y1, zb), (side * h, 0, zb),
                   facing=(side, 0, 0))
    # the apse floor (half disk beyond the east end) and the notches beside it
    arc = [(VAULT_R * math.cos(p), PLATFORM_Y, Z_EAST - VAULT_R * math.sin(p))
           for p in np.linspace(0.0, math.pi, SEG_VAULT + 1)]
    b.polygon(arc, facing=(0, 1, 0))
    for side in (-1.0, 1.0):
        x0, x1 = side * h, side * VAULT_R
        b.quad((x0, 0, Z_EAST), (x1, 0, Z_EAST), (x1, PLATFORM_Y, Z_EAST),
               (x0, PLATFORM_Y, Z_EAST), facing=(0, 0, 1))
    return b.mesh("chancel")


def _balustrade() -> Mesh:
    b = MeshBuilder()
    z = PLATFORM_FRONT - 0.6
    top = PLATFORM_Y + 0.9
    for side in (-1.0, 1.0):
        xs = [side * (1.15 + 0.3 * k) for k in range(12)]
        for x in xs:
            cylinder(b, (x, PLATFORM_Y, z), 0.07, 0.9, SEG_BALUSTER, caps=(False, False))
        lo, hi = sorted((side * 0.9, side * 4.7))
        box(b, (lo, top, z - 0.1), (hi, top + 0.12, z + 0.1), faces="xXyYzZ")
        box(b, (lo, PLATFORM_Y, z - 0.12), (hi, PLATFORM_Y + 0.08, z + 0.12), faces="xXYzZ")
        for x in (side * 0.9, side * 4.7):
            box(b, (x - 0.12, PLATFORM_Y, z - 0.12), (x + 0.12, top + 0.2, z + 0.12),
                faces="xXYzZ")
    return b.mesh("balustrade")


def build() -> Scene:
    meshes = [_shell(), _columns(), _arcades(), _shafts_and_ribs(), _vault(), _chancel(),
              _balustrade()]
    return Scene(name="nave", meshes=meshes, camera=CAMERA)
