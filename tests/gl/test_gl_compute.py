"""Compute passes: ``pass compute`` of a compositor target running GLSL
compute programs, with texture units sampled or bound as images
(``unordered_access_mip``), checked against numpy; OGRE's own compute
program unchanged; and the errors of bad compute input."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from compositor.api import Resources
from compositor.errors import CompositorError, GraphError, ShaderError
from compositor.resource_groups import ResourceConfig

DATA = Path(__file__).resolve().parents[1] / "data"
CFG = DATA / "passes" / "resources.cfg"
SIZE = (64, 32)


@pytest.fixture(scope="module")
def res(glctx):
    r = Resources.from_cfg(CFG, context=glctx)
    assert not [d for d in r.diagnostics() if d.severity == "error"]
    yield r
    r.release()


def ramp(w: int, h: int, level: float) -> np.ndarray:
    """What ramp_cs.glsl stores, texel row y at index y."""
    x, y = np.meshgrid(np.arange(w), np.arange(h))
    return np.stack([x / w, y / h, np.full((h, w), level), np.ones((h, w))], -1)


def test_a_dispatch_stores_into_a_texture_the_output_reads(res):
    with res.compile("Test/Compute/Ramp", SIZE) as g:
        frame = g.render()
        assert not g.executor.ogre_v
        # the output is top row first; texel row 0 is the bottom (GL)
        np.testing.assert_array_equal(frame.image[::-1], ramp(*SIZE, 0.25).astype(np.float32))
        passes = frame.stats["passes"]
        assert [d["type"] for d in passes.values()] == ["compute", "render_quad"]
        assert passes["Test/Compute/Ramp:img#0:compute"]["material"] == "Test/Compute/Ramp"


def test_set_param_reaches_a_compute_program(res):
    with res.compile("Test/Compute/Ramp", SIZE) as g:
        assert "Test/Compute/Ramp:level" in g.params
        g.set_param("level", 0.75)
        np.testing.assert_array_equal(g.render().image[::-1, :, 2], 0.75)


def test_a_dispatch_samples_one_texture_and_stores_into_another(res):
    w, h = SIZE
    with res.compile("Test/Compute/Double", SIZE) as g:
        image = g.render().image[::-1]
        src, = [p for p in g.plan.passes if p.name == "Test/Compute/Double:src#0:render_quad"]
        comp, = [p for p in g.plan.passes if p.type == "compute"]
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    gradient = np.zeros((h, w, 4), np.float32)
    gradient[..., 0], gradient[..., 1], gradient[..., 2], gradient[..., 3] = (
        u[None, :], v[:, None], 0.25, 1.0)
    np.testing.assert_allclose(image, 2.0 * gradient, atol=1e-6)
    # the frame graph's declarations: the sampled texture is read, the image
    # read and written (a dispatch may store into part of it)
    assert {v.surface.name for v in comp.reads} == {"Test/Compute/Double:src",
                                                    "Test/Compute/Double:dst"}
    (wrote,) = comp.writes
    assert wrote.surface.name == "Test/Compute/Double:dst" and wrote.base is not None
    assert src.writes[0].readers == [comp]


def test_a_dispatch_nothing_reads_is_culled(res):
    plan = res.plan("Test/Compute/Unread", SIZE)
    culled = [p for p in plan.passes if p.culled]
    assert [p.name for p in culled] == ["Test/Compute/Unread:img#1:compute"]
    assert "nothing reads what it writes to Test/Compute/Unread:unread" in culled[0].reason
    unread = plan.texture("Test/Compute/Unread:unread").surfaces[0]
    assert not unread.needed and not unread.segments


def test_a_compute_program_that_fails_to_compile_names_the_program_and_line(res):
    with pytest.raises(ShaderError) as err:
        res.compile("Test/Compute/Broken", SIZE)
    e = err.value
    assert e.program == "Test/Compute/Broken"
    assert e.source_file.endswith("broken_cs.glsl") and e.source_line == 7
    assert "undeclared_colour" in str(e)
    assert str(e).count("\n") == 0 and "compute.material:" in str(e)


def test_thread_groups_beyond_gl_limits_is_a_located_error(res):
    with pytest.raises(GraphError) as err:
        res.compile("Test/Compute/TooManyGroups", SIZE)
    text = str(err.value)
    assert text.count("\n") == 0
    assert "compute.compositor:131:31" in text
    assert "X is 70000" in text and "GL_MAX_COMPUTE_WORK_GROUP_COUNT" in text


def test_a_draw_material_in_a_compute_pass_is_a_located_error(glctx, tmp_path):
    (tmp_path / "bad.compositor").write_text(
        "compositor Bad\n{\n    technique\n    {\n        texture img 8 8 PF_FLOAT32_RGBA\n"
        "        target img\n        {\n            pass compute\n            {\n"
        "                material Test/Compute/Copy\n                input 0 img\n"
        "            }\n        }\n        target_output\n        {\n"
        "            pass render_quad\n            {\n                material Test/Compute/Copy\n"
        "                input 0 img\n            }\n        }\n    }\n}\n")
    cfg = ResourceConfig.parse(CFG)
    cfg.groups["General"].add_location("FileSystem", tmp_path)
    with Resources(cfg, context=glctx) as r:
        # located at the material's pass, which has no compute program
        with pytest.raises(CompositorError, match=r"compute\.material:62:9: error: material "
                                                  r"'Test/Compute/Copy' has no technique .* has "
                                                  r"a pass without a compute program"):
            r.compile("Bad", (8, 8))


def test_an_unknown_pass_type_is_a_located_error(glctx, tmp_path):
    (tmp_path / "typo.compositor").write_text(
        "compositor Typo\n{\n    technique\n    {\n        target_output\n        {\n"
        "            pass computee\n            {\n            }\n        }\n    }\n}\n")
    cfg = ResourceConfig.parse(CFG)
    cfg.groups["General"].add_location("FileSystem", tmp_path)
    with Resources(cfg, context=glctx) as r:
        (d,) = [d for d in r.diagnostics() if d.severity == "error"]
        text = str(d)
    assert "typo.compositor:7:18" in text and "unknown pass type 'computee'" in text
    assert "compute" in text.split("expected", 1)[1] and text.count("\n") == 0


# --------------------------------------------------------------------------
# OGRE's compute program (../shared/ogre-media), unchanged
# --------------------------------------------------------------------------

def ogre_cs(roll: float) -> np.ndarray:
    """What OGRE's ComputeCS.glsl stores at texel (x, y) of a 256x256 image in
    16x16 groups of 16x16, as rgba8 (rounded to 1/255), row y at index y."""
    x, y = np.meshgrid(np.arange(256), np.arange(256))
    local = np.hypot((x % 16 - 8) / 8.0, (y % 16 - 8) / 8.0)
    glob = np.sin((x // 16 + y // 16) * 0.1 + roll) * 0.5
    rg = np.clip(1.0 - glob * local, 0.0, 1.0)
    out = np.stack([rg, rg, np.ones_like(rg), np.ones_like(rg)], -1)
    return np.round(out * 255.0) / 255.0


def test_ogre_compute_program_runs_unchanged(glctx):
    from shared_paths import SHARED
    media = SHARED / "ogre-media"
    if not (media / "resources.cfg").is_file():
        pytest.skip(f"OGRE's media are not at {media}")
    cfg = ResourceConfig.parse(media / "resources.cfg")
    cfg.groups["General"].add_location("FileSystem", DATA / "compute_ogre")
    with Resources(cfg, context=glctx) as r:
        with r.compile("Test/OgreCompute", (32, 32), keep=["ImageData"]) as g:
            g.render()
            texels = g.render().texture("ImageData")
            ogre_v = g.executor.ogre_v
    assert not ogre_v
    # read back top row first; the dispatch's row y is texel row y (bottom up)
    np.testing.assert_allclose(texels[::-1], ogre_cs(0.5), atol=0.5 / 255 + 1e-6)
