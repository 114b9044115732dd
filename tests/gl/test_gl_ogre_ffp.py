"""OGRE's own fixed-function materials (no programs: OGRE's RTSS draws them,
here compositor.ffp) on OGRE's meshes, against OGRE 1.12's renders of them
(tests/data/ogre-ffp, made with tools/ogre_render.py)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from ogre_scene import MEDIA, psnr

from compositor.api import Resources
from compositor.resource_groups import ResourceConfig
from compositor.scene.camera import Camera
from compositor.scene.load import load_mesh
from compositor.scene.model import Light

REFS = Path(__file__).resolve().parents[1] / "data" / "ogre-ffp"
SIZE = (320, 240)

#: (reference, mesh, material or None for the mesh's own, camera, PSNR floor).
#: Floors sit a few dB under what was measured (README's table), over the
#: 30 dB bar of issue 12.
CASES = [
    ("ogrehead.png", "ogrehead.mesh", None, (60, 20, 90, 0, 0, 0), 68.0),
    ("knot_SphereMappedRustySteel.png", "knot.mesh", "Examples/SphereMappedRustySteel",
     (0, 0, 400, 0, 0, 0), 55.0),
    ("knot_TransparentBlue50.png", "knot.mesh", "Examples/TransparentBlue50",
     (0, 0, 400, 0, 0, 0), 58.0),
    ("cornell_BaseWhite.png", "cornell.mesh", "FFP/BaseWhite", (0, 5, 20, 0, 5, 0), 57.0),
    ("knot_CubeReflection.png", "knot.mesh", "FFP/CubeReflection", (0, 60, 400, 0, 0, 0), 90.0),
]


@pytest.fixture(scope="module")
def res(glctx):
    cfg = ResourceConfig.parse(MEDIA / "resources.cfg")
    cfg.groups["General"].add_location("FileSystem", REFS)
    r = Resources(cfg, context=glctx)
    yield r
    r.release()


@pytest.mark.skipif(not (MEDIA / "models").is_dir(), reason=f"OGRE's media are not at {MEDIA}")
@pytest.mark.parametrize("ref, mesh, material, camera, floor", CASES,
                         ids=[c[0].removesuffix(".png") for c in CASES])
def test_fixed_function_material_looks_as_ogre_draws_it(res, ref, mesh, material, camera,
                                                        floor):
    from PIL import Image
    cam = Camera(position=camera[:3], target=camera[3:], fovy=45, near=0.1, far=400)
    scene = load_mesh(MEDIA / "models" / mesh, cam, material=material)
    scene.background = (0.5, 0.5, 0.5, 1.0)
    scene.ambient = (0.2, 0.2, 0.2)
    scene.light = Light(direction=(0.3, -0.5, -1.0), space="world", diffuse=(0.8, 0.8, 0.8))
    with res.compile([], SIZE) as g:
        image = g.render(scene, time=0.0).image
        # every submesh's material was found and drawn with generated programs
        assert g.executor.scene_warnings == []
    expected = np.asarray(Image.open(REFS / ref).convert("RGB"), np.float64) / 255.0
    got = psnr(image, expected)
    assert got > floor, f"{ref}: {got:.2f} dB (floor {floor} dB)"


@pytest.mark.skipif(not (MEDIA / "models").is_dir(), reason=f"OGRE's media are not at {MEDIA}")
def test_a_graph_of_generated_quads_alone_shows_an_image_as_ogre_does(res):
    # FFP/ShowUpQuad's only pass is a fixed-function render_quad of an image
    # that says which way is up: OGRE draws it upright (v = 0 at the top)
    from PIL import Image
    cam = Camera(position=(0, 5, 20), target=(0, 5, 0), fovy=45, near=0.1, far=400)
    scene = load_mesh(MEDIA / "models" / "cornell.mesh", cam, material="FFP/BaseWhite")
    with res.compile(["FFP/ShowUpQuad"], SIZE) as g:
        image = g.render(scene, time=0.0).image
    expected = np.asarray(Image.open(REFS / "quad_ShowUp.png").convert("RGB"),
                          np.float64) / 255.0
    np.testing.assert_array_equal(np.round(image[..., :3] * 255), np.round(expected * 255))
