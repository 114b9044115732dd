"""Compositor logic in Python (compositor.logic): listeners made per
compositor instance, set up once and called every frame before each of
their render_quad passes, with per-pass material parameters; clear errors
for an unknown logic and for one that raises."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from graph_defs import compositor, material, output, quad, target, tex, unit

from compositor import logic
from compositor.errors import CompositorError, GraphError


def _with_logic(comp, name: str, ids: dict[int, int] | None = None):
    """``comp`` with ``compositor_logic name``; ``ids``: pass index -> identifier
    (passes numbered over all targets in order)."""
    tech = comp.techniques[0]
    k = 0
    for t in tech.targets:
        for i, p in enumerate(t.passes):
            if ids and k in ids:
                t.passes[i] = replace(p, identifier=ids[k])
            k += 1
    tech.compositor_logic = name
    return comp


@pytest.fixture
def registered():
    names = []

    def reg(name, lg):
        logic.register(name, lg)
        names.append(name)
    yield reg
    for n in names:
        logic.unregister(n)


class Recorder(logic.Listener):
    """Sets colour per pass from its identifier, counts the calls."""

    made: list["Recorder"] = []

    def __init__(self, instance: logic.CompositorInstance) -> None:
        self.instance = instance
        self.setups: list[int] = []
        self.renders: list[int] = []
        self.created = 0
        Recorder.made.append(self)

    def notify_resources_created(self, instance):
        self.created += 1

    def notify_material_setup(self, pass_id, material):
        self.setups.append(pass_id)
        if pass_id:                     # the output pass (T/Add) has no identifier
            assert "colour" in material.uniforms()
            material.set("colour", (0.0, 0.0, 0.0, 0.0))

    def notify_material_render(self, pass_id, material):
        self.renders.append(pass_id)
        if not pass_id:
            return
        frame = self.renders.count(pass_id)
        value = {1: (0.25, 0, 0, 0), 2: (0, 0.5, 0, 0)}[pass_id]
        material.set("colour", np.array(value) * frame)


def _two_pass_chain():
    # one material, never given 'colour' by its script, in two passes whose
    # values must differ (OGRE clones a quad's material per pass)
    bare = material("T/Bare", "T/Fill_fp")
    c = compositor("L", target("a", quad("T/Bare")), target("b", quad("T/Bare")),
                   output(quad("T/Add", (0, "a"), (1, "b"))), textures=[tex("a"), tex("b")])
    return bare, _with_logic(c, "Recorder", {0: 1, 1: 2})


def test_listener_sets_per_pass_values_every_frame(make_resources, registered):
    registered("Recorder", Recorder)
    Recorder.made.clear()
    res = make_resources(*_two_pass_chain())
    with res.compile(["L"], (4, 2)) as g:
        first = g.render().image[0, 0]
        second = g.render().image[0, 0]
    np.testing.assert_allclose(first, [0.25, 0.5, 0, 0])
    np.testing.assert_allclose(second, [0.5, 1.0, 0, 0])
    (rec,) = Recorder.made
    assert rec.created == 1
    assert rec.setups == [1, 2, 0]                  # once per pass
    assert rec.renders == [1, 2, 0, 1, 2, 0]        # every frame, in pass order
    assert rec.instance.name == "L" and rec.instance.logic == "Recorder"
    assert rec.instance.viewport == (4, 2)
    assert rec.instance.textures["a"].width == 4 and rec.instance.textures["a"].height == 2


def test_a_rebuild_makes_a_new_listener_for_the_new_size(make_resources, registered):
    registered("Recorder", Recorder)
    Recorder.made.clear()
    res = make_resources(*_two_pass_chain())
    with res.compile(["L"], (4, 2)) as g:
        g.render()
        g.resize((6, 3))
        img = g.render().image
    assert [r.instance.viewport for r in Recorder.made] == [(4, 2), (6, 3)]
    np.testing.assert_allclose(img[0, 0], [0.25, 0.5, 0, 0])   # the new listener's frame 1


def test_a_plain_callable_is_a_logic(make_resources, registered):
    seen = []

    class Fill(logic.Listener):
        def notify_material_render(self, pass_id, material):
            seen.append(material.name)
            material.set("colour", (0.0, 1.0, 0.0, 1.0), pass_index=0)

    registered("Fill", lambda instance: Fill())
    c = _with_logic(compositor("F", output(quad("T/Fill"))), "Fill")
    res = make_resources(c)
    with res.compile(["F"], (2, 2)) as g:
        np.testing.assert_allclose(g.render().image[1, 1], [0, 1, 0, 1])
    assert seen == ["T/Fill"]


def test_unknown_logic_is_a_located_error_naming_the_known_ones(make_resources):
    c = _with_logic(compositor("U", output(quad("T/Fill"))), "HDRR")
    c.techniques[0].compositor_logic_loc = c.techniques[0].loc
    res = make_resources(c)
    with pytest.raises(GraphError) as info:
        res.compile(["U"], (2, 2))
    text = str(info.value)
    assert "unknown compositor_logic 'HDRR'" in text
    assert "did you mean 'HDR'" in text
    assert "GaussianBlur, HDR" in text and "allow_ignored=True" in text
    assert info.value.loc == c.techniques[0].loc
    # asked to go on, it renders without the logic, with a warning
    with res.compile(["U"], (2, 2), allow_ignored=True) as g:
        np.testing.assert_allclose(g.render().image[0, 0], [0.25, 0.5, 0.75, 1.0])
        assert any("HDRR" in str(w) for w in g.plan.warnings)


def test_a_logic_that_raises_names_itself_the_pass_and_the_message(make_resources, registered):
    class Broken(logic.Listener):
        def notify_material_render(self, pass_id, material):
            raise ZeroDivisionError("division by zero in my logic")

    registered("Broken", lambda instance: Broken())
    c = _with_logic(compositor("B", output(quad("T/Fill"))), "Broken", {0: 7})
    res = make_resources(c)
    with res.compile(["B"], (2, 2)) as g:
        with pytest.raises(CompositorError) as info:
            g.render()
    text = str(info.value)
    assert "compositor logic 'Broken' raised ZeroDivisionError in notify_material_render" in text
    assert "pass 'B:<output>" in text or "pass 'B:" in text
    assert "identifier 7" in text and "division by zero in my logic" in text
    assert info.value.loc is not None


def test_setting_a_uniform_the_programs_lack_is_an_error(make_resources, registered):
    class Typo(logic.Listener):
        def notify_material_setup(self, pass_id, material):
            material.set("colur", (1, 0, 0, 1))

    registered("Typo", lambda instance: Typo())
    res = make_resources(_with_logic(compositor("T", output(quad("T/Fill"))), "Typo"))
    with res.compile(["T"], (2, 2)) as g:
        with pytest.raises(CompositorError, match="raised GraphError in notify_material_setup.*"
                                                  "no uniform 'colur'.*colour"):
            g.render()


def test_a_logic_whose_listener_cannot_be_made_fails_the_compile(make_resources, registered):
    def make(instance):
        raise KeyError("rt_bloom0")

    registered("NoListener", make)
    res = make_resources(_with_logic(compositor("N", output(quad("T/Fill"))), "NoListener"))
    with pytest.raises(CompositorError, match="compositor logic 'NoListener' \\(compositor "
                                              "'N'\\) raised KeyError making its listener"):
        res.compile(["N"], (2, 2))


def test_registration_refuses_doubles_and_non_logics(registered):
    registered("Once", lambda instance: logic.Listener())
    with pytest.raises(ValueError, match="already registered"):
        logic.register("Once", lambda instance: logic.Listener())
    logic.register("Once", lambda instance: logic.Listener(), replace=True)
    with pytest.raises(TypeError, match="neither a CompositorLogic nor callable"):
        logic.register("Bad", 42)
    with pytest.raises(ValueError, match="without spaces"):
        logic.register("two words", lambda instance: logic.Listener())
    assert {"HDR", "GaussianBlur", "Once"} <= set(logic.names())


def test_what_a_logic_set_does_not_leak_into_another_graph(make_resources, registered):
    # GL keeps uniform values in the program, which graphs share
    class Red(logic.Listener):
        def notify_material_setup(self, pass_id, material):
            material.set("colour", (1.0, 0.0, 0.0, 1.0))

    registered("Red", lambda instance: Red())
    bare = material("T/Bare", "T/Fill_fp")
    with_logic = _with_logic(compositor("R", output(quad("T/Bare"))), "Red")
    res = make_resources(bare, with_logic, compositor("P", output(quad("T/Bare"))))
    with res.compile(["R"], (2, 2)) as r, res.compile(["P"], (2, 2)) as p:
        np.testing.assert_allclose(r.render().image[0, 0], [1, 0, 0, 1])
        np.testing.assert_allclose(p.render().image[0, 0], [0, 0, 0, 0])
        np.testing.assert_allclose(r.render().image[0, 0], [1, 0, 0, 1])


# -- the command line ------------------------------------------------------------
TINT_SCRIPT = """
compositor Tinted
{
    technique
    {
        compositor_logic Tint
        target_output
        {
            pass render_quad
            {
                material Tint
                identifier 3
            }
        }
    }
}
material Tint
{
    technique { pass {
        vertex_program_ref Ogre/Compositor/StdQuad_vp {}
        fragment_program_ref Tint_fp {}
    } }
}
fragment_program Tint_fp glsl { source tint_fp.glsl }
"""
TINT_FP = ("#version 330 core\nuniform vec4 tint;\nout vec4 c;\n"
           "void main() { c = tint; }\n")
TINT_LOGIC = '''
from compositor import logic


class Tint(logic.Listener):
    def __init__(self, instance):
        self.width = instance.viewport[0]

    def notify_material_render(self, pass_id, material):
        material.set("tint", (pass_id / 10, self.width / 100, 0.5, 1.0))


logic.register("Tint", Tint)
'''


def _tint_files(tmp_path, logic_text=TINT_LOGIC):
    (tmp_path / "t.compositor").write_text(TINT_SCRIPT)
    (tmp_path / "tint_fp.glsl").write_text(TINT_FP)
    (tmp_path / "tint_logic.py").write_text(logic_text)
    return tmp_path / "tint_logic.py"


def _render_cli(tmp_path, *extra):
    from compositor.cli import main
    from compositor.resource_groups import data_root
    out = tmp_path / "o.npy"
    code = main(["render", "--location", str(tmp_path), "--location",
                 str(data_root() / "shaders" / "Common"), "--chain", "Tinted", "--size", "8x4",
                 "-o", str(out), *extra])
    return code, out


def test_cli_logic_file_registers_and_renders(tmp_path, capsys):
    path = _tint_files(tmp_path)
    try:
        code, out = _render_cli(tmp_path)
        assert code == 1 and "unknown compositor_logic 'Tint'" in capsys.readouterr().err
        code, out = _render_cli(tmp_path, "--logic", str(path))
        assert code == 0, capsys.readouterr().err
        np.testing.assert_allclose(np.load(out)[0, 0], [0.3, 0.08, 0.5, 1.0], atol=1e-6)
    finally:
        logic.unregister("Tint")


def test_cli_logic_that_raises_is_one_line(tmp_path, capsys):
    path = _tint_files(tmp_path, TINT_LOGIC.replace("pass_id / 10", "pass_id / 0"))
    try:
        code, _ = _render_cli(tmp_path, "--logic", str(path))
    finally:
        logic.unregister("Tint")
    err = capsys.readouterr().err
    assert code == 1 and "Traceback" not in err
    assert ("compositor logic 'Tint' raised ZeroDivisionError in notify_material_render of "
            "pass 'Tinted:") in err and "(identifier 3)" in err
    assert "t.compositor:9:" in err


@pytest.mark.parametrize("text, want", [
    ("from compositor import logic\nlogic.register('Tint', 3)\n",
     r"tint_logic.py:2:1: error: --logic .*tint_logic.py raised TypeError: compositor logic "
     r"'Tint' is neither"),
    ("def broken(:\n", r"tint_logic.py:1:\d+: error: --logic .*tint_logic.py: invalid syntax"),
])
def test_cli_logic_file_errors_are_located(tmp_path, capsys, text, want):
    import re
    path = _tint_files(tmp_path, text)
    code, _ = _render_cli(tmp_path, "--logic", str(path))
    err = capsys.readouterr().err
    assert code == 1 and "Traceback" not in err
    assert re.search(want, err), err


def test_cli_logic_missing_file_or_module(tmp_path, capsys):
    _tint_files(tmp_path)
    assert _render_cli(tmp_path, "--logic", str(tmp_path / "nope.py"))[0] == 2   # usage
    assert "nope.py: no such file" in capsys.readouterr().err
    assert _render_cli(tmp_path, "--logic", "no_such_logic_module")[0] == 2
    assert "no module named 'no_such_logic_module'" in capsys.readouterr().err


def test_cli_logic_module_name(tmp_path, capsys, monkeypatch):
    _tint_files(tmp_path)
    (tmp_path / "i12_tint_module.py").write_text(TINT_LOGIC)
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        code, out = _render_cli(tmp_path, "--logic", "i12_tint_module")
    finally:
        logic.unregister("Tint")
    assert code == 0, capsys.readouterr().err
    np.testing.assert_allclose(np.load(out)[0, 0], [0.3, 0.08, 0.5, 1.0], atol=1e-6)


def test_overriding_a_builtin_logic_needs_replace(tmp_path, capsys):
    path = _tint_files(tmp_path, "from compositor import logic\n"
                                 "logic.register('HDR', lambda instance: logic.Listener())\n")
    code, _ = _render_cli(tmp_path, "--logic", str(path))
    err = capsys.readouterr().err
    assert code == 1 and "Traceback" not in err
    assert "raised ValueError: compositor logic 'HDR' is already registered" in err


def test_a_listener_hears_each_frame_once_with_its_number_and_camera(make_resources,
                                                                     registered):
    from compositor.scene.camera import Camera

    heard = []

    class Frames(logic.Listener):
        def notify_frame_started(self, frame):
            heard.append(frame)

    registered("Frames", lambda instance: Frames())
    res = make_resources(*_two_pass_chain()[:1],
                         _with_logic(_two_pass_chain()[1], "Frames"))
    cams = [Camera(), Camera(position=(1.0, 5.0, 20.0)), Camera(fovy=60.0)]
    with res.compile(["L"], (4, 2)) as g:
        for cam in cams:
            g.render(camera=cam)
    # three passes a frame, one call a frame, before the first of them
    assert [f.number for f in heard] == [0, 1, 2]
    for f, cam in zip(heard, cams):
        np.testing.assert_allclose(f.view_matrix, cam.view_matrix())
        np.testing.assert_allclose(f.projection_matrix, cam.projection_matrix(4 / 2))
