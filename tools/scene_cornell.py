"""The Cornell box of the SSAO sample.

A 10-unit room (x and z from -5 to 5, y from 0 to 10) open at the front (+z),
with a tall block and a sphere standing on the floor, after the classic
Cornell box (555 units, scaled to 10: the tall block 3 x 6 x 3 turned by 17
degrees at the back left; the short block replaced by a sphere, whose contact
point and smooth curvature are what SSAO finds hardest).

The walls are single sheets facing into the room (the camera never sees their
backs); the block and the sphere are closed solids facing out. The block is
flat-shaded, the sphere an icosphere of 5120 triangles with exact normals.
"""
from __future__ import annotations

from compositor.scene.model import Mesh, Scene
from compositor.scene.primitives import MeshBuilder, box, rotation_y, sphere, translation
from compositor.scene.camera import Camera

HALF = 5.0
HEIGHT = 10.0
BLOCK_SIZE = (3.0, 6.0, 3.0)
BLOCK_CENTRE = (-1.8, -1.6)          # (x, z) of the block's footprint centre
BLOCK_TURN = 17.0                    # degrees about +y
SPHERE_CENTRE = (2.0, 1.3)           # (x, z); it rests on the floor
SPHERE_RADIUS = 1.6
SPHERE_SUBDIVISIONS = 4              # 20 * 4^4 = 5120 triangles

CAMERA = Camera(position=(0.0, 5.0, 20.0), target=(0.0, 5.0, 0.0), fovy=45.0,
                near=0.1, far=400.0)


def _wall(name: str, corners, facing) -> Mesh:
    b = MeshBuilder()
    b.quad(*corners, facing=facing)
    return b.mesh(name)


def build() -> Scene:
    h, top = HALF, HEIGHT
    meshes = [
        _wall("floor", [(-h, 0, -h), (h, 0, -h), (h, 0, h), (-h, 0, h)], (0, 1, 0)),
        _wall("ceiling", [(-h, top, -h), (h, top, -h), (h, top, h), (-h, top, h)], (0, -1, 0)),
        _wall("back_wall", [(-h, 0, -h), (h, 0, -h), (h, top, -h), (-h, top, -h)], (0, 0, 1)),
        _wall("left_wall", [(-h, 0, -h), (-h, 0, h), (-h, top, h), (-h, top, -h)], (1, 0, 0)),
        _wall("right_wall", [(h, 0, -h), (h, 0, h), (h, top, h), (h, top, -h)], (-1, 0, 0)),
    ]
    sx, sy, sz = BLOCK_SIZE
    blk = MeshBuilder()
    box(blk, (-sx / 2, 0.0, -sz / 2), (sx / 2, sy, sz / 2),
        translation((BLOCK_CENTRE[0], 0.0, BLOCK_CENTRE[1])) @ rotation_y(BLOCK_TURN))
    meshes.append(blk.mesh("tall_block"))
    sph = MeshBuilder()
    sphere(sph, (SPHERE_CENTRE[0], SPHERE_RADIUS, SPHERE_CENTRE[1]), SPHERE_RADIUS,
           SPHERE_SUBDIVISIONS)
    meshes.append(sph.mesh("sphere"))
    return Scene(name="cornell", meshes=meshes, camera=CAMERA)
