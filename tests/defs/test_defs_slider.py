"""``//!`` slider declarations of param_named lines (compositor.defs.slider)."""
from __future__ import annotations

import math

import pytest

from compositor.defs.slider import SliderSyntaxError, guessed_spec, parse, spec_for
from compositor.library.load import compile_text

PROGRAM = """\
fragment_program P glsl
{{
    source p.glsl
    default_params
    {{
{lines}
    }}
}}
"""


def _params(lines: str):
    lib = compile_text(PROGRAM.format(lines=lines), "t.program")
    return {p.name: p for p in lib.programs["P"].default_params}, lib.diagnostics


def test_trailing_and_preceding_declarations_add_up():
    params, diags = _params(
        '        //! label "gain" help "how much light"\n'
        '        //! range 0 pi/2\n'
        '        param_named cGain float 0.2\n'
        '        param_named cCount float 8  //! int range 1 64 scale 1\n'
        '        param_named cLength float 0.06  //! range 0.1 100 scale 0.01 log\n'
        '        param_named cPlain float 3\n')
    assert not diags
    g = params["cGain"].slider
    assert (g.label, g.help, g.lo) == ("gain", "how much light", 0.0)
    assert g.hi == pytest.approx(math.pi / 2)
    assert g.loc.line == 1 + 5                              # the first //! line
    assert (params["cCount"].slider.kind, params["cCount"].slider.hi) == ("int", 64.0)
    assert params["cLength"].slider.log and params["cLength"].slider.scale == 0.01
    assert params["cPlain"].slider is None
    # A declaration belongs to the param_named below it only: cCount's is not cLength's.
    assert params["cLength"].slider.kind == "float"


def test_a_bad_declaration_is_a_located_warning_and_the_slider_is_guessed():
    params, diags = _params('        param_named cA float 3  //! range 1 x\n'
                            '        param_named cB float 1  //! colour red\n')
    assert params["cA"].slider is None and params["cA"].values == (3.0,)
    msgs = [d.format() for d in diags]
    assert len(msgs) == 2 and all("warning" in m for m in msgs)
    assert msgs[0].startswith("t.program:6:45: warning: slider declaration: 'range' expected "
                              "a number")
    assert "unknown word 'colour'" in msgs[1] and ":7:37:" in msgs[1]


def test_parse_errors():
    with pytest.raises(SliderSyntaxError, match="empty"):
        parse("range 5 1")
    with pytest.raises(SliderSyntaxError, match="takes 2 numbers"):
        parse("range 1")
    with pytest.raises(SliderSyntaxError, match="quoted text"):
        parse("label")
    with pytest.raises(SliderSyntaxError, match="scale 0"):
        parse("scale 0")
    with pytest.raises(SliderSyntaxError, match="log slider"):
        parse("range 0 1 log")
    with pytest.raises(SliderSyntaxError, match="number"):
        parse("range 0 inf")
    assert parse("range -pi 2*pi").lo == pytest.approx(-math.pi)
    assert parse("range -pi 2*pi").hi == pytest.approx(2 * math.pi)


def test_declared_spec_units_default_and_widening():
    s = spec_for("cLength", 0.06, parse('range 0 100 scale 0.01 label "length (%)"'))
    assert (s.lo, s.hi, s.label, s.declared) == (0, 100, "length (%)", True)
    assert s.default == pytest.approx(6.0) and s.to_uniform(50) == pytest.approx(0.5)
    wide = spec_for("cLength", 2.5, parse("range 0 100 scale 0.01"))
    assert wide.hi == pytest.approx(250.0)               # holds the script's value
    on = spec_for("cOn", 1.0, parse("bool"))
    assert (on.kind, on.lo, on.hi, on.default) == ("bool", 0.0, 1.0, 1.0)
    # Only a label: the range is guessed from the value, in slider units.
    half = spec_for("cX", 0.5, parse('label "x"'))
    assert (half.lo, half.hi, half.label) == (0.0, 2.0, "x")     # max(1, 4 v)


def test_guessed_ranges():
    assert (guessed_spec("c", 0.3).lo, guessed_spec("c", 0.3).hi) == (0.0, 1.2)
    assert guessed_spec("c", -2.0).lo == -8.0 and not guessed_spec("c", 1.0).declared


def test_a_declaration_travels_with_inheritance():
    """``material B : A`` that changes only the value keeps A's slider: the
    inherited line (declared) comes first, B's value after it."""
    lib = compile_text("""\
fragment_program P glsl
{
    source p.glsl
}
material A
{
    technique { pass { fragment_program_ref P
    {
        param_named cGain float 0.5  //! range 0 2 label "gain"
    } } }
}
material B : A
{
    technique { pass { fragment_program_ref P
    {
        param_named cGain float 1.5
    } } }
}
""", "t.material")
    assert not lib.diagnostics
    params = lib.materials["B"].techniques[0].passes[0].programs["fragment"].params
    gains = [p for p in params if p.name == "cGain"]
    assert gains[-1].values == (1.5,)
    declared = [p.slider for p in gains if p.slider is not None]
    assert len(declared) == 1 and declared[0].label == "gain" and declared[0].hi == 2.0


def test_a_declaration_travels_with_an_imported_abstract_base(make_group):
    """An abstract material in another file, imported: the derived material's
    parameter keeps the base's ``//!`` declaration, located in the base's
    file, and a value given through a variable the derived one sets."""
    from compositor.library.load import load_group

    lib = load_group(make_group({
        "p.program": "fragment_program P glsl\n{\n    source p.glsl\n}\n",
        "base.material": """\
abstract material Base
{
    set $gain 0.5
    technique { pass { fragment_program_ref P
    {
        //! help "how much light"
        param_named cGain float $gain  //! range 0 2 label "gain"
    } } }
}
""",
        "b.material": """\
import Base from base.material
material B : Base
{
    set $gain 1.5
}
"""}))
    assert lib.errors == [], [d.format() for d in lib.errors]
    (gain,) = [p for p in lib.materials["B"].techniques[0].passes[0].programs["fragment"].params
               if p.name == "cGain"]
    assert gain.values == (1.5,)
    assert gain.slider is not None and gain.slider.label == "gain" and gain.slider.hi == 2.0
    assert gain.slider.help == "how much light"
    assert gain.slider.loc.file.endswith("base.material") and gain.slider.loc.line == 6
    assert "Base" not in lib.materials
