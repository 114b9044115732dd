"""Copy elision without GL: which copies into a history the graph turns into a
swap of textures at frame end (compositor/graph/elide.py), from the fragment
shader's ``#pragma compositor copy SAMPLER`` (compositor/frontend/copies.py)."""
from __future__ import annotations

import pytest
from graph_defs import (LOCATIONS, BlendDef, compositor, library, material, named, output,
                        program, quad, target, tex, unit)

from compositor.errors import ShaderError
from compositor.frontend import BuildOptions, Catalog, build_graph
from compositor.graph import describe, to_dot
from compositor.graph.model import Persistence
from compositor.resource_groups import ResourceConfig

SIZE = (64, 32)

_COPY = """#version 330 core
// test shader: the texel of src at this pixel
{pragma}
uniform sampler2D src;
out vec4 fragColour;
void main() {{ fragColour = texelFetch(src, ivec2(gl_FragCoord.xy), 0); }}
"""


@pytest.fixture
def shaders(tmp_path):
    (tmp_path / "pcopy_fp.glsl").write_text(_COPY.format(pragma="#pragma compositor copy src"))
    (tmp_path / "twice_fp.glsl").write_text(_COPY.format(
        pragma="#pragma compositor copy src\n#pragma compositor copy src"))
    (tmp_path / "bare_fp.glsl").write_text(_COPY.format(pragma="#pragma compositor copy"))
    return tmp_path


def _catalog(shaders, *defs) -> Catalog:
    progs = [program("T/PCopy_fp", "fragment", "pcopy_fp.glsl", named("src", "int", 0)),
             program("T/Twice_fp", "fragment", "twice_fp.glsl", named("src", "int", 0)),
             program("T/Bare_fp", "fragment", "bare_fp.glsl", named("src", "int", 0)),
             # the pragma's sampler on unit 1: the unit its param_named gives is the source
             program("T/PCopy1_fp", "fragment", "pcopy_fp.glsl", named("src", "int", 1))]
    mats = [material("T/PCopy", "T/PCopy_fp", unit()),
            material("T/PCopy1", "T/PCopy1_fp", unit(), unit()),
            material("T/Twice", "T/Twice_fp", unit()),
            material("T/Bare", "T/Bare_fp", unit()),
            material("T/PCopyBlend", "T/PCopy_fp", unit(), blend=BlendDef("one", "one"))]
    cfg = ResourceConfig.from_paths(list(LOCATIONS) + [shaders])
    return Catalog(library(*progs, *mats, *defs), cfg.groups)


def _temporal(copy: str = "T/PCopy", *, inputs=((0, "acc"),), hist_w: int = 0, later=(),
              acc_reads_itself: bool = False):
    """acc = f(history, fresh); history = copy of acc; output reads acc: the
    shape of SSAO/Post/Temporal."""
    acc_inputs = [(0, "fresh"), (1, "hist")] + ([(1, "acc")] if acc_reads_itself else [])
    return compositor(
        "A",
        target("fresh", quad("T/Gradient")),
        target("acc", quad("T/Add", *acc_inputs[:2])) if not acc_reads_itself else
        target("acc", quad("T/Add", (0, "acc"), (1, "hist"))),
        target("hist", quad(copy, *inputs)),
        *later,
        output(quad("T/Copy", (0, "acc"))),
        textures=[tex("fresh"), tex("acc"), tex("hist", w=hist_w, h=hist_w)])


def _build(cat, chain=("A",), **kw):
    return build_graph(cat, list(chain), SIZE, BuildOptions(**kw))


def _pass(g, prefix):
    return next(p for p in g.passes if p.name.startswith(prefix))


def _surface(g, name):
    return next(s for s in g.surfaces if s.name == name)


