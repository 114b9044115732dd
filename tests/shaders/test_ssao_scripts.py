"""The SSAO sample's scripts (materials/SSAO) against its shaders and media.

The script compiler checks the scripts' syntax and references inside the
resource group; these tests check what it cannot know: that every GLSL source
and texture file exists, that each parameter and sampler names a uniform the
shader declares, that sampler units follow the texture units, that the
defaults are the ones the shader tests use, and that every technique has a
chain with every filter. The last test runs every declared chain through the
real executor once.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from compositor.defs.model import MaterialDef
from compositor.resource_groups import ResourceConfig, default_resources_cfg
from ssao_harness import KERNEL_FILES, REPO, SHADER_DIR, TEXTURE_DIR, shader_source
from ssao_techniques import FILTER_DEFAULTS, FILTERS, TECHNIQUES, material_vector

SCRIPT_DIR = REPO / "materials" / "SSAO"
SAMPLE_TECHNIQUES = list(TECHNIQUES)
DEBUG_VIEWS = ["ShowDepth", "ShowNormals", "ShowViewPos"]


@pytest.fixture(scope="module")
def library():
    from compositor.library.load import load_config

    libs = load_config(ResourceConfig.parse(default_resources_cfg()), cache=False)
    return libs["General"]


def _mine(path: str) -> bool:
    return Path(path).resolve().is_relative_to(SCRIPT_DIR)


def _uniforms(file: str) -> dict[str, str]:
    """uniform name -> GLSL type, from a shader's text as the executor loads it."""
    source = shader_source(file)
    return {m.group(2): m.group(1)
            for m in re.finditer(r"^\s*uniform\s+(\w+)\s+(\w+)\s*;", source, re.M)}


def _my_materials(library) -> list[MaterialDef]:
    return [m for m in library.materials.values() if _mine(m.loc.file)]


def test_scripts_compile_without_diagnostics(library):
    mine = [d for d in library.diagnostics if _mine(d.loc.file)]
    assert not mine, "\n".join(d.format() for d in mine)
    assert len(_my_materials(library)) >= 18


def test_check_command_reports_no_errors(capsys):
    from compositor.cli import main

    # with the shaders, since check also finds every program's source
    rc = main(["check", "--no-cache", str(SCRIPT_DIR), str(REPO / "materials" / "Base.program"),
               str(REPO / "shaders")])
    out = capsys.readouterr()
    assert rc == 0, out.err + out.out
    assert "0 errors" in out.out + out.err


def test_every_program_source_exists_and_names_real_uniforms(library):
    programs = [p for p in library.programs.values() if _mine(p.loc.file)]
    assert len(programs) >= 19
    for prog in programs:
        src = SHADER_DIR / prog.source
        assert src.is_file(), f"{prog.name}: source {prog.source} not in shaders/SSAO"
        uniforms = _uniforms(prog.source)
        for p in prog.default_params:
            assert p.name in uniforms, f"{prog.name}: {p.name} is not a uniform of {src.name}"
            if p.kind == "named" and p.type == "int":
                assert uniforms[p.name] == "sampler2D", f"{prog.name}: {p.name}"


def test_samplers_follow_texture_units(library):
    """Sampler ``param_named sX int N`` binds unit N: every sampler of a
    program is bound, to distinct units, each of which the material's pass has;
    a compute program's image (``unordered_access_mip``) is bound at its unit's
    index (``layout(binding = N)``), as the executor binds it."""
    for mat in _my_materials(library):
        for tech in mat.techniques:
            for ps in tech.passes:
                ref = ps.programs.get("fragment") or ps.programs.get("compute")
                assert ref is not None, mat.name
                prog = library.programs[ref.name]
                samplers = {n for n, t in _uniforms(prog.source).items()
                            if t.startswith("sampler")}
                bound = {p.name: p.values[0] for p in prog.default_params
                         if p.kind == "named" and p.name in samplers}
                assert set(bound) == samplers, f"{mat.name}: unbound {samplers - set(bound)}"
                images = [i for i, tu in enumerate(ps.texture_units)
                          if tu.unordered_access_mip is not None]
                assert sorted(bound.values()) == [i for i in range(len(ps.texture_units))
                                                  if i not in images], mat.name
                bindings = [int(b) for b in re.findall(r"layout\(binding = (\d+)[^)]*\)\s*"
                                                       r"(?:writeonly\s+)?uniform\s+image2D",
                                                       shader_source(prog.source))]
                assert bindings == images, mat.name


