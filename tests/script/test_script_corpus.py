"""OGRE's own sample scripts: all compile, and mean what they meant to OGRE.

``ogre-1.12-model.json`` is what OGRE 1.12.10 made of these files (see the
corpus README). Our dump must match it field by field for all 246 materials
and 35 compositors, with two normalisations that are documented differences
(:mod:`compositor.library.dump`): pixel formats are compared by their native
name, and a target's unset material scheme, which OGRE's runtime shader
system fills with ``ShaderGeneratorDefaultScheme``, is compared as that.

Two model entries cannot match, because they depend on files that are not in
the corpus: ``DamagedHelmet.material`` imports ``glTF2/PBR`` from
``glTF2_PBR.material`` and ``Filament`` from ``filament.material``, which
OGRE found in its other media folders. Both materials are built from their
own content only (no technique: all of theirs comes from the base), and the
missing imports are reported as errors at the import lines. No other entry
depends on an absent file: every program, sampler and shared parameter set
the corpus refers to is defined in it (the group-level reference check finds
no unresolved name).
"""
from __future__ import annotations

import json

import pytest

from compositor.library.dump import dump_libraries
from compositor.defs.pixel_formats import native
from compositor.resource_groups import ResourceConfig
from compositor.library.load import load_group

#: Model entries that depend on scripts absent from the corpus, and why.
ABSENT_DEPENDENCIES = {
    "DamagedHelmet": "base material 'glTF2/PBR' is imported from glTF2_PBR.material",
    "DamagedHelmet_Filament": "base material 'Filament' is imported from filament.material",
}

#: Every error the corpus produces: (file, line, column, message start).
EXPECTED_ERRORS = [
    ("DamagedHelmet.material", 1, 23, "cannot import 'glTF2/PBR' from 'glTF2_PBR.material': "
                                      "script 'glTF2_PBR.material' not found in resource group "
                                      "'General'; searched: "),
    ("DamagedHelmet.material", 2, 22, "cannot import 'Filament' from 'filament.material': "
                                      "script 'filament.material' not found"),
    ("DamagedHelmet.material", 4, 26, "base object 'glTF2/PBR' of material 'DamagedHelmet' is "
                                      "missing: its import from 'glTF2_PBR.material' failed"),
    ("DamagedHelmet.material", 13, 35, "base object 'Filament' of material "
                                       "'DamagedHelmet_Filament' is missing"),
    # OGRE rejects these too: 'light_position' needs the index of a light
    ("Island.material", 246, 36, "auto constant 'light_position' needs an extra value"),
    ("Island.material", 329, 36, "auto constant 'light_position' needs an extra value"),
    ("Island.material", 346, 36, "auto constant 'light_position' needs an extra value"),
]


@pytest.fixture
def corpus_lib(corpus):
    return load_group(ResourceConfig.from_paths([corpus]).groups["General"], cache=False)


@pytest.fixture
def model(corpus):
    return json.loads((corpus / "ogre-1.12-model.json").read_text(encoding="utf-8"))


def test_every_script_compiles_with_exactly_the_known_errors(corpus, corpus_lib):
    scripts = sorted(p for p in corpus.rglob("*")
                     if p.suffix in (".material", ".program", ".compositor"))
    assert sorted(corpus_lib.files) == sorted(str(p) for p in scripts) and len(scripts) == 76
    got = [(e.loc.file.rsplit("/", 1)[-1], e.line, e.column, e.message)
           for e in corpus_lib.errors]
    assert len(got) == len(EXPECTED_ERRORS), "\n".join(map(str, got))
    for (f, line, col, msg), (ef, eline, ecol, emsg) in zip(got, EXPECTED_ERRORS):
        assert (f, line, col) == (ef, eline, ecol) and msg.startswith(emsg), (f, line, msg)
    # warnings only where OGRE is lenient or a plugin is involved
    assert all(w.message.startswith(("unknown object class 'rtshader_system'", "'",
                                     "auto constant", "unified "))
               for w in corpus_lib.warnings), [w.message for w in corpus_lib.warnings]


def _normalise(comp: dict) -> dict:
    for tech in comp["techniques"]:
        for tex in tech["textures"]:
            tex["formats"] = [native(f) for f in tex["formats"]]
        for tp in tech["target_passes"]:
            if tp["material_scheme"] == "":
                tp["material_scheme"] = "ShaderGeneratorDefaultScheme"
    return comp


def _differences(ours, theirs, path: str) -> list[str]:
    """Every field of OGRE's entry that ours lacks or has otherwise."""
    out: list[str] = []
    if isinstance(theirs, dict):
        if not isinstance(ours, dict):
            return [f"{path}: {ours!r} != {theirs!r}"]
        for k, v in theirs.items():
            if k not in ours:
                out.append(f"{path}.{k}: missing")
            else:
                out.extend(_differences(ours[k], v, f"{path}.{k}"))
    elif isinstance(theirs, list):
        if not isinstance(ours, list) or len(ours) != len(theirs):
            return [f"{path}: {len(ours) if isinstance(ours, list) else ours!r} items, "
                    f"OGRE has {len(theirs)}"]
        for i, (a, b) in enumerate(zip(ours, theirs)):
            out.extend(_differences(a, b, f"{path}[{i}]"))
    elif ours != theirs:
        out.append(f"{path}: {ours!r} != {theirs!r}")
    return out


@pytest.mark.parametrize("kind, count", [("materials", 246), ("compositors", 35)])
def test_dump_matches_ogres_model(corpus_lib, model, kind, count):
    ours = {d["name"]: d for d in dump_libraries([corpus_lib])[kind]}
    theirs = {d["name"]: d for d in model[kind]}
    assert len(theirs) == count and set(ours) == set(theirs)
    mismatched = {}
    for name, entry in theirs.items():
        mine = _normalise(ours[name]) if kind == "compositors" else ours[name]
        diffs = _differences(mine, entry, name)
        if diffs:
            mismatched[name] = diffs
    expected = {n for n in ABSENT_DEPENDENCIES if n in theirs}
    assert set(mismatched) == expected, {n: d[:3] for n, d in mismatched.items()}
    for name in expected:   # exactly the inherited content is missing
        assert mismatched[name] == [f"{name}.techniques: 0 items, OGRE has 1"]
        assert ours[name]["origin"] == theirs[name]["origin"] == "DamagedHelmet.material"


def test_the_sample_s_ssao_scripts(corpus_lib):
    gbuffer = corpus_lib.compositors["SSAO/GBuffer"].techniques[0]
    mrt = gbuffer.textures[0]
    assert (mrt.name, mrt.formats, mrt.scope, mrt.width, mrt.width_factor) == \
        ("mrt", ("PF_FLOAT32_RGBA", "PF_FLOAT32_RGBA"), "chain", 0, 1.0)
    target = gbuffer.targets[1]
    assert (target.output, target.shadows, target.material_scheme) == ("mrt", False, "GBuffer")
    assert [p.type for p in target.passes] == ["clear", "render_scene"]
    assert target.passes[0].buffers == {"colour", "depth", "stencil"}
    hemi = corpus_lib.materials["SSAO/HemisphereMC"].techniques[0].passes[0]
    assert hemi.fragment_program == "SSAO/HemisphereMC_fp" and hemi.depth_check is False
    assert [tu.compositor_ref.texture for tu in hemi.texture_units[:2]] == ["mrt", "mrt"]
    assert [tu.compositor_ref.mrt for tu in hemi.texture_units[:2]] == [0, 1]
