"""The parameter panel's rows for compiled graphs (headless GL)."""
from __future__ import annotations

import moderngl
import pytest

from compositor.api import Resources
from compositor.gl.context import shared_context
from compositor.viewer.app import ShutdownReport
from compositor.viewer.params import defaults, graph_params
from compositor.ssao.choices import sample_chain, sample_specs


@pytest.fixture(scope="module")
def res():
    r = Resources.from_cfg(context=shared_context())
    yield r
    r.release()


def rows_of(res, technique, filter, scene=None):
    with res.compile(sample_chain(res.catalog, technique, filter), (32, 24)) as g:
        if scene is not None:
            g.render(scene)
        return graph_params(g.plan, res.catalog, g.params, scene), set(g.params)


def test_crytek_rows_are_its_uniforms_with_the_samples_sliders(res):
    rows, accepted = rows_of(res, "Crytek", "NoFilter")
    SPECS = sample_specs(res.catalog)
    by = {r.uniform: r for r in rows}
    assert set(by) == {n for n in accepted if ":" not in n}     # samplers are not rows
    assert "sNormalDepth" not in by
    for name in ("cSampleInScreenspace", "cSampleLengthScreenSpace", "cSampleLengthWorldSpace",
                 "cOffsetScale", "cDefaultAccessibility", "cEdgeHighlight"):
        got, want = by[name].spec, SPECS[name]
        # The slider the materials declare (the sample adds only its metadata).
        assert (got.label, got.lo, got.hi, got.scale, got.kind, got.default, got.declared) == \
            (want.label, want.lo, want.hi, want.scale, want.kind, want.default, True)
        assert by[name].default == pytest.approx(SPECS[name].default_uniform)
        assert by[name].materials == ["SSAO/Crytek"] and by[name].compositors == ["SSAO/Crytek"]
    assert by["cSampleCount"].spec.kind == "int"
    assert defaults(rows)["cSampleLengthScreenSpace"] == pytest.approx(0.06)


def test_a_uniform_materials_set_differently_gets_a_row_per_material(res):
    rows, _ = rows_of(res, "HorizonBased", "CrossBilateralFilter")
    names = [r.uniform for r in rows]
    directions = [n for n in names if n.endswith(":cDirection")]
    assert len(directions) == 2 and "cDirection" not in names
    values = {r.default for r in rows if r.uniform in directions}
    assert values == {(1.0, 0.0), (0.0, 1.0)}
    shared = next(r for r in rows if r.uniform == "cPhotometricExponent")
    assert len(shared.materials) == 2 and shared.compositors == ["SSAO/Post/CrossBilateralFilter"]
    # Rows follow the chain: the technique's before the filter's.
    assert names.index("cAngleBias") < names.index("cPhotometricExponent")


def test_scene_materials_are_walked_too(tmp_path):
    """A scene pass's material (found through the scene's meshes) has rows too."""
    import numpy as np

    from compositor.scene.model import Mesh, Scene
    (tmp_path / "s_vp.glsl").write_text(
        "#version 330\nin vec4 vertex;\nuniform mat4 wvp;\n"
        "void main() { gl_Position = wvp * vertex; }\n")
    (tmp_path / "s_fp.glsl").write_text(
        "#version 330\nuniform float cTint;\nout vec4 c;\nvoid main() { c = vec4(cTint); }\n")
    (tmp_path / "s.material").write_text(
        "vertex_program S/vp glsl { source s_vp.glsl\n"
        "  default_params { param_named_auto wvp worldviewproj_matrix } }\n"
        "fragment_program S/fp glsl { source s_fp.glsl }\n"
        "material Tinted { technique { pass { vertex_program_ref S/vp {}\n"
        "  fragment_program_ref S/fp { param_named cTint float 0.25 } } } }\n")
    (tmp_path / "s.compositor").write_text(
        "compositor Plain { technique { target_output { pass clear {}\n"
        "  pass render_scene {} } } }\n")
    mesh = Mesh("tri", np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32),
                np.array([[0, 0, 1]] * 3, np.float32), np.array([[0, 1, 2]], np.uint32),
                material="Tinted")
    scene = Scene("one", [mesh])
    with Resources.from_paths(tmp_path, context=shared_context()) as r:
        with r.compile("Plain", (16, 16)) as g:
            before = graph_params(g.plan, r.catalog, g.params, scene)
            g.render(scene)                 # scene materials are made ready now
            rows = graph_params(g.plan, r.catalog, g.params, scene)
    assert before == []                     # the graph did not take the name yet
    assert [(x.uniform, x.default, x.materials) for x in rows] == [("cTint", 0.25, ["Tinted"])]


def test_moderngl_keeps_the_program_of_a_failed_compile():
    """Why ShutdownReport allows one program name per failed compile: moderngl
    5.13 creates the program object and does not delete it when a shader
    fails to compile. If this starts failing, moderngl fixed it: drop the
    allowance in compositor.viewer.app.ShutdownReport."""
    glctx = shared_context()
    ctx, raw = glctx.ctx, glctx.raw
    if not raw.available:
        pytest.skip("no raw GL entry points to count program names")
    before = raw.count_names("program", 4096)
    with pytest.raises(moderngl.Error):
        ctx.program(vertex_shader="#version 330\nvoid main() { gl_Position = vec4(0.0); }",
                    fragment_shader="#version 330\nthis is not GLSL;\nvoid main() {}")
    assert raw.count_names("program", 4096) == before + 1
    assert ctx.error == "GL_NO_ERROR"


def test_shutdown_report_allowance():
    zero = {k: 0 for k in ("texture", "buffer", "framebuffer", "vertex_array", "program",
                           "sampler", "query")}
    assert ShutdownReport(zero, zero, "GL_NO_ERROR").clean
    leaked = dict(zero, program=1)
    assert not ShutdownReport(zero, leaked, "GL_NO_ERROR").clean
    assert ShutdownReport(zero, leaked, "GL_NO_ERROR", failed_compiles=1).clean
    assert not ShutdownReport(dict(zero, texture=1), zero, "GL_NO_ERROR", 5).clean
    assert not ShutdownReport(zero, zero, "GL_INVALID_OPERATION").clean
    assert ShutdownReport(dict(zero, query=3), zero, "GL_NO_ERROR").clean   # see tracker docs


def test_the_ssao_preset_names_the_ogre_sliders_and_the_tooltip_says_declared_or_guessed(res):
    from compositor.viewer.ssao_preset import SsaoPreset
    from compositor.viewer.panel import tooltip

    preset = SsaoPreset()
    rows, _ = rows_of(res, "HorizonBased", "CrossBilateralFilter")
    for r in rows:
        r.spec = preset.annotate(r.uniform.rpartition(":")[2], r.spec)
    by = {r.uniform: r for r in rows}
    angle = by["cAngleBias"]
    assert angle.spec.reference == "angle bias (radians)" and angle.spec.declared
    text = tooltip(angle, 0.3)
    assert "OGRE sample: angle bias (radians)" in text and "declared range 0 to 1.5708" in text
    direction = next(r for r in rows if r.uniform.endswith(":cDirection"))
    assert direction.spec.reference == "" and "range guessed" in tooltip(direction, (1.0, 0.0))
    # The preset's chain is the sample's.
    from compositor.viewer.state import ViewerState

    state = ViewerState.initial(preset.picks(res.catalog, technique="Crytek",
                                             filter="BoxFilter"), ["cornell"], "cornell")
    assert [e.compositor for e in preset.chain(res.catalog, state.picks).entries
            if e.enabled] == \
        ["SSAO/GBuffer", "SSAO/Crytek", "SSAO/Post/BoxFilter"]
