"""``compositor graph`` reports the specialisation constants of each pass
(compositor/gl/compiled_in.py): which uniforms a ``#pragma compositor
specialize`` names, which the pass compiles in and at which values -- what
the executor compiles, checked against its programs' text."""
from __future__ import annotations

import json

from graph_defs import compositor, material, named, output, program, quad

from compositor.api import Resources
from compositor.cli import main
from compositor.gl.compiled_in import compiled_in, graph_compiled_in
from compositor.gl.specialize import PREFIX

PROBE = """#version 330 core
#pragma compositor specialize cLevel cOther
uniform float cLevel;
uniform float cOther;
uniform float cGain;
out vec4 fragColour;
void main() { fragColour = vec4(cLevel, cOther, cGain, 1.0); }
"""


def _probe(make_resources, tmp_path, level: float = 3.0):
    (tmp_path / "probe_fp.glsl").write_text(PROBE)
    prog = program("T/Probe_fp", "fragment", "probe_fp.glsl")
    mat = material("T/Level", "T/Probe_fp", params=[named("cLevel", "float", level),
                                                    named("cGain", "float", 0.5)])
    return make_resources(prog, mat, compositor("C", output(quad("T/Level"))),
                          locations=[tmp_path])


def _prepared(g, material_name: str):
    return [pp for pp in g.executor._all_prepared() if pp.material == material_name]


def test_what_the_graph_reports_is_what_the_executor_compiles(make_resources, tmp_path):
    res = _probe(make_resources, tmp_path)
    plan = res.plan(["C"], (4, 4))
    found, problems = graph_compiled_in(plan, res.catalog)
    assert problems == []
    ((name, consts),) = found.items()
    by = {c["uniform"]: c for c in consts}
    assert by["cLevel"]["compiled_in"] and by["cLevel"]["value"] == "3.0"
    assert by["cLevel"]["defines"] == {f"{PREFIX}cLevel": "3.0", f"{PREFIX}cLevel_INT": "3"}
    assert by["cLevel"]["program"] == "T/Probe_fp" and by["cLevel"]["stages"] == ["fragment"]
    # named by the pragma, but the pass gives it no value: the uniform path
    assert not by["cOther"]["compiled_in"] and by["cOther"]["defines"] == {}
    assert by["cOther"]["why"] == "the pass gives it no value"
    assert "cGain" not in by                          # no pragma names it
    with res.compile(["C"], (4, 4)) as g:
        g.render()
        (pp,) = _prepared(g, "T/Level")
        text = pp.cp.stages["fragment"].text
        for k, v in by["cLevel"]["defines"].items():
            assert f"#define {k} {v}\n" in text
        assert f"{PREFIX}cOther" not in text


def test_a_whole_number_has_its_integer_companion_and_a_fraction_none(make_resources,
                                                                      tmp_path):
    res = _probe(make_resources, tmp_path, level=2.5)
    rp = res.plan(["C"], (4, 4)).live_passes[-1].payload.passes[0]
    (level, other) = compiled_in(res.catalog, rp)
    assert level.defines == {f"{PREFIX}cLevel": "2.5"} and level.describe() == "cLevel = 2.5"
    assert other.describe() == "cOther: uniform (the pass gives it no value)"


def _graph_json(chain: str, capsys) -> dict:
    assert main(["graph", chain, "--size", "64x48", "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_graph_json_names_gtaos_compiled_in_counts(capsys):
    d = _graph_json("SSAO/GTAO/EdgeAwareFilter", capsys)
    gtao = [p for p in d["passes"] if p.get("material") == "SSAO/GTAO"]
    (p,) = gtao
    by = {c["uniform"]: c for c in p["specialised"]}
    assert {"cSliceCount", "cStepsPerSide"} <= set(by)
    # the material's values (GTAO.material: 2 slices of 8 steps a side)
    assert by["cSliceCount"]["value"] == "2.0" and by["cStepsPerSide"]["value"] == "8.0"
    assert by["cSliceCount"]["defines"][f"{PREFIX}cSliceCount_INT"] == "2"
    # passes whose programs specialise nothing say so with an empty list
    assert all(q["specialised"] == [] for q in d["passes"]
               if q.get("material") in ("SSAO/BackgroundMask", "SSAO/Post/EdgeAwareFilter"))
    # and the executor compiles exactly those defines
    res = Resources.from_cfg()
    try:
        with res.compile("SSAO/GTAO/EdgeAwareFilter", (64, 48), timing="off") as g:
            g.render()
            (pp,) = _prepared(g, "SSAO/GTAO")
            text = pp.cp.stages["fragment"].text
            for c in p["specialised"]:
                for k, v in c["defines"].items():
                    assert f"#define {k} {v}\n" in text
    finally:
        res.release()


def test_graph_text_shows_the_values_a_derived_compositor_compiles_in(capsys):
    # the temporal ratio-of-sums chain's GTAO runs one slice a frame
    assert main(["graph", "SSAO/GTAO/Temporal/EdgeAwareFilter/RatioOfSums",
                 "--size", "64x48"]) == 0
    text = capsys.readouterr().out
    lines = text.splitlines()
    at = next(i for i, t in enumerate(lines) if "[SSAO/GTAO/OpenWeight/Temporal]" in t)
    assert lines[at + 1].strip().startswith("compiled in (SSAO/GTAO")
    assert "cSliceCount = 1.0" in lines[at + 1] and "cStepsPerSide = 8.0" in lines[at + 1]