_GLSL_TYPE = {"float": "float", "float2": "vec2", "float3": "vec3", "float4": "vec4"}


def test_material_params_name_real_uniforms(library):
    for mat in _my_materials(library):
        for tech in mat.techniques:
            for ps in tech.passes:
                for stage, ref in ps.programs.items():
                    if ref.name.startswith("Ogre/"):
                        continue
                    prog = library.programs[ref.name]
                    uniforms = _uniforms(prog.source)
                    for p in ref.params:
                        assert p.name in uniforms, f"{mat.name}: {p.name} not in {prog.source}"
                        # sliders are floats; a per-pass constant (cDirection) may be a vector
                        assert uniforms[p.name] == _GLSL_TYPE[p.type], \
                            f"{mat.name}: {p.name} is {p.type}, the shader's {uniforms[p.name]}"


def test_texture_files_exist(library):
    for mat in _my_materials(library):
        for tech in mat.techniques:
            for ps in tech.passes:
                for tu in ps.texture_units:
                    if tu.texture:
                        assert (TEXTURE_DIR / tu.texture).is_file(), f"{mat.name}: {tu.texture}"
                        assert tu.filtering[:2] == ("none", "none") or tu.filtering[0] == "point"
                    if tu.content_type == "compositor":
                        ref = tu.compositor_ref
                        if ref is not None and ref.texture == "mrt" and ref.mrt == 2 \
                                and tu.address_mode[0] == "border":
                            # the depth surface reads 0 (background) off screen
                            assert tu.border_colour[0] == 0.0, mat.name
                        else:
                            assert tu.address_mode[0] == "clamp", mat.name


def test_kernel_textures_are_the_ones_the_tests_bind(library):
    for name, file in KERNEL_FILES.items():
        mat = library.materials[f"SSAO/{name}"]
        files = [tu.texture for tu in mat.techniques[0].passes[0].texture_units if tu.texture]
        assert files == [file], name


def _material_params(library, material: str) -> dict[str, float]:
    ps = library.materials[material].techniques[0].passes[0]
    return {p.name: float(p.values[0]) for p in ps.programs["fragment"].params
            if p.type == "float"}


#: The uniforms each shader test binds from the materials (names only: the
#: values are the materials', checked against the OGRE sample below).
_HARNESS_PARAMS = {
    "Crytek": {"cSampleInScreenspace", "cSampleLengthScreenSpace", "cSampleLengthWorldSpace",
               "cOffsetScale", "cDefaultAccessibility", "cEdgeHighlight", "cSampleCount",
               "cIterativeScaling"},
    "HemisphereMC": {"cSampleInScreenspace", "cSampleLengthScreenSpace",
                     "cSampleLengthWorldSpace", "cSampleLengthExponent", "cSampleCount",
                     "cMarchSteps"},
    "HorizonBased": {"cSampleInScreenspace", "cSampleLengthScreenSpace",
                     "cSampleLengthWorldSpace", "cAngleBias", "cNumDirections", "cNumSteps"},
    "Volumetric": {"cSampleInScreenspace", "cSampleLengthScreenSpace",
                   "cSampleLengthWorldSpace", "cSampleCount"},
    "CreaseShading": {"cMinimumCrease", "cRange", "cBias", "cAverager", "cKernelSize"},
    "UnsharpMask": {"cKernelWidthBias", "cLambda"},
    "GTAO": {"cSampleInScreenspace", "cSampleLengthScreenSpace", "cSampleLengthWorldSpace",
             "cSliceCount", "cStepsPerSide", "cFalloffRange", "cThinOccluder",
             "cSampleDistribution", "cSequence", "cTemporalNoise"},
    "VisibilityBitmask": {"cSampleInScreenspace", "cSampleLengthScreenSpace",
                          "cSampleLengthWorldSpace", "cSliceCount", "cStepsPerSide",
                          "cThickness", "cSampleDistribution", "cSequence"},
    "VisibilityBitmaskBackFaces": {"cSampleInScreenspace", "cSampleLengthScreenSpace",
                                   "cSampleLengthWorldSpace", "cSliceCount", "cStepsPerSide",
                                   "cThickness", "cSampleDistribution", "cSequence"},
}


