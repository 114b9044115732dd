"""The SSAO sample as the browser finds it in the scripts, and its sliders."""
from __future__ import annotations

import math
import re

import pytest

from compositor.api import Resources
from compositor.defs.model import CompositorDef
from compositor.frontend.catalog import Catalog
from compositor.library import Library
from compositor.defs.slider import guessed_spec as generic_spec
from compositor.ssao.chains import grid
from compositor.ssao.choices import (EXTRA_PARAMS, FILTER_VARIANTS, FILTERS, GBUFFER,
                                    MODULATE, PARAMS, TECHNIQUES, SampleChoices, sample_chain,
                                    sample_default, sample_specs, spec_for, split_chain)

from shared_paths import SHARED  # noqa: E402  (../shared beside the checkout)

REFERENCE = SHARED / "notes" / "ssao-sample-reference.md"


@pytest.fixture(scope="module")
def catalog() -> Catalog:
    return Resources.from_cfg().catalog


def test_the_projects_scripts_hold_the_whole_sample(catalog):
    c = SampleChoices.from_catalog(catalog)
    assert c.techniques == list(TECHNIQUES)
    assert c.filters == list(FILTERS) + list(FILTER_VARIANTS)
    assert c.debug_views == ["ShowDepth", "ShowNormals", "ShowViewPos"]
    assert c.usable and c.has_modulate


def test_forms_of_a_filter_leave_the_picture_sets(catalog):
    """The compute forms draw CrossBilateralFilter's picture: evaluate,
    sheet and stability skip them unless named; bench and the viewer keep them."""
    c = SampleChoices.from_catalog(catalog)
    assert c.picture_filters == [f for f in c.filters
                                 if f not in ("CrossBilateralFilterCS",
                                              "CrossBilateralFilterBlockCS")]
    assert "CrossBilateralFilter7" in c.picture_filters
    assert {cell.filter for cell in grid(catalog, "Crytek", pictures=True)} == \
        set(c.picture_filters)
    assert {cell.filter for cell in grid(catalog, "Crytek")} == set(c.filters)
    assert [cell.filter for cell in grid(catalog, "Crytek", "CrossBilateralFilterCS",
                                         pictures=True)] == ["CrossBilateralFilterCS"]
    # a form whose twin is not in the scripts is a picture of its own
    lib = Library()
    for name in ("SSAO/GBuffer", "SSAO/Crytek", "SSAO/Post/CrossBilateralFilterCS"):
        lib.compositors[name] = CompositorDef(name)
    assert SampleChoices.from_catalog(Catalog(lib)).picture_filters == ["CrossBilateralFilterCS"]


def test_a_users_compositors_join_the_lists():
    lib = Library()
    for name in ("SSAO/GBuffer", "SSAO/Crytek", "SSAO/Mine", "SSAO/Post/NoFilter",
                 "SSAO/Post/Gauss", "SSAO/Post/Modulate", "SSAO/ShowUV", "SSAO/Mine/Helper",
                 "Other/Thing"):
        lib.compositors[name] = CompositorDef(name)
    c = SampleChoices.from_catalog(Catalog(lib))
    assert c.techniques == ["Crytek", "Mine"]          # the sample's first, then others
    assert c.filters == ["NoFilter", "Gauss"]
    assert c.debug_views == ["ShowUV"]
    assert not SampleChoices.from_catalog(Catalog(Library())).usable


def test_declared_chains_are_used_and_modulate_toggles(catalog):
    spec = sample_chain(catalog, "Crytek", "BoxFilter")
    assert spec.name == "SSAO/Crytek/BoxFilter"
    assert spec.loc is not None and spec.loc.file.endswith("SSAO.chain")
    assert spec.enabled == [GBUFFER, "SSAO/Crytek", "SSAO/Post/BoxFilter"]
    on = sample_chain(catalog, "Crytek", "BoxFilter", modulate=True)
    assert on.enabled[-1] == MODULATE
    view = sample_chain(catalog, "Crytek", "BoxFilter", debug_view="ShowNormals")
    assert view.enabled == [GBUFFER, "SSAO/ShowNormals"]


