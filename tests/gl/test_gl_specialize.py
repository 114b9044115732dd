"""Specialisation constants (compositor/gl/specialize.py): a uniform named by
``#pragma compositor specialize`` is compiled in as a define with the value
the pass gives it, and set_param swaps the pass's program for the variant.

The probe shader (a tiny test shader) writes what it sees: the define's value
(or the uniform's without it), whether the define exists, the integer
companion (or -1) and an ordinary uniform.
"""
from __future__ import annotations

import numpy as np
import pytest
from graph_defs import compositor, material, named, output, program, quad, target, tex

from compositor.errors import ShaderError
from compositor.gl.specialize import PREFIX, defines_for

PROBE = """#version 330 core
#pragma compositor specialize cLevel
uniform float cLevel;
uniform float cGain;
out vec4 fragColour;
void main() {
#ifdef COMPOSITOR_SPEC_cLevel
    float level = COMPOSITOR_SPEC_cLevel;
    float tag = 1.0;
#else
    float level = cLevel;
    float tag = 0.0;
#endif
#ifdef COMPOSITOR_SPEC_cLevel_INT
    float whole = float(COMPOSITOR_SPEC_cLevel_INT);
#else
    float whole = -1.0;
#endif
    fragColour = vec4(level, tag, whole, cGain);
}
"""

#: The define and the uniform side by side: the literal must be the float the
#: uniform holds, bit for bit.
BOTH = """#version 330 core
#pragma compositor specialize cLevel
uniform float cLevel;
uniform float cGain;
out vec4 fragColour;
void main() { fragColour = vec4(COMPOSITOR_SPEC_cLevel, cLevel, 0.0, cGain); }
"""

#: An int and a bool: their literals, and an #if on the int (the preprocessor
#: takes integers only).
TYPED = """#version 330 core
#pragma compositor specialize cCount cOn  // counts and switches
uniform int cCount;
uniform bool cOn;
out vec4 fragColour;
void main() {
#if COMPOSITOR_SPEC_cCount_INT > 2
    float big = 1.0;
#else
    float big = 0.0;
#endif
    fragColour = vec4(float(COMPOSITOR_SPEC_cCount), COMPOSITOR_SPEC_cOn ? 1.0 : 0.0, big,
                      float(COMPOSITOR_SPEC_cOn_INT));
}
"""


def _resources(make_resources, tmp_path, files: dict[str, str], *defs):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    return make_resources(*defs, locations=[tmp_path])


def _probe(make_resources, tmp_path, *materials, source=PROBE, extra=()):
    prog = program("T/Probe_fp", "fragment", "probe_fp.glsl")
    return _resources(make_resources, tmp_path, {"probe_fp.glsl": source}, prog,
                      *materials, *extra)


def _level(name="T/Level", level=2.0, gain=0.25):
    return material(name, "T/Probe_fp", params=[named("cLevel", "float", level),
                                                named("cGain", "float", gain)])


def _pass(g, material_name="T/Level"):
    return next(pp for pp in g.executor._all_prepared() if pp.material == material_name)


def test_the_pass_value_is_a_define_the_shader_sees(make_resources, tmp_path):
    res = _probe(make_resources, tmp_path, _level(), extra=[
        compositor("C", output(quad("T/Level")))])
    with res.compile(["C"], (4, 4)) as g:
        np.testing.assert_array_equal(g.render().image[1, 1], [2.0, 1.0, 2.0, 0.25])
        text = _pass(g).cp.stages["fragment"].text
        assert f"#define {PREFIX}cLevel 2.0\n" in text
        assert f"#define {PREFIX}cLevel_INT 2\n" in text
        # inserted where the other defines go: right after #version
        assert text.splitlines()[0] == "#version 330 core"


