"""How the tests run each SSAO technique: programs, samplers and defaults.

Defaults are read from the compiled materials (materials/SSAO/*.material),
the one place they live; ``test_ssao_scripts`` checks them against the OGRE
sample's sliders (../shared/notes/ssao-sample-reference.md).
"""
from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Iterator

import numpy as np

from ssao_harness import (KERNEL_FILES, ShaderRunner, Texture, camera_uniforms, depth_texture,
                          kernel_texture, normal_texture)
from ssao_scenes import GBuffer


@functools.lru_cache(maxsize=None)
def _library():
    from compositor.resource_groups import ResourceConfig, default_resources_cfg
    from compositor.library.load import load_config

    return load_config(ResourceConfig.parse(default_resources_cfg()), cache=False)["General"]


@functools.lru_cache(maxsize=None)
def catalog():
    """The project's scripts as the front end sees them (what the fetch
    declarations read the materials' defaults from)."""
    from compositor.frontend.catalog import Catalog

    return Catalog(_library())


@functools.lru_cache(maxsize=None)
def material_params(material: str) -> dict[str, float]:
    """The scalar ``param_named`` values (the settings) a material's fragment
    program reference sets, in its order (what the executor binds over the
    program defaults)."""
    ps = _library().materials[material].techniques[0].passes[0]
    return {p.name: float(p.values[0]) for p in ps.programs["fragment"].params
            if p.kind == "named" and p.type == "float"}


def material_vector(material: str, uniform: str) -> tuple[float, ...]:
    """A vector constant a material's fragment program reference sets
    (the cross bilateral passes' ``cDirection``)."""
    ps = _library().materials[material].techniques[0].passes[0]
    return next(tuple(float(v) for v in p.values) for p in ps.programs["fragment"].params
                if p.kind == "named" and p.name == uniform)


@dataclass(frozen=True)
class Technique:
    name: str
    fragment: str
    kernel_sampler: str | None = None
    #: The materials whose parameters the shader takes (later ones win).
    materials: tuple[str, ...] = ()

    @property
    def params(self) -> dict[str, float]:
        out: dict[str, float] = {}
        for m in self.materials:
            out.update(material_params(m))
        return out


TECHNIQUES: dict[str, Technique] = {
    "Crytek": Technique("Crytek", "CrytekFP.glsl", "sRotation", ("SSAO/Crytek",)),
    "HemisphereMC": Technique("HemisphereMC", "HemisphereMCFP.glsl", "sKernel",
                              ("SSAO/HemisphereMC",)),
    "HorizonBased": Technique("HorizonBased", "HorizonBasedFP.glsl", "sRand",
                              ("SSAO/HorizonBased",)),
    "Volumetric": Technique("Volumetric", "VolumetricFP.glsl", "sKernel", ("SSAO/Volumetric",)),
    "CreaseShading": Technique("CreaseShading", "CreaseShadingFP.glsl", None,
                               ("SSAO/CreaseShading",)),
    # The blur's tap spacing is set by both passes; the harness runs both with one value.
    "UnsharpMask": Technique("UnsharpMask", "UnsharpMaskFP.glsl", None,
                             ("SSAO/UnsharpMask/GaussianBlurX", "SSAO/UnsharpMask")),
    "GTAO": Technique("GTAO", "GTAOFP.glsl", None, ("SSAO/GTAO",)),
    "VisibilityBitmask": Technique("VisibilityBitmask", "VisibilityBitmaskFP.glsl", None,
                                   ("SSAO/VisibilityBitmask",)),
    # its back-face layer here: every surface a slab BACK_FACE_SLAB thick
    "VisibilityBitmaskBackFaces": Technique(
        "VisibilityBitmaskBackFaces", "VisibilityBitmaskBackFacesFP.glsl", None,
        ("SSAO/VisibilityBitmaskBackFaces",)),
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
            "sNormalDepth": normal_texture(gbuf.normal_depth),
            "sDepth": depth_texture(gbuf.view_depth())}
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

_CROSS_X = "SSAO/HorizonBased/CrossBilateralFilter/X"
_CROSS_Y = "SSAO/HorizonBased/CrossBilateralFilter/Y"

FILTERS = ("NoFilter", "BoxFilter", "SmartBoxFilter", "CrossBilateralFilter", "EdgeAwareFilter")

class _FilterDefaults(Mapping):
    """filter -> its material's parameters, read when first asked for."""

    _MATERIALS = {"EdgeAwareFilter": "SSAO/Post/EdgeAwareFilter",
                  "SmartBoxFilter": "SSAO/Post/SmartBoxFilter",
                  # X and Y share their values (test_ssao_scripts checks it)
                  "CrossBilateralFilter": "SSAO/HorizonBased/CrossBilateralFilter/X"}

    def __getitem__(self, name: str) -> dict[str, float]:
        return dict(material_params(self._MATERIALS[name]))

    def __iter__(self) -> Iterator[str]:
        return iter(self._MATERIALS)

    def __len__(self) -> int:
        return len(self._MATERIALS)


FILTER_DEFAULTS: Mapping[str, dict[str, float]] = _FilterDefaults()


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
        {"sNormalDepth": normal_texture(gbuf.normal_depth)}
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
                       {**cam, **params, "cDirection": material_vector(_CROSS_X, "cDirection")},
                       defines)
        # the intermediate texture is PF_FLOAT32_R: only red survives
        out = runner.run("CrossBilateralFilterFP.glsl", size,
                         {"sAccessibility": Texture(np.ascontiguousarray(x[..., 0]),
                                                    address="clamp"),
                          **normals, "sDepth": depth},
                         {**cam, **params, "cDirection": material_vector(_CROSS_Y, "cDirection")},
                         defines)
    else:
        raise KeyError(name)
    return out[..., 0]