def test_undeclared_chains_are_composed():
    lib = Library()
    for name in ("SSAO/GBuffer", "SSAO/Mine", "SSAO/Post/NoFilter", "SSAO/Post/Modulate",
                 "SSAO/ShowUV"):
        lib.compositors[name] = CompositorDef(name)
    cat = Catalog(lib)
    spec = sample_chain(cat, "Mine", "NoFilter", modulate=True)
    assert spec.name == "SSAO/Mine/NoFilter"
    assert spec.enabled == [GBUFFER, "SSAO/Mine", "SSAO/Post/NoFilter", MODULATE]
    assert sample_chain(cat, "Mine", "NoFilter", debug_view="ShowUV").enabled == \
        [GBUFFER, "SSAO/ShowUV"]


def test_split_chain():
    assert split_chain([GBUFFER, "SSAO/Crytek", "SSAO/Post/BoxFilter"]) == \
        ("Crytek", "BoxFilter", False)
    assert split_chain([GBUFFER, "SSAO/Crytek", "SSAO/Post/BoxFilter", MODULATE]) == \
        ("Crytek", "BoxFilter", True)
    assert split_chain([GBUFFER, "SSAO/ShowDepth"]) is None
    assert split_chain(["B&W", "SSAO/Crytek", "SSAO/Post/BoxFilter"]) is None
    assert split_chain([GBUFFER, "SSAO/Post/BoxFilter", "SSAO/Crytek"]) is None


def _reference_rows() -> dict[str, tuple[str, str]]:
    """name -> (range, default) of the reference notes' slider table."""
    if not REFERENCE.is_file():
        pytest.skip(f"the reference notes are not at {REFERENCE}")
    rows = {}
    for line in REFERENCE.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and re.match(r"^[0-9.]+-(pi/2|[0-9.]+)$|^off/on$", cells[2]):
            rows[cells[0]] = (cells[2], cells[3])
    return rows


@pytest.fixture(scope="module")
def SPECS(catalog):
    """The sliders as the materials declare them (the only place they live)."""
    return sample_specs(catalog)


def test_sliders_have_the_ogre_samples_ranges_and_defaults(SPECS):
    """The ranges declared in materials/SSAO and the values set beside them
    are the OGRE sample's (the reference notes' table)."""
    rows = _reference_rows()
    assert len(rows) == len(PARAMS) == 16
    assert set(SPECS) == {p.uniform for p in PARAMS + EXTRA_PARAMS}, "an undeclared slider"
    for p in (SPECS[q.uniform] for q in PARAMS):
        assert p.declared
        assert p.reference in rows, f"{p.uniform}: '{p.reference}' is not in the reference table"
        span, default = rows[p.reference]
        if p.kind == "bool":
            assert (span, default) == ("off/on", "off") and p.default == 0
            continue
        lo, hi = span.split("-")
        assert p.lo == float(lo) and p.default == float(default), p.uniform
        assert p.hi == pytest.approx(math.pi / 2 if hi == "pi/2" else float(hi)), p.uniform


#: Defaults a filter variant changes, being what makes it the variant: the
#: 7-tap cross-bilateral kernel's narrower Gaussian.
VARIANT_DEFAULTS = {("SSAO/Post/CrossBilateralFilter7", "cSpatialSigma"): 2.0,
                    # spatio-temporal GTAO: one slice a frame, R2, turned every frame
                    ("SSAO/GTAO/OpenWeight/Temporal", "cSliceCount"): 1.0,
                    ("SSAO/GTAO/OpenWeight/Temporal", "cSequence"): 1.0,
                    ("SSAO/GTAO/OpenWeight/Temporal", "cTemporalNoise"): 1.0,
                    # its half-resolution form: the same, on the frame's phase
                    ("SSAO/GTAO/HalfPhase", "cSliceCount"): 1.0,
                    ("SSAO/GTAO/HalfPhase", "cSequence"): 1.0,
                    ("SSAO/GTAO/HalfPhase", "cTemporalNoise"): 1.0,
                    ("SSAO/VisibilityBitmask/HalfPhase", "cSliceCount"): 1.0,
                    ("SSAO/VisibilityBitmask/HalfPhase", "cSequence"): 1.0,
                    ("SSAO/VisibilityBitmask/HalfPhase", "cTemporalNoise"): 1.0}