def test_switching_value_swaps_the_variant_and_back_reuses_it(make_resources, tmp_path):
    res = _probe(make_resources, tmp_path, _level(), extra=[
        compositor("C", output(quad("T/Level")))])
    cache = res.caches.programs
    with res.compile(["C"], (4, 4)) as g:
        first = g.render().image[1, 1].copy()
        variant2 = _pass(g).cp
        compiled = cache.compiled
        g.set_param("cLevel", 3.0)
        np.testing.assert_array_equal(g.render().image[1, 1], [3.0, 1.0, 3.0, 0.25])
        assert cache.compiled == compiled + 1 and _pass(g).cp is not variant2
        g.set_param("cLevel", 3.0)              # the same value compiles nothing
        assert cache.compiled == compiled + 1
        g.set_param("cLevel", 2.0)              # back: the cached variant
        np.testing.assert_array_equal(g.render().image[1, 1], first)
        assert cache.compiled == compiled + 1 and _pass(g).cp is variant2
        # a fraction is compiled in too, but has no whole-number companion
        g.set_param("cLevel", 0.1)
        np.testing.assert_array_equal(g.render().image[1, 1],
                                      np.float32([0.1, 1.0, -1.0, 0.25]))


def test_overrides_and_other_constants_survive_the_swap(make_resources, tmp_path):
    res = _probe(make_resources, tmp_path, _level(), extra=[
        compositor("C", output(quad("T/Level")))])
    with res.compile(["C"], (4, 4)) as g:
        g.render()
        g.set_param("cGain", 0.75)
        g.set_param("cLevel", 5.0)
        np.testing.assert_array_equal(g.render().image[1, 1], [5.0, 1.0, 5.0, 0.75])
        g.set_param("cLevel", 2.0)
        np.testing.assert_array_equal(g.render().image[1, 1], [2.0, 1.0, 2.0, 0.75])
        g.set_param("cLevel", 6.0)
        g.rebuild()             # a rebuild's passes get the overrides: the variant too
        np.testing.assert_array_equal(g.render().image[1, 1], [6.0, 1.0, 6.0, 0.75])


def test_passes_sharing_a_program_keep_their_own_values(make_resources, tmp_path):
    """Two materials of one program: each pass its variant; a material's
    set_param moves only its pass, and equal values share one program."""
    chain = compositor("C", target("a", quad("T/A")), target("b", quad("T/B")),
                       output(quad("T/Add", (0, "a"), (1, "b"))),
                       textures=[tex("a"), tex("b")])
    res = _probe(make_resources, tmp_path, _level("T/A", 2.0, 0.25), _level("T/B", 3.0, 0.5),
                 extra=[chain])
    cache = res.caches.programs
    with res.compile(["C"], (4, 4)) as g:
        np.testing.assert_array_equal(g.render().image[1, 1], [5.0, 2.0, 5.0, 0.75])
        a, b = _pass(g, "T/A"), _pass(g, "T/B")
        assert a.cp is not b.cp
        compiled = cache.compiled
        g.set_param("T/A:cLevel", 3.0)          # B's variant: compiled already
        np.testing.assert_array_equal(g.render().image[1, 1], [6.0, 2.0, 6.0, 0.75])
        assert a.cp is b.cp and cache.compiled == compiled
        g.set_param("cLevel", 4.0)              # both, one compile
        np.testing.assert_array_equal(g.render().image[1, 1], [8.0, 2.0, 8.0, 0.75])
        assert a.cp is b.cp and cache.compiled == compiled + 1


def test_the_literal_is_the_float_the_uniform_holds(make_resources, tmp_path):
    res = _probe(make_resources, tmp_path, _level(), source=BOTH,
                 extra=[compositor("C", output(quad("T/Level")))])
    with res.compile(["C"], (2, 2)) as g:
        for v in (0.1, 1.0 / 3.0, -2.5, 1e-8, 3.4e38, 16777217.0, -0.0, 7.0):
            g.set_param("cLevel", v)
            px = g.render().image[0, 0]
            assert px[0].tobytes() == px[1].tobytes() == np.float32(v).tobytes(), v


