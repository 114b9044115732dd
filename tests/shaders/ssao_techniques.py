"""How the tests run each SSAO technique: programs, samplers and defaults.

Defaults are the materials' (materials/SSAO/*.material), which follow the
OGRE sample's sliders (../shared/notes/ssao-sample-reference.md);
``test_ssao_scripts`` checks that the two agree once the script compiler can
load the materials.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ssao_harness import (KERNEL_FILES, ShaderRunner, Texture, camera_uniforms, depth_texture,
                          kernel_texture)
from ssao_scenes import GBuffer


@dataclass(frozen=True)
class Technique:
    name: str
    fragment: str
    kernel_sampler: str | None = None
    params: dict = field(default_factory=dict)


#: The sample-length parameters shared by the four sampling techniques.
_LENGTHS = {"cSampleInScreenspace": 0.0, "cSampleLengthScreenSpace": 0.06,
            "cSampleLengthWorldSpace": 2.0}

TECHNIQUES: dict[str, Technique] = {
    "Crytek": Technique("Crytek", "CrytekFP.glsl", "sRotation", {
        **_LENGTHS, "cOffsetScale": 0.01, "cDefaultAccessibility": 0.5,
        "cEdgeHighlight": 0.0, "cSampleCount": 32.0, "cIterativeScaling": 0.0}),
    "HemisphereMC": Technique("HemisphereMC", "HemisphereMCFP.glsl", "sKernel", {
        **_LENGTHS, "cSampleLengthExponent": 1.0, "cSampleCount": 32.0, "cMarchSteps": 0.0}),
    "HorizonBased": Technique("HorizonBased", "HorizonBasedFP.glsl", "sRand", {
        **_LENGTHS, "cAngleBias": 0.2, "cNumDirections": 4.0, "cNumSteps": 7.0}),
    "Volumetric": Technique("Volumetric", "VolumetricFP.glsl", "sKernel", {
        **_LENGTHS, "cSampleCount": 32.0}),
    "CreaseShading": Technique("CreaseShading", "CreaseShadingFP.glsl", None, {
        "cMinimumCrease": 0.2, "cRange": 1.0, "cBias": 1.0, "cAverager": 24.0,
        "cKernelSize": 3.0}),
    "UnsharpMask": Technique("UnsharpMask", "UnsharpMaskFP.glsl", None, {
        "cKernelWidthBias": 1.0, "cLambda": 5.0}),
    "GTAO": Technique("GTAO", "GTAOFP.glsl", None, {
        **_LENGTHS, "cSliceCount": 2.0, "cStepsPerSide": 8.0, "cFalloffRange": 0.02,
        "cThinOccluder": 0.0, "cSampleDistribution": 0.5}),
    "VisibilityBitmask": Technique("VisibilityBitmask", "VisibilityBitmaskFP.glsl", None, {
        **_LENGTHS, "cSliceCount": 2.0, "cStepsPerSide": 8.0, "cThickness": 1.5,
        "cSampleDistribution": 0.5}),
    # its back-face layer here: every surface a slab BACK_FACE_SLAB thick
    "VisibilityBitmaskBackFaces": Technique(
        "VisibilityBitmaskBackFaces", "VisibilityBitmaskBackFacesFP.glsl", None, {
            **_LENGTHS, "cSliceCount": 2.0, "cStepsPerSide": 8.0, "cThickness": 1.5,
            "cSampleDistribution": 0.5}),
}

#: The thickness of the analytic back-face layer VisibilityBitmaskBackFaces
#: gets (world units behind every surface; where the G-buffer is
#: background, none).
BACK_FACE_SLAB = 1.0

#: Techniques with a sample count uniform (name -> (uniform, default)).
SAMPLE_COUNTS = {"Crytek": "cSampleCount", "HemisphereMC": "cSampleCount",
                 "Volumetric": "cSampleCount"}


def run_technique(runner: ShaderRunner, name: str, gbuf: GBuffer,
                  defines: dict | None = None, **overrides) -> np.ndarray:
    """The occlusion (H, W) a technique writes for ``gbuf``."""
    tech = TECHNIQUES[name]
    size = gbuf.size
    cam = camera_uniforms(gbuf.camera, *size)
    params = {**tech.params, **overrides}
    if name == "UnsharpMask":
        out = run_unsharp_mask(runner, gbuf, params, cam, defines)
    else:
        textures: dict[str, Texture | np.ndarray] = {
            "sNormalDepth": gbuf.normal_depth, "sDepth": depth_texture(gbuf.view_depth())}
        if tech.kernel_sampler:
            textures[tech.kernel_sampler] = kernel_texture(KERNEL_FILES[name])
        if name == "VisibilityBitmaskBackFaces":
            z = gbuf.view_depth()
            with np.errstate(invalid="ignore"):
                back = np.where(z > 0.0, z + BACK_FACE_SLAB, 0.0).astype(np.float32)
            textures["sBackDepth"] = Texture(back, address="clamp")
        out = runner.run(tech.fragment, size, textures, {**cam, **params}, defines)
    # the occlusion texture is PF_FLOAT32_R: only red survives
    return out[..., 0]


def unsharp_blur_x(runner: ShaderRunner, depth: np.ndarray, size: tuple[int, int],
                   params: dict, cam: dict, defines: dict | None = None) -> np.ndarray:
    """SSAO/UnsharpMask's first pass: the horizontal blur (H, W) of ``depth``
    (surface 2, clamp-addressed as its material binds it)."""
    blur = {"cKernelWidthBias": params["cKernelWidthBias"],
            "cViewportSize": cam["cViewportSize"], "farClipDistance": cam["farClipDistance"]}
    bx = runner.run("GaussianBlurXFP.glsl", size, {"sDepth": Texture(depth, address="clamp")},
                    blur, defines)
    # the blurX texture is PF_FLOAT32_R: only red survives
    return np.ascontiguousarray(bx[..., 0])


def unsharp_darken(runner: ShaderRunner, blur_x: np.ndarray, depth: np.ndarray,
                   size: tuple[int, int], params: dict, cam: dict,
                   defines: dict | None = None) -> np.ndarray:
    """SSAO/UnsharpMask's second pass: the vertical blur of ``blur_x`` and
    the darkening against ``depth``; the RGBA result (H, W, 4)."""
    return runner.run("UnsharpMaskFP.glsl", size,
                      {"sBlurX": Texture(blur_x, address="clamp"),
                       "sDepth": Texture(depth, address="clamp")},
                      {"cKernelWidthBias": params["cKernelWidthBias"],
                       "cLambda": params["cLambda"], "cViewportSize": cam["cViewportSize"]},
                      defines)


def run_unsharp_mask(runner: ShaderRunner, gbuf: GBuffer, params: dict, cam: dict,
                     defines: dict | None = None) -> np.ndarray:
    """The two passes of SSAO/UnsharpMask: blur X, then blur Y with the depth
    darkening; the RGBA result (H, W, 4)."""
    z = gbuf.view_depth()
    bx = unsharp_blur_x(runner, z, gbuf.size, params, cam, defines)
    return unsharp_darken(runner, bx, z, gbuf.size, params, cam, defines)


# --------------------------------------------------------------------------
# Filters (SSAO/Post/*)
# --------------------------------------------------------------------------

FILTERS = ("NoFilter", "BoxFilter", "SmartBoxFilter", "CrossBilateralFilter", "EdgeAwareFilter")

FILTER_DEFAULTS = {
    "EdgeAwareFilter": {"cEdgeTolerance": 0.02},
    "SmartBoxFilter": {"cPhotometricExponent": 10.0},
    "CrossBilateralFilter": {"cPhotometricExponent": 10.0, "cSpatialSigma": 3.0},
}


def run_filter(runner: ShaderRunner, name: str, occlusion: np.ndarray, gbuf: GBuffer,
               defines: dict | None = None, **overrides) -> np.ndarray:
    """What SSAO/Post/<name> renders for an occlusion image (H, W)."""
    size = gbuf.size
    cam = camera_uniforms(gbuf.camera, *size)
    # the occlusion texture is PF_FLOAT32_R, clamp-addressed
    occ = Texture(np.asarray(occlusion, dtype=np.float32), address="clamp")
    params = {**FILTER_DEFAULTS.get(name, {}), **overrides}
    depth = depth_texture(gbuf.view_depth())
    view = {"cViewportSize": cam["cViewportSize"]}
    # the depth-difference variant reads no normal: the sampler is not in the program
    normals = {} if defines and "SSAO_FILTER_DEPTH_DIFFERENCE" in defines else \
        {"sNormalDepth": gbuf.normal_depth}
    if name == "NoFilter":
        out = runner.run("NoFilterFP.glsl", size, {"sOcclusion": occ}, view, defines)
    elif name == "BoxFilter":
        out = runner.run("BoxFilterFP.glsl", size, {"sOcclusion": occ}, view, defines)
    elif name == "SmartBoxFilter":
        out = runner.run("SmartBoxFilterFP.glsl", size,
                         {"sOcclusion": occ, **normals, "sDepth": depth},
                         {**cam, **params}, defines)
    elif name == "EdgeAwareFilter":
        out = runner.run("EdgeAwareFilterFP.glsl", size,
                         {"sOcclusion": occ, **normals, "sDepth": depth},
                         {**cam, **params}, defines)
    elif name == "CrossBilateralFilter":
        x = runner.run("CrossBilateralFilterFP.glsl", size,
                       {"sAccessibility": occ, **normals, "sDepth": depth},
                       {**cam, **params, "cDirection": (1.0, 0.0)}, defines)
        # the intermediate texture is PF_FLOAT32_R: only red survives
        out = runner.run("CrossBilateralFilterFP.glsl", size,
                         {"sAccessibility": Texture(np.ascontiguousarray(x[..., 0]),
                                                    address="clamp"),
                          **normals, "sDepth": depth},
                         {**cam, **params, "cDirection": (0.0, 1.0)}, defines)
    else:
        raise KeyError(name)
    return out[..., 0]