def test_the_scripts_defaults_are_the_ogre_samples(catalog, SPECS):
    """Every sample uniform a material sets starts at the OGRE sample's default
    (or its variant's, VARIANT_DEFAULTS)."""
    seen = set()
    for material in catalog.materials.values():
        if not material.name.startswith("SSAO/"):
            continue
        for tech in material.techniques:
            for p in tech.passes:
                for ref in p.programs.values():
                    # a derived material's line after its base's: the last one binds
                    for param in {q.name: q for q in ref.params}.values():
                        spec = SPECS.get(param.name)
                        if spec is None or param.kind != "named":
                            continue
                        seen.add(param.name)
                        base = material.name.rsplit("/", 1)[0] \
                            if material.name.endswith(("/X", "/Y")) else material.name
                        expected = VARIANT_DEFAULTS.get((base, param.name), spec.default_uniform)
                        assert param.values[0] == pytest.approx(expected), \
                            f"{material.name}: {param.name}"
    ogre = {p.uniform for p in PARAMS}
    assert ogre <= seen, f"sliders no script sets: {sorted(ogre - seen)}"


def test_units_and_widening(SPECS, catalog):
    length = SPECS["cSampleLengthScreenSpace"]
    assert length.to_uniform(6) == pytest.approx(0.06)
    assert length.from_uniform(0.06) == pytest.approx(6)
    assert SPECS["cSampleInScreenspace"].to_uniform(True) == 1.0
    assert SPECS["cSampleCount"].to_uniform(31.6) == 32.0
    declared = SPECS["cLambda"]
    assert (declared.lo, declared.hi, declared.default) == (0, 10, 5)
    wide = spec_for("cLambda", 25.0, _declaration(catalog, "cLambda"))
    assert (wide.lo, wide.hi) == (0, 25.0) and wide.label == declared.label == "lambda"
    assert sample_default(catalog, "cSampleLengthWorldSpace") == 2.0
    assert {p.uniform for p in EXTRA_PARAMS}.isdisjoint({p.uniform for p in PARAMS})
    assert all(not p.ogre for p in EXTRA_PARAMS)


def _declaration(catalog, uniform):
    for m in catalog.materials.values():
        for t in m.techniques:
            for p in t.passes:
                for ref in p.programs.values():
                    for param in ref.params:
                        if param.name == uniform and param.slider is not None:
                            return param.slider
    raise AssertionError(f"no declaration of {uniform}")


def test_generic_sliders_for_unknown_uniforms():
    g = generic_spec("cMine", 0.3)
    assert (g.lo, g.hi, g.default) == (0.0, 1.2, 0.3)
    assert (generic_spec("cMine", 5.0).hi, generic_spec("cMine", -2.0).lo) == (20.0, -8.0)
    assert (generic_spec("cMine", 0.0).lo, generic_spec("cMine", 0.0).hi) == (0.0, 1.0)
    assert generic_spec("v", (2.0, 0.0)).hi == 8.0


def test_a_pass_that_renders_no_output_is_no_filter(catalog):
    # SSAO/Post/Temporal writes the chain's occlusion back for the filter after it
    assert "SSAO/Post/Temporal" in catalog.compositors
    assert "Temporal" not in SampleChoices.from_catalog(catalog).filters