def test_ints_and_bools_are_literals_of_their_type(make_resources, tmp_path):
    prog = program("T/Typed_fp", "fragment", "typed_fp.glsl")
    m = material("T/Typed", "T/Typed_fp", params=[named("cCount", "int", 3),
                                                  named("cOn", "int", 1)])
    res = _resources(make_resources, tmp_path, {"typed_fp.glsl": TYPED}, prog, m,
                     compositor("C", output(quad("T/Typed"))))
    with res.compile(["C"], (2, 2)) as g:
        np.testing.assert_array_equal(g.render().image[0, 0], [3.0, 1.0, 1.0, 1.0])
        g.set_param("cCount", 2)
        g.set_param("cOn", 0)
        np.testing.assert_array_equal(g.render().image[0, 0], [2.0, 0.0, 0.0, 0.0])


def test_a_value_no_literal_holds_stays_on_the_uniform_path(make_resources, tmp_path):
    res = _probe(make_resources, tmp_path, _level(), extra=[
        compositor("C", output(quad("T/Level")))])
    with res.compile(["C"], (2, 2)) as g:
        g.render()
        # Graph.set_param refuses NaN itself; the executor's path is the one a
        # script's value takes
        g.executor.set_param("cLevel", float("inf"))
        px = g.render().image[0, 0]
        assert px[0] == np.inf and px[1] == 0.0 and px[2] == -1.0


def test_a_uniform_the_pass_does_not_set_is_not_specialised(make_resources, tmp_path):
    m = material("T/Level", "T/Probe_fp", params=[named("cGain", "float", 0.5)])
    res = _probe(make_resources, tmp_path, m, extra=[compositor("C", output(quad("T/Level")))])
    with res.compile(["C"], (2, 2)) as g:
        np.testing.assert_array_equal(g.render().image[0, 0], [0.0, 0.0, -1.0, 0.5])
        assert f"#define {PREFIX}" not in _pass(g).cp.stages["fragment"].text


@pytest.mark.parametrize("pragma, message", [
    ("#pragma compositor specialize cLevel cMissing",
     r"probe_fp.glsl:2\).*specialize cMissing: the program declares no uniform 'cMissing' "
     r"\(expected a scalar or vector uniform it declares: cGain, cLevel\)"),
    ("#pragma compositor specialise cLevel",
     r"probe_fp.glsl:2\).*expected '#pragma compositor specialize NAME"),
    ("#pragma compositor specialize cLevel cMatrix",
     r"probe_fp.glsl:2\).*'cMatrix' is a mat4; only scalar and vector uniforms"),
    # the copy declaration (copy elision) names a sampler of the program
    ("#pragma compositor copy cLevel",
     r"probe_fp.glsl:2\).*copy cLevel: the program declares it as a float \(expected one of "
     r"its samplers: none\)"),
    ("#pragma compositor copy sNowhere",
     r"probe_fp.glsl:2\).*copy sNowhere: the program declares no uniform of that name"),
])
def test_a_bad_pragma_is_an_error_at_its_line(make_resources, tmp_path, pragma, message):
    source = PROBE.replace("#pragma compositor specialize cLevel", pragma).replace(
        "uniform float cGain;", "uniform float cGain;\nuniform mat4 cMatrix;")
    res = _probe(make_resources, tmp_path, _level(), source=source,
                 extra=[compositor("C", output(quad("T/Level")))])
    with pytest.raises(ShaderError, match=message):
        res.compile(["C"], (2, 2))


def test_a_pragma_in_an_included_file_names_that_file(make_resources, tmp_path):
    (tmp_path / "spec_inc.glsl").write_text("// helpers\n#pragma compositor specialize cNope\n")
    source = PROBE.replace("#pragma compositor specialize cLevel",
                           '#include "spec_inc.glsl"')
    res = _probe(make_resources, tmp_path, _level(), source=source,
                 extra=[compositor("C", output(quad("T/Level")))])
    with pytest.raises(ShaderError, match=r"spec_inc.glsl:2\).*no uniform 'cNope'"):
        res.compile(["C"], (2, 2))


