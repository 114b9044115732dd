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
from compositor.scene.model import Fog, Light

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


#: (compositor of ffp.compositor, reference, time, PSNR floor): fixed-function
#: quads of animated texture units at a fixed time, against OGRE's render at
#: that time (tools/ogre_render.py --time), and of 1D and 3D units. Floors sit
#: under what was measured (README's table; "identical" ones at 80 dB).
QUADS = [
    ("FFP/ScrollAnimQuad", "quad_ScrollAnim.png", 1.3, 80.0),
    ("FFP/RotateAnimQuad", "quad_RotateAnim.png", 1.3, 85.0),
    ("FFP/WaveScrollQuad", "quad_WaveScroll.png", 1.3, 80.0),
    ("FFP/WaveScaleQuad", "quad_WaveScale.png", 1.3, 80.0),
    ("FFP/WaveRotateQuad", "quad_WaveRotate.png", 1.3, 90.0),
    ("FFP/AnimShortQuad", "quad_AnimShort.png", 1.3, 80.0),
    ("FFP/AnimLongQuad", "quad_AnimLong.png", 1.3, 80.0),
    ("FFP/OneDQuad", "quad_OneD.png", 0.0, 80.0),
    ("FFP/ThreeDQuad", "quad_ThreeD.png", 0.0, 80.0),
]


@pytest.mark.skipif(not (MEDIA / "models").is_dir(), reason=f"OGRE's media are not at {MEDIA}")
@pytest.mark.parametrize("chain, ref, time, floor", QUADS, ids=[q[0] for q in QUADS])
def test_animated_units_at_a_fixed_time_look_as_ogre_draws_them(res, chain, ref, time, floor):
    from PIL import Image
    cam = Camera(position=(0, 5, 20), target=(0, 5, 0), fovy=45, near=0.1, far=400)
    scene = load_mesh(MEDIA / "models" / "cornell.mesh", cam, material="FFP/BaseWhite")
    with res.compile([chain], SIZE) as g:
        image = g.render(scene, time=time).image
    expected = np.asarray(Image.open(REFS / ref).convert("RGB"), np.float64) / 255.0
    got = psnr(image, expected)
    print(f"{chain}: {got:.2f} dB")
    assert got > floor, f"{ref}: {got:.2f} dB (floor {floor} dB)"


#: (reference, material (of ffp.material, or OGRE's corpus), the scene's fog,
#: time, PSNR floor): the knot, camera 0,60,400 (tools/ogre_render.py --mesh
#: knot.mesh [--fog ...] [--time ...]).
FOG = (0.7, 0.75, 0.8)
KNOTS = [
    ("knot_EnvPlanar.png", "FFP/EnvPlanar", Fog(), 0.0, 55.0),
    ("knot_EnvNormal.png", "FFP/EnvNormal", Fog(), 0.0, 90.0),
    ("knot_FogLinear.png", "FFP/Fogged", Fog("linear", FOG, 0.0, 300.0, 520.0), 0.0, 75.0),
    ("knot_FogExp.png", "FFP/Fogged", Fog("exp", FOG, 0.003), 0.0, 85.0),
    ("knot_FogExp2.png", "FFP/Fogged", Fog("exp2", FOG, 0.0025), 0.0, 80.0),
    # the pass's fog_override exp replaces the scene's linear fog
    ("knot_FogOverride.png", "FFP/FogOverride", Fog("linear", FOG, 0.0, 300.0, 520.0), 0.0,
     85.0),
    # OGRE's own materials that wave_xform kept from generating
    ("knot_WaterStream.png", "Examples/WaterStream", Fog(), 1.3, 60.0),
    ("knot_TextureEffect1.png", "Examples/TextureEffect1", Fog(), 1.3, 60.0),
    ("knot_TransparentTest.png", "Examples/TransparentTest", Fog(), 1.3, 60.0),
]


@pytest.mark.skipif(not (MEDIA / "models").is_dir(), reason=f"OGRE's media are not at {MEDIA}")
@pytest.mark.parametrize("ref, material, fog, time, floor", KNOTS,
                         ids=[k[0][5:-4] for k in KNOTS])
def test_env_maps_fog_and_waves_look_as_ogre_draws_them(res, ref, material, fog, time, floor):
    from PIL import Image
    cam = Camera(position=(0, 60, 400), target=(0, 0, 0), fovy=45, near=0.1, far=400)
    scene = load_mesh(MEDIA / "models" / "knot.mesh", cam, material=material)
    scene.background = (0.5, 0.5, 0.5, 1.0)
    scene.ambient = (0.2, 0.2, 0.2)
    scene.light = Light(direction=(0.3, -0.5, -1.0), space="world", diffuse=(0.8, 0.8, 0.8))
    scene.fog = fog
    with res.compile([], SIZE) as g:
        image = g.render(scene, time=time).image
        assert g.executor.scene_warnings == []
    expected = np.asarray(Image.open(REFS / ref).convert("RGB"), np.float64) / 255.0
    got = psnr(image, expected)
    print(f"{ref}: {got:.2f} dB")
    assert got > floor, f"{ref}: {got:.2f} dB (floor {floor} dB)"