def test_a_declared_copy_into_a_history_becomes_a_swap(shaders):
    g = _build(_catalog(shaders, _temporal()), elide_copies=True)
    copy = _pass(g, "A:hist#0")
    assert copy.culled and copy.elided
    assert copy.reason == "copy elided: A:acc -> A:hist swapped at frame end"
    assert [(w.source.name, w.history.name) for w in g.swaps] == [("A:acc", "A:hist")]
    acc, hist = _surface(g, "A:acc"), _surface(g, "A:hist")
    assert acc.persistence is Persistence.SWAPPED
    assert hist.persistence is Persistence.READ_BEFORE_WRITE
    # two textures of their own, shared with nothing: what trades places
    a, b = g.swaps[0].slots
    assert a != b and {a, b} <= g.persistent_slots
    others = [seg.slot for s in g.surfaces if s not in (acc, hist) for seg in s.segments]
    assert a not in others and b not in others
    d = describe(g)
    assert d["swaps"] == [{"source": "A:acc", "history": "A:hist", "copy": copy.name,
                           "slots": [a, b]}]
    assert next(p for p in d["passes"] if p["name"] == copy.name)["elided"] is True
    assert f's{acc.id} -> s{hist.id} [style=dotted, label="swapped at frame end"]' in to_dot(g)
    from compositor.commands.graph import format_graph
    text = format_graph(d)
    assert f"  elided {copy.name} [T/PCopy]" in text
    assert "why: copy elided: A:acc -> A:hist swapped at frame end" in text


def test_the_switch_keeps_the_copy(shaders):
    g = _build(_catalog(shaders, _temporal()), elide_copies=False)
    assert not _pass(g, "A:hist#0").culled and g.swaps == []


def test_the_environment_turns_it_off(shaders, monkeypatch):
    monkeypatch.setenv("COMPOSITOR_COPY_ELISION", "0")
    g = _build(_catalog(shaders, _temporal()))
    assert not _pass(g, "A:hist#0").culled and g.swaps == []
    monkeypatch.setenv("COMPOSITOR_COPY_ELISION", "1")
    assert _build(_catalog(shaders, _temporal())).swaps


def test_the_sampler_reads_the_unit_its_param_gives(shaders):
    c = _temporal("T/PCopy1", inputs=((0, "fresh"), (1, "acc")))
    g = _build(_catalog(shaders, c), elide_copies=True)
    assert [(w.source.name, w.history.name) for w in g.swaps] == [("A:acc", "A:hist")]
    # the same program with 'fresh' on unit 1 copies 'fresh', whatever unit 0 holds
    c = _temporal("T/PCopy1", inputs=((0, "acc"), (1, "fresh")))
    g = _build(_catalog(shaders, c), elide_copies=True)
    assert [(w.source.name, w.history.name) for w in g.swaps] == [("A:fresh", "A:hist")]


@pytest.mark.parametrize("case", ["no pragma", "blends", "other size", "read after the copy",
                                  "kept for readback", "source read before written"])
def test_what_is_not_a_swap(shaders, case):
    kw = {}
    c = _temporal()
    if case == "no pragma":
        c = _temporal("T/Copy")
    elif case == "blends":
        c = _temporal("T/PCopyBlend")
    elif case == "other size":
        c = _temporal(hist_w=16)
    elif case == "read after the copy":
        # OGRE's Motion Blur: its output reads the sum the copy wrote
        c = compositor("A", target("fresh", quad("T/Gradient")),
                       target("acc", quad("T/Add", (0, "fresh"), (1, "hist"))),
                       target("hist", quad("T/PCopy", (0, "acc"))),
                       output(quad("T/Copy", (0, "hist"))),
                       textures=[tex("fresh"), tex("acc"), tex("hist")])
    elif case == "kept for readback":
        kw["keep"] = ["A:hist"]
    elif case == "source read before written":
        c = _temporal(acc_reads_itself=True)
    g = _build(_catalog(shaders, c), elide_copies=True, **kw)
    copy = _pass(g, "A:hist#0")
    assert g.swaps == [] and not copy.elided
    assert not copy.culled or case == "other size" and "elided" not in copy.reason


@pytest.mark.parametrize("mat, message", [
    ("T/Twice", "a second '#pragma compositor copy'"),
    ("T/Bare", "expected '#pragma compositor copy SAMPLER'")])
def test_a_malformed_copy_pragma_is_an_error_at_its_line(shaders, mat, message):
    with pytest.raises(ShaderError) as e:
        _build(_catalog(shaders, _temporal(mat)), elide_copies=True)
    assert message in str(e.value)
    assert ":4" in str(e.value) or ":3" in str(e.value)