def test_idle_variants_are_bounded_per_program(make_resources, tmp_path):
    """Dragging a slider through many values keeps the last few variants, not
    every one (the cache's other idle programs stay)."""
    res = _probe(make_resources, tmp_path, _level(), extra=[
        compositor("C", output(quad("T/Level")))])
    cache = res.caches.programs
    cache.keep_variants = 3
    with res.compile(["C"], (2, 2)) as g:
        g.render()
        family = _pass(g).cp.family
        for v in range(10, 20):
            g.set_param("cLevel", float(v))
        kin = [cp for cp in cache._cache.values() if cp.family == family]
        assert len(kin) == 4                   # the one in use and 3 idle
        compiled = cache.compiled
        g.set_param("cLevel", 18.0)            # recent: kept
        assert cache.compiled == compiled
        g.set_param("cLevel", 10.0)            # old: compiled again
        assert cache.compiled == compiled + 1
        np.testing.assert_array_equal(g.render().image[0, 0], [10.0, 1.0, 10.0, 0.25])


def test_defines_for_values_no_literal_holds():
    assert defines_for("x", "float", float("nan")) == {}
    assert defines_for("x", "float", (1.0, 2.0)) == {}     # packing says what is wrong
    assert defines_for("x", "float", -3.0) == {PREFIX + "x": "(-3.0)", PREFIX + "x_INT": "(-3)"}
    assert defines_for("v", "vec3", (1.0, 0.5)) == {PREFIX + "v": "vec3(1.0, 0.5, 0.0)"}
    assert defines_for("u", "uint", 7) == {PREFIX + "u": "7u", PREFIX + "u_INT": "7"}


def test_a_scene_draw_swaps_its_variant_too(make_resources, tmp_path):
    """render_scene's draws hold a vertex array of the program: the swap gives
    them the variant's (else GL would draw with the old program)."""
    from graph_defs import clear, scene_pass, simple_scene

    m = material("T/SceneLevel", "T/Probe_fp", vp="T/GBuf_vp", depth_check=True,
                 depth_write=True, params=[named("cLevel", "float", 2.0),
                                           named("cGain", "float", 0.5)])
    res = _probe(make_resources, tmp_path, m,
                 extra=[compositor("S", output(clear(), scene_pass()))])
    scene = simple_scene("T/SceneLevel")
    cache = res.caches.programs
    with res.compile(["S"], (8, 8)) as g:
        np.testing.assert_array_equal(g.render(scene).image[4, 4], [2.0, 1.0, 2.0, 0.5])
        compiled = cache.compiled
        g.set_param("cLevel", 4.0)
        np.testing.assert_array_equal(g.render(scene).image[4, 4], [4.0, 1.0, 4.0, 0.5])
        g.set_param("cLevel", 2.0)
        np.testing.assert_array_equal(g.render(scene).image[4, 4], [2.0, 1.0, 2.0, 0.5])
        assert cache.compiled == compiled + 1


def test_a_compute_dispatch_swaps_its_variant_too(glctx, tmp_path):
    """A compute pass's dispatch holds the program it runs: the swap gives it
    the variant (tests/data/passes' ramp with its level compiled in)."""
    import shutil
    from pathlib import Path

    from compositor.api import Resources

    data = Path(__file__).resolve().parents[1] / "data" / "passes"
    shutil.copytree(data, tmp_path / "passes")
    common = Path(__file__).resolve().parents[2] / "shaders" / "Common"
    (tmp_path / "passes" / "resources.cfg").write_text(
        f"[General]\nFileSystem=.\nFileSystem={common}\n")
    ramp = tmp_path / "passes" / "ramp_cs.glsl"
    text = ramp.read_text().replace("uniform float level;",
                                    "#pragma compositor specialize level\nuniform float level;")
    # the compiled-in value, so a dispatch with the old program would show 0.25
    ramp.write_text(text.replace("level, 1.0));", "COMPOSITOR_SPEC_level, 1.0));"))
    res = Resources.from_cfg(tmp_path / "passes" / "resources.cfg", context=glctx)
    try:
        with res.compile("Test/Compute/Ramp", (64, 32)) as g:
            np.testing.assert_array_equal(g.render().image[..., 2], 0.25)
            g.set_param("level", 0.75)
            np.testing.assert_array_equal(g.render().image[..., 2], 0.75)
    finally:
        res.release()