@pytest.mark.parametrize("name", SAMPLE_TECHNIQUES)
def test_the_shader_tests_run_with_the_materials_defaults(library, name):
    """The harness reads each shader's defaults from the compiled material."""
    expected = _material_params(library, f"SSAO/{name}")
    if name == "UnsharpMask":
        # the two halves of the blur have the same tap spacing
        blur = _material_params(library, "SSAO/UnsharpMask/GaussianBlurX")
        assert expected["cKernelWidthBias"] == blur["cKernelWidthBias"]
        expected = {**blur, **expected}
    assert TECHNIQUES[name].params == pytest.approx(expected)
    assert set(TECHNIQUES[name].params) == _HARNESS_PARAMS[name]


def test_filter_defaults_match(library):
    assert _material_params(library, "SSAO/Post/SmartBoxFilter") == \
        pytest.approx(FILTER_DEFAULTS["SmartBoxFilter"])
    for axis in "XY":
        assert _material_params(library, f"SSAO/HorizonBased/CrossBilateralFilter/{axis}") == \
            pytest.approx(FILTER_DEFAULTS["CrossBilateralFilter"])
    assert set(FILTER_DEFAULTS["CrossBilateralFilter"]) == {"cPhotometricExponent",
                                                            "cSpatialSigma"}
    # one program for both passes: the materials set its direction
    for axis, direction in (("X", (1.0, 0.0)), ("Y", (0.0, 1.0))):
        assert material_vector(f"SSAO/HorizonBased/CrossBilateralFilter/{axis}",
                               "cDirection") == direction


def test_sample_reference_defaults(library):
    """The OGRE sample's slider defaults (ssao-sample-reference.md)."""
    crytek = _material_params(library, "SSAO/Crytek")
    assert crytek["cSampleLengthScreenSpace"] == pytest.approx(0.06)
    assert crytek["cSampleLengthWorldSpace"] == 2.0
    assert crytek["cOffsetScale"] == pytest.approx(0.01)
    assert crytek["cDefaultAccessibility"] == 0.5
    assert crytek["cEdgeHighlight"] == 0.0
    assert crytek["cSampleCount"] == 32
    assert _material_params(library, "SSAO/HemisphereMC")["cSampleLengthExponent"] == 1.0
    hb = _material_params(library, "SSAO/HorizonBased")
    assert hb["cAngleBias"] == pytest.approx(0.2)
    assert hb["cNumDirections"] * hb["cNumSteps"] == 28
    crease = _material_params(library, "SSAO/CreaseShading")
    assert crease == pytest.approx({"cMinimumCrease": 0.2, "cRange": 1.0, "cBias": 1.0,
                                    "cAverager": 24.0, "cKernelSize": 3.0})
    assert _material_params(library, "SSAO/UnsharpMask")["cLambda"] == 5.0
    assert _material_params(library, "SSAO/UnsharpMask/GaussianBlurX")["cKernelWidthBias"] == 1.0


def test_compositors_have_ogre_names(library):
    names = {"SSAO/GBuffer", "SSAO/Post/Modulate",
             *(f"SSAO/{t}" for t in SAMPLE_TECHNIQUES), *(f"SSAO/{v}" for v in DEBUG_VIEWS),
             *(f"SSAO/Post/{f}" for f in FILTERS)}
    assert names <= set(library.compositors)


def test_gbuffer_layout(library):
    tech = library.compositors["SSAO/GBuffer"].techniques[0]
    tex = {t.name: t for t in tech.textures}
    assert tex["mrt"].formats == ("PF_FLOAT16_GR", "PF_FLOAT32_RGBA", "PF_FLOAT32_R")
    assert tex["occlusion"].formats == ("PF_FLOAT32_R",)
    assert tex["scene"].formats == ("PF_BYTE_RGBA",)
    assert all(t.scope == "chain" for t in tex.values())
    mrt = next(t for t in tech.targets if t.output == "mrt")
    assert mrt.material_scheme == "GBuffer"
    clear = mrt.passes[0]
    assert clear.type == "clear" and clear.colour == (0.0, 0.0, 0.0, 0.0)
    gbuffer = library.materials["SSAO/GBuffer"]
    assert gbuffer.technique_for("GBuffer") is not None


