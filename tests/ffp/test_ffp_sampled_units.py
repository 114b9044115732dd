"""Which texture units a generated pass samples, and the front end's check of
units with no texture that follows from it: a unit whose operations take only
manual colours needs no texture; one that reads its texel does."""
from __future__ import annotations

import pytest

from compositor.errors import GraphError
from compositor.ffp import generate
from compositor.frontend import Catalog, build_graph
from compositor.resource_groups import ResourceConfig

MANUAL_ONLY = """colour_op_ex source1 src_manual src_current 1 0 0
            alpha_op_ex source1 src_manual src_current 0.5"""


def one_pass(compile_script, units: str):
    lib = compile_script("material M\n{\n technique\n {\n  pass\n  {\n   lighting off\n"
                         + units + "\n  }\n }\n}\n")
    assert lib.errors == [], [e.message for e in lib.errors]
    m = lib.materials["M"]
    return m, m.techniques[0].passes[0]


@pytest.mark.parametrize("unit, samples", [
    ("texture a.png", True),                                   # modulate texture, current
    (MANUAL_ONLY, False),
    # the colour from manual colours, but alpha still modulates the texel's
    ("colour_op_ex source1 src_manual src_current 1 0 0", True),
    ("colour_op_ex source2 src_texture src_current\nalpha_op_ex source2 src_texture src_current",
     False),                                                   # source 2 only: current
    ("colour_op_ex blend_texture_alpha src_manual src_current 1 0 0 0 0 0\n"
     "alpha_op_ex source1 src_manual src_current 1", True),    # the texel's alpha blends
    ("colour_op_ex modulate src_diffuse src_specular\n"
     "alpha_op_ex add src_current src_manual 0.25", False),
])
def test_a_unit_samples_when_its_operations_read_the_texel(compile_script, unit, samples):
    m, p = one_pass(compile_script, "texture_unit\n{\n" + unit + "\n}\n"
                    "texture_unit\n{\ntexture b.png\n}")
    progs = generate(m, p)
    assert progs.samples == ({0, 1} if samples else {1})
    f = progs.fragment
    names = {q.name for q in f.default_params}
    # a unit that samples nothing has no sampler to bind
    assert ("ffpTex0" in names) == samples and "ffpTex1" in names
    assert ("FFP_SAMPLER0" in f.defines) == samples


SCRIPTS = """
material T/ManualOnly
{
    technique
    {
        pass
        {
            lighting off
            texture_unit
            {
            %s
            }
        }
    }
}
compositor T/Quad
{
    technique
    {
        target_output
        {
            input none
            pass render_quad
            {
                material T/ManualOnly
            }
        }
    }
}
"""


def _catalog(tmp_path, unit: str) -> Catalog:
    from compositor.library.load import load_config
    (tmp_path / "t.material").write_text(SCRIPTS % unit)
    cfg = ResourceConfig.from_paths([tmp_path])
    return Catalog(load_config(cfg), cfg.groups)


def test_a_unit_without_texture_that_uses_only_manual_colours_builds(tmp_path):
    g = build_graph(_catalog(tmp_path, MANUAL_ONLY), ["T/Quad"], (8, 6))
    assert g.live_passes and not [w for w in g.warnings if "texture unit" in str(w)]


@pytest.mark.parametrize("unit", ["colour_op_ex source1 src_texture src_current",
                                  "colour_op_ex source1 src_manual src_current 1 0 0"])
def test_a_unit_without_texture_that_samples_is_still_an_error(tmp_path, unit):
    with pytest.raises(GraphError) as exc:
        build_graph(_catalog(tmp_path, unit), ["T/Quad"], (8, 6))
    assert "texture unit 0 has no texture (it samples black)" in exc.value.message
    assert exc.value.loc is not None and exc.value.loc.line == 9
