"""The G-buffer's layout is known in one place: SSAOSurface.glsl's decode API
(and its depth half, SSAOSurfaceDepth.glsl). Every other shader reads the
G-buffer through gbufferNormal / gbufferViewDepth / gbufferViewPosition /
gbufferDistance, so that a change of the normal surface's format or
encoding (issue 14: an octahedral two-channel normal) cannot leave a reader
that still takes ``.xyz`` or ``.w`` of it: on a two-channel surface that
reads as ``(x, y, 0)``, a silent error, not a compile error.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from compositor.resource_groups import ResourceConfig, default_resources_cfg
from ssao_harness import REPO, SHADER_DIR, shader_source

#: The files allowed to sample the G-buffer's surfaces themselves.
DECODERS = {"SSAOSurface.glsl", "SSAOSurfaceDepth.glsl"}
#: The G-buffer's samplers, as every material binds them.
NORMAL_SAMPLER = "sNormalDepth"
GBUFFER_SAMPLERS = (NORMAL_SAMPLER, "sDepth")

_SAMPLE_CALL = re.compile(
    r"\b(texture\w*|texelFetch\w*|textureGather\w*)\s*\(\s*(?P<sampler>\w+)\b")
_DECLARATION = re.compile(r"\buniform\s+\w*sampler\w*\s+(?P<sampler>\w+)\s*;")


def _project_sources() -> list[Path]:
    """Every GLSL file of the project, and every Python file of tools/ and
    tests/ (tiny test shaders live in Python strings)."""
    out = [p for p in (REPO / "shaders").rglob("*.glsl")]
    for folder in ("tools", "tests"):
        out += [p for p in (REPO / folder).rglob("*") if p.suffix in (".glsl", ".py")]
    return sorted(p for p in out if p.name != Path(__file__).name)


def _strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def direct_reads(text: str, samplers=GBUFFER_SAMPLERS) -> list[str]:
    """The sampling calls and declarations of ``samplers`` in ``text``."""
    code = _strip_comments(text)
    hits = [m.group(0) for m in _SAMPLE_CALL.finditer(code) if m.group("sampler") in samplers]
    hits += [m.group(0) for m in _DECLARATION.finditer(code) if m.group("sampler") in samplers]
    return hits


def test_the_scan_sees_a_direct_read():
    """The check itself: each form a reader could take is caught, comments are not."""
    assert direct_reads("vec3 n = textureLod(sNormalDepth, uv, 0.0).xyz;")
    assert direct_reads("float w = texelFetch( sNormalDepth , ivec2(p), 0).w;")
    assert direct_reads("vec4 g = textureGather(sDepth, uv);")
    assert direct_reads("uniform sampler2D sNormalDepth;")
    assert not direct_reads("// textureLod(sNormalDepth, uv, 0.0)\nvec3 n = gbufferNormal(uv);")
    assert not direct_reads("float a = textureLod(sOcclusion, uv, 0.0).r;")


def test_no_shader_samples_the_gbuffer_itself():
    offenders = {}
    for path in _project_sources():
        if path.name in DECODERS and path.parent == SHADER_DIR:
            continue
        hits = direct_reads(path.read_text(errors="replace"))
        if hits:
            offenders[str(path.relative_to(REPO))] = hits
    assert not offenders, (
        "read the G-buffer through SSAOSurface.glsl's decode API (gbufferNormal, "
        f"gbufferViewDepth, gbufferViewPosition, gbufferDistance): {offenders}")


def test_the_decoders_declare_the_samplers():
    """The samplers the materials bind are declared where the layout is decoded."""
    assert direct_reads((SHADER_DIR / "SSAOSurface.glsl").read_text(), (NORMAL_SAMPLER,))
    assert direct_reads((SHADER_DIR / "SSAOSurfaceDepth.glsl").read_text(), ("sDepth",))


@pytest.fixture(scope="module")
def library():
    from compositor.library.load import load_config

    libs = load_config(ResourceConfig.parse(default_resources_cfg()), cache=False)
    return libs["General"]


def _gbuffer_surface_units(library):
    """(material, pass, program, unit index, mrt) of every texture unit of the
    resource group bound to a surface of SSAO/GBuffer's mrt."""
    for mat in library.materials.values():
        for tech in mat.techniques:
            for ps in tech.passes:
                # a compute pass's program reads the G-buffer as well
                ref = ps.programs.get("fragment") or ps.programs.get("compute")
                for i, tu in enumerate(ps.texture_units):
                    cref = tu.compositor_ref if tu.content_type == "compositor" else None
                    if cref is not None and cref.compositor == "SSAO/GBuffer" \
                            and cref.texture == "mrt":
                        yield mat.name, ps, ref, i, cref.mrt


def test_materials_bind_the_gbuffer_to_the_decode_api(library):
    """Whatever names a script gives a G-buffer unit, the sampler it binds is
    the decode API's: the normal surface to sNormalDepth, the depth to
    sDepth, in programs that include the decoder; no unit reads the view
    position surface (every reader rebuilds it from the depth)."""
    seen = 0
    for name, ps, ref, unit, mrt in _gbuffer_surface_units(library):
        assert ref is not None, f"{name}: a G-buffer unit without a fragment or compute program"
        prog = library.programs[ref.name]
        samplers = {p.values[0]: p.name for p in list(prog.default_params) + list(ref.params)
                    if p.kind == "named" and p.type == "int"}
        assert mrt != 1, f"{name}: unit {unit} reads the view-position surface"
        want = NORMAL_SAMPLER if mrt == 0 else "sDepth"
        assert samplers.get(unit) == want, f"{name}: unit {unit} (mrt {mrt}) -> {samplers}"
        decoder = "SSAO_SURFACE_GLSL" if mrt == 0 else "SSAO_SURFACE_DEPTH_GLSL"
        assert f"#define {decoder}" in shader_source(prog.source), \
            f"{name}: {prog.source} does not include the G-buffer's decoder"
        seen += 1
    assert seen >= 30