def test_every_technique_has_a_chain_with_every_filter(library):
    for t in SAMPLE_TECHNIQUES:
        for f in FILTERS:
            chain = library.chains[f"SSAO/{t}/{f}"]
            assert chain.enabled == ["SSAO/GBuffer", f"SSAO/{t}", f"SSAO/Post/{f}"]
            assert [e.compositor for e in chain.entries][-1] == "SSAO/Post/Modulate"
    for v in DEBUG_VIEWS:
        assert library.chains[f"SSAO/GBuffer/{v}"].enabled == ["SSAO/GBuffer", f"SSAO/{v}"]


# --------------------------------------------------------------------------
# Through the real executor
# --------------------------------------------------------------------------

@pytest.fixture(scope="module")
def executor_resources():
    from compositor.api import Resources

    res = Resources.from_cfg()
    yield res


def _plane_scene():
    from compositor.scene.model import Mesh, Scene
    from ssao_scenes import CORNELL_CAMERA, Quad, quad_mesh, room

    meshes = []
    for i, q in enumerate(room() + [Quad((0.0, 5.0, -4.9), (3.0, 0.0, 0.0), (0.0, 3.0, 0.0))]):
        v, n, f = quad_mesh(q, 4)
        meshes.append(Mesh(f"quad{i}", v.astype(np.float32), n.astype(np.float32),
                           f.astype(np.uint32)))
    return Scene("ssao-test-room", meshes, CORNELL_CAMERA)


@pytest.mark.parametrize("chain", [f"SSAO/{t}/{f}" for t in SAMPLE_TECHNIQUES for f in FILTERS]
                         + [f"SSAO/GBuffer/{v}" for v in DEBUG_VIEWS])
def test_chain_runs_in_the_executor(executor_resources, chain):
    """Every declared chain builds, runs, and writes valid accessibility: the
    centre of a board on the back wall is open, the floor's corner is darker."""
    scene = _plane_scene()
    graph = executor_resources.compile(chain, (96, 72))
    image = graph.render(scene).image
    assert image.shape[:2] == (72, 96)
    assert np.all(np.isfinite(image))
    if "/GBuffer/" in chain:
        assert image[..., :3].max() > 0.1
        return
    ao = image[..., 0]
    assert ao.min() >= 0.0 and ao.max() <= 1.0
    from ssao_scenes import CORNELL_CAMERA, pixel_of
    r, c = pixel_of(CORNELL_CAMERA, 96, 72, (0.0, 5.0, -4.9))      # the board's centre
    open_ = ao[r - 1:r + 2, c - 2:c + 2].mean()
    assert open_ >= 0.98
    r, c = pixel_of(CORNELL_CAMERA, 96, 72, (-4.8, 0.2, -4.8))     # floor / back / left corner
    assert ao[r - 1:r + 2, c - 2:c + 2].mean() < open_ - 0.005


def _fragment_params(library, material: str) -> dict:
    ps = library.materials[material].techniques[0].passes[0]
    return {p.name: p for p in ps.programs["fragment"].params if p.kind == "named"}


def test_the_scripts_are_written_with_the_language(library):
    """Every technique derives from the abstract SSAO/Technique (imported
    from SSAO.material): its G-buffer units come first, from there."""
    text = {p.name: p.read_text() for p in SCRIPT_DIR.glob("*.material")}
    for name in SAMPLE_TECHNIQUES:
        if name == "UnsharpMask":
            continue
        mat = library.materials[f"SSAO/{name}"]
        units = mat.techniques[0].passes[0].texture_units
        assert [u.name for u in units[:2]] == ["normal_depth", "view_depth"], name
        assert [(u.compositor_ref.texture, u.compositor_ref.mrt) for u in units[:2]] == \
            [("mrt", 0), ("mrt", 2)], name
    # no script but the bases spells out a G-buffer unit
    spelled = [n for n, t in text.items() if "content_type compositor SSAO/GBuffer mrt" in t]
    assert spelled == ["SSAO.material"]
    assert "SSAO/Technique" not in library.materials     # abstract: never a material


def test_sliders_survive_inheritance(library):
    """The cross bilateral passes inherit their parameters (and their //!
    declarations) from the abstract SSAO/Post/CrossBilateralFilter; the
    techniques' radius lines get their values from SSAO/Technique's variables."""
    base_line = next(i for i, ln in enumerate(
        (SCRIPT_DIR / "SSAOPost.material").read_text().splitlines(), 1)
        if "abstract material SSAO/Post/CrossBilateralFilter" in ln)
    for axis in "XY":
        params = _fragment_params(library, f"SSAO/HorizonBased/CrossBilateralFilter/{axis}")
        for name, label in (("cPhotometricExponent", "photometric exponent"),
                            ("cSpatialSigma", "spatial sigma (px)")):
            slider = params[name].slider
            assert slider is not None and slider.label == label, (axis, name)
            assert slider.loc.file.endswith("SSAOPost.material") and slider.loc.line > base_line
    sigma = _fragment_params(library, "SSAO/HorizonBased/CrossBilateralFilter/Y")["cSpatialSigma"]
    assert sigma.slider.lo == 0.25 and sigma.slider.hi == 16.0 and sigma.values == (3.0,)
    for name in ("Crytek", "HemisphereMC", "GTAO"):
        radius = _fragment_params(library, f"SSAO/{name}")["cSampleLengthWorldSpace"]
        assert radius.values == (2.0,) and radius.slider.label == "world-space length"


def test_the_compositors_derive_from_abstract_bases(library):
    """Every technique compositor is SSAO/Technique's target with its own
    material (set $material), every one-pass filter and debug view
    SSAO/OutputQuad's: the same compiled compositor as one written out."""
    text = (SCRIPT_DIR / "SSAO.compositor").read_text() + \
        (SCRIPT_DIR / "SSAOPost.compositor").read_text()
    assert text.count("material SSAO/BackgroundMask") == 2    # the base's, the bilateral's
    for name in SAMPLE_TECHNIQUES:
        if name == "UnsharpMask":
            continue
        comp = library.compositors[f"SSAO/{name}"]
        (target,) = [t for t in comp.techniques[0].targets if t.output == "occlusion"]
        assert [p.material for p in target.passes] == ["SSAO/BackgroundMask", f"SSAO/{name}"]
    for name in ("Post/NoFilter", "Post/BoxFilter", "ShowDepth"):
        out = library.compositors[f"SSAO/{name}"].techniques[0].output_target
        assert [p.material for p in out.passes] == [f"SSAO/{name}"]
    assert "SSAO/Technique" not in library.compositors


#: Top-level classes of OGRE 1.x's material and compositor scripts that the
#: sample uses (abstract passes, texture units and materials are OGRE's too).
_OGRE_TOP = {"material", "compositor", "vertex_program", "fragment_program", "compute_program",
             "pass", "texture_unit"}


def test_the_ogre_scripts_stay_in_ogres_language():
    """The .material and .compositor files use OGRE's language only (import,
    set, abstract, inheritance, its object classes): chains and their
    templates are our own class and live in SSAO.chain."""
    for path in sorted(SCRIPT_DIR.glob("*.material")) + sorted(SCRIPT_DIR.glob("*.compositor")):
        for n, line in enumerate(path.read_text().splitlines(), 1):
            code = line.split("//", 1)[0]
            assert "<" not in code and " each " not in f" {code.strip()} ", f"{path.name}:{n}"
            m = re.match(r"(abstract\s+)?(\w+)\s", code)
            if m and m.group(2) not in ("import", "set"):
                assert m.group(2) in _OGRE_TOP, f"{path.name}:{n}: {m.group(2)}"
            if code.startswith("import "):
                # OGRE's form: import NAME from FILE, a file of the same group
                assert re.fullmatch(r"import \S+ from [\w.]+\s*", code), f"{path.name}:{n}"
                assert (SCRIPT_DIR / code.split()[-1]).is_file(), f"{path.name}:{n}"
