"""The texture fetches each SSAO pass makes per pixel, as a function of its parameters.

A pass's *fetch floor* (:mod:`compositor.ssao.floor`) repeats exactly these
fetches -- same textures, same formats, a similar pixel footprint -- with no
arithmetic; the ratio of the pass's time to its floor's is what the shader's
arithmetic and control flow cost on top of its memory traffic.

Counts are the fetches of an interior pixel that the estimator uses, read
from the shaders (``shaders/SSAO``):

=========================  ==========================================================
pass (material)            fetches per pixel
=========================  ==========================================================
SSAO/HemisphereMC          normal 1, depth 1 + n, kernel n (0 for n = 32: constants)
SSAO/Crytek                normal 1, depth 1 + n, rotation 1
SSAO/HorizonBased          normal 1, depth 1 + d s, rotation 1
SSAO/Volumetric            normal 1, depth 1 + n, kernel n (0 for n = 32)
SSAO/CreaseShading         normal 1, depth 1 + 4 R (R + 1)   (R = CREASE_RINGS, 2)
UnsharpMask blur X         depth 19
SSAO/UnsharpMask           blur 19 (the vertical blur), depth 1
SSAO/Post/NoFilter         occlusion 1
SSAO/Post/BoxFilter        occlusion 25
SSAO/Post/SmartBoxFilter   normal 1, depth 26, occlusion 26
SSAO/Post/EdgeAwareFilter  gathers over the 5x5 window's 9 quads of 2x2 texels: depth 9,
                           normal 18 (its two stored channels), occlusion 9 (36 reads)
EdgeAwareFilter/AnySize    depth 25, normal 25 (fetched: the G-buffer is another size),
                           occlusion 9 gathers (59 reads)
CrossBilateralFilter X, Y  normal 1, depth 14, occlusion (or the X result) 14
CrossBilateralFilter7 X, Y normal 1, depth 8, occlusion (or the X result) 8
SSAO/BackgroundMask        depth 1
SSAO/Post/Modulate         two RGBA8 fetches
=========================  ==========================================================

A *read* is one texture instruction: a fetch of one texel, or a gather
(``textureGather``) of one channel of the 2x2 texels around a corner. The
floor makes a gather as a gather, so that what it costs is what llvmpipe
charges for it, measured, not a count of fetches it stands for: the
edge-aware filter's 36 gathers replace 75 fetches of the same texels (its
pass takes 0.71-0.74x the time it took with the fetches,
``tests/shaders/bench_edge_filter_costs.py``), while as a bare floor they cost
1.37x the 78 fetches the floor made before (``tests/shaders/bench_edge_filter_floor.py``).
:attr:`PassFetches.total` counts reads, :attr:`PassFetches.texels` the
texels they touch.

Every technique but UnsharpMask, and the bilateral filter's X pass, first
draw SSAO/BackgroundMask (one depth fetch) and then run on geometry only.

"normal" is G-buffer surface 0 (PF_FLOAT16_GR: the octahedral normal), "depth" surface 2
(PF_FLOAT32_R), "occlusion" the chain's occlusion texture and "blur"
UnsharpMask's horizontal blur (PF_FLOAT32_R both), "kernel" and "rotation"
the small 8-bit kernel textures. Footprints are in pixels: a disk
of the projected sample radius (interleaved: turned per pixel of the 4x4
tile, as the techniques turn their kernels), HBAO's four rays, the crease
diamond, a filter's line or box.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

from compositor.errors import UsageError
from compositor.frontend.catalog import Catalog
from compositor.ssao.choices import material_defaults

#: Texture roles and the pixel format each has in the sample.
FORMATS = {
    "normal": "PF_FLOAT16_GR",
    "depth": "PF_FLOAT32_R",
    "occlusion": "PF_FLOAT32_R",
    "blur": "PF_FLOAT32_R",
    "kernel": "PF_BYTE_RGBA",
    "rotation": "PF_BYTE_RGBA",
    "scene": "PF_BYTE_RGBA",
}

#: Footprint patterns the fetch-floor shader knows (FetchFloorFP.glsl);
#: ``quads``: the 3x3 quads of 2x2 texels that tile a 5x5 window (its last
#: row and column half used), one gather each.
PATTERNS = ("point", "disk", "rays", "diamond", "line_x", "line_y", "box", "tile", "quads")

#: CreaseShadingFP.glsl's ``#define CREASE_RINGS`` when no material sets it: a
#: compile-time define of the shader, not a material parameter.
CREASE_RINGS = 2

#: The materials whose parameters a technique's passes bind (later ones win:
#: UnsharpMask's two passes share ``cKernelWidthBias``).
_MATERIALS = {"UnsharpMask": ("SSAO/UnsharpMask/GaussianBlurX", "SSAO/UnsharpMask")}


def declared_defaults(catalog: Catalog, materials: tuple[str, ...]) -> dict[str, float]:
    """The parameter values ``materials`` bind in ``catalog``: the defaults
    live only in the materials (materials/SSAO/*.material)."""
    out: dict[str, float] = {}
    for m in materials:
        out.update(material_defaults(catalog, m))
    return out


def _value(params: Mapping[str, float], name: str) -> float:
    if name not in params:
        raise UsageError(f"no value for '{name}': the fetch declaration reads it from its "
                         f"material, which sets none (add a param_named {name} line)")
    return float(params[name])


@dataclass(frozen=True)
class Fetch:
    """``count`` reads per pixel from the texture of ``role`` over a footprint:
    fetches, or with ``gather`` set gathers of that channel (0..3)."""

    role: str
    count: int
    pattern: str = "point"
    spread_px: float = 0.0          # footprint radius (or half length) in pixels
    interleaved: bool = False       # the pattern turns per pixel of the 4x4 tile
    gather: int | None = None       # textureGather's component; None: a fetch

    def __post_init__(self) -> None:
        if self.role not in FORMATS:
            raise ValueError(f"unknown texture role '{self.role}'")
        if self.pattern not in PATTERNS:
            raise ValueError(f"unknown footprint pattern '{self.pattern}'")
        if self.gather is not None and (self.gather not in (0, 1, 2, 3)
                                        or self.pattern != "quads"):
            raise ValueError("a gather reads channel 0..3 of the quads pattern")
        if self.pattern == "quads" and self.gather is None:
            raise ValueError("the quads pattern is read by gathers")

    @property
    def texels(self) -> int:
        """Texels the reads touch: four per gather."""
        return self.count * (4 if self.gather is not None else 1)

    @property
    def format(self) -> str:
        return FORMATS[self.role]


@dataclass(frozen=True)
class View:
    """What a footprint in pixels depends on: the viewport height, the
    vertical field of view and a typical view depth of the scene's pixels."""

    height: int
    fovy_degrees: float
    depth: float

    def pixels(self, world_length: float, depth: float | None = None) -> float:
        """Projected size in pixels of ``world_length`` at ``depth``."""
        z = max(depth if depth is not None else self.depth, 1e-30)
        footprint = 2.0 * math.tan(math.radians(self.fovy_degrees) / 2.0) / self.height
        return world_length / (z * footprint)


@dataclass
class PassFetches:
    """The fetches of one pass (by its compositor and material) and the
    format of the target it writes (None: the chain's output, whatever its
    format). ``masked``: the pass runs on geometry only (its target's
    background mask, SSAO/BackgroundMask, fails the depth test on
    background), so its fetches are made on geometry pixels only."""

    material: str
    fetches: list[Fetch] = field(default_factory=list)
    target_format: str | None = "PF_FLOAT32_R"
    compositor: str = ""
    masked: bool = False

    @property
    def key(self) -> tuple[str, str]:
        return self.compositor, self.material

    @property
    def total(self) -> int:
        """Reads per pixel (a gather is one)."""
        return sum(f.count for f in self.fetches)

    @property
    def texels(self) -> int:
        return sum(f.texels for f in self.fetches)

    def count(self, role: str) -> int:
        return sum(f.count for f in self.fetches if f.role == role)


def _count(params: Mapping[str, float], name: str, default: int, hi: int) -> int:
    """A count uniform as the shaders read it: 0 (or NaN) falls back to the
    shader's own ``default``, as the GLSL guard does."""
    v = _value(params, name)
    if not math.isfinite(v) or v <= 0.5:
        return default
    return max(1, min(hi, int(v + 0.5)))


def _radius_px(params: Mapping[str, float], view: View) -> float:
    if _value(params, "cSampleInScreenspace") > 0.5:
        r = _value(params, "cSampleLengthScreenSpace") * view.height
    else:
        r = view.pixels(_value(params, "cSampleLengthWorldSpace"))
    diagonal = view.height * 2.0
    return max(0.0, min(r, diagonal)) if math.isfinite(r) else 0.0


def _mask(compositor: str) -> PassFetches:
    return PassFetches(MASK_MATERIAL, [Fetch("depth", 1)], compositor=compositor)


MASK_MATERIAL = "SSAO/BackgroundMask"


def technique_fetches(technique: str, catalog: Catalog,
                      params: Mapping[str, float] | None = None,
                      view: View | None = None) -> list[PassFetches]:
    """The passes of ``SSAO/<technique>`` with their fetches, for the
    parameter values ``params`` (``catalog``'s material values for the rest)."""
    if technique not in TECHNIQUES:
        raise UsageError(f"no fetch declaration for technique '{technique}'; known: "
                         + ", ".join(TECHNIQUES))
    defaults = declared_defaults(catalog, _MATERIALS.get(technique, (f"SSAO/{technique}",)))
    passes = _technique_passes(technique, {**defaults, **(params or {})}, view)
    comp = f"SSAO/{technique}"
    for pf in passes:
        pf.compositor = comp
    if technique != "UnsharpMask":
        passes[0].masked = True
        passes.insert(0, _mask(comp))
    return passes


def _technique_passes(technique: str, p: Mapping[str, float],
                      view: View | None) -> list[PassFetches]:
    view = view or View(600, 45.0, 20.0)
    # CreaseShading and UnsharpMask have no sample radius (their materials set none)
    r = 0.0 if technique in ("CreaseShading", "UnsharpMask") else _radius_px(p, view)
    normal = Fetch("normal", 1)
    if technique == "HemisphereMC":
        n = _count(p, "cSampleCount", 32, 256)
        m = _value(p, "cMarchSteps")
        march = int(round(m)) if math.isfinite(m) else 0
        march = max(0, min(16, march))
        f = [normal, Fetch("depth", 1), Fetch("depth", n * max(march, 1), "disk", r, True)]
        if n != 32 or march:
            f.append(Fetch("kernel", n, "point"))
        return [PassFetches("SSAO/HemisphereMC", f)]
    if technique == "Crytek":
        n = _count(p, "cSampleCount", 32, 256)
        return [PassFetches("SSAO/Crytek", [normal, Fetch("depth", 1), Fetch("rotation", 1),
                                            Fetch("depth", n, "disk", r, True)])]
    if technique == "HorizonBased":
        d = _count(p, "cNumDirections", 4, 32)
        s = _count(p, "cNumSteps", 7, 64)
        return [PassFetches("SSAO/HorizonBased", [normal, Fetch("depth", 1),
                                                  Fetch("rotation", 1),
                                                  Fetch("depth", d * s, "rays", r, True)])]
    if technique in ("GTAO", "VisibilityBitmask", "VisibilityBitmaskBackFaces"):
        slices = _count(p, "cSliceCount", 2, 16)
        steps = _count(p, "cStepsPerSide", 8, 32)
        n = 2 * slices * steps
        # each step reads its pixel's depth and normal (the plane it lies on),
        # with back faces also the back-face depth
        f = [normal, Fetch("depth", 1), Fetch("depth", n, "rays", r, True),
             Fetch("normal", n, "rays", r, True)]
        if technique == "VisibilityBitmaskBackFaces":
            return [PassFetches("SSAO/VisibilityBitmaskBackFaces",
                                f + [Fetch("depth", n, "rays", r, True)])]
        return [PassFetches(f"SSAO/{technique}", f)]
    if technique == "Volumetric":
        n = _count(p, "cSampleCount", 32, 256)
        f = [normal, Fetch("depth", 1), Fetch("depth", n, "disk", 0.5 * r, True)]
        if n != 32:
            f.append(Fetch("kernel", n, "point"))
        return [PassFetches("SSAO/Volumetric", f)]
    if technique == "CreaseShading":
        rings = max(1, min(7, int(p.get("CREASE_RINGS", CREASE_RINGS))))
        spacing = max(0.0, min(64.0, _value(p, "cKernelSize")))
        n = 4 * rings * (rings + 1)
        return [PassFetches("SSAO/CreaseShading", [normal, Fetch("depth", 1),
                                                   Fetch("depth", n, "diamond",
                                                         2.0 * rings * spacing)])]
    if technique == "UnsharpMask":
        spacing = max(0.0, min(16.0, _value(p, "cKernelWidthBias")))
        return [PassFetches("SSAO/UnsharpMask/GaussianBlurX",
                            [Fetch("depth", 19, "line_x", 9.0 * spacing)]),
                # the vertical blur and the darkening in one pass
                PassFetches("SSAO/UnsharpMask", [Fetch("blur", 19, "line_y", 9.0 * spacing),
                                                 Fetch("depth", 1)])]
    raise UsageError(f"no fetch declaration for technique '{technique}'; known: "
                     + ", ".join(TECHNIQUES))


def filter_fetches(filter: str, catalog: Catalog,
                   params: Mapping[str, float] | None = None) -> list[PassFetches]:
    """The passes of ``SSAO/Post/<filter>`` with their fetches (parameters
    ``params``, ``catalog``'s material values for the rest)."""
    comp = f"SSAO/Post/{filter}"
    if filter == "NoFilter":
        return [PassFetches("SSAO/Post/NoFilter", [Fetch("occlusion", 1)], None, comp)]
    if filter == "BoxFilter":
        return [PassFetches("SSAO/Post/BoxFilter", [Fetch("occlusion", 25, "box", 2.0)], None,
                            comp)]
    if filter == "SmartBoxFilter":
        return [PassFetches("SSAO/Post/SmartBoxFilter",
                            [Fetch("normal", 1), Fetch("depth", 1), Fetch("occlusion", 1),
                             Fetch("depth", 25, "box", 2.0), Fetch("occlusion", 25, "box", 2.0)],
                            None, comp)]
    if filter == "EdgeAwareFilter":
        return [PassFetches("SSAO/Post/EdgeAwareFilter", edge_filter_reads(), None, comp)]
    if filter in ("CrossBilateralFilter", "CrossBilateralFilter7"):
        out = [_mask(comp)]
        wide = filter == "CrossBilateralFilter"
        material, radius = ("SSAO/HorizonBased/CrossBilateralFilter", 6) if wide else \
            ("SSAO/Post/CrossBilateralFilter7", 3)
        for axis, pattern in (("X", "line_x"), ("Y", "line_y")):
            out.append(PassFetches(f"{material}/{axis}",
                                   [Fetch("normal", 1), Fetch("depth", 1), Fetch("occlusion", 1),
                                    Fetch("depth", 2 * radius + 1, pattern, float(radius)),
                                    Fetch("occlusion", 2 * radius + 1, pattern, float(radius))],
                                   "PF_FLOAT32_R" if axis == "X" else None, comp,
                                   masked=axis == "X"))
        return out
    raise UsageError(f"no fetch declaration for filter '{filter}'; known: " + ", ".join(FILTERS))


def edge_filter_reads(any_size: bool = False) -> list[Fetch]:
    """EdgeAwareFilterFP.glsl's reads: the 5x5 window as 9 quads of 2x2
    texels, each one gather of depth, of the stored normal's two channels and
    of the occlusion, the centre's values from its quad (the normal is read
    whatever cNormalTolerance: the centre's is the tangent plane's, and a
    uniform's value removes no read). ``any_size``: its /AnySize form
    (SSAO_EDGE_FILTER_FETCH), which fetches the G-buffer's 25 texels of the
    window instead (the quads' unused texels are dead code) and still
    gathers the occlusion, of its own target's size."""
    occlusion = Fetch("occlusion", 9, "quads", 2.0, gather=0)
    if any_size:
        return [Fetch("depth", 25, "box", 2.0), Fetch("normal", 25, "box", 2.0), occlusion]
    return [Fetch("depth", 9, "quads", 2.0, gather=0), Fetch("normal", 9, "quads", 2.0, gather=0),
            Fetch("normal", 9, "quads", 2.0, gather=1), occlusion]


MODULATE = PassFetches("SSAO/Post/Modulate", [Fetch("scene", 2)], None, "SSAO/Post/Modulate")

#: What this module declares (the sample's own techniques and filters).
TECHNIQUES = ("HemisphereMC", "Crytek", "HorizonBased", "Volumetric", "CreaseShading",
              "UnsharpMask", "GTAO", "VisibilityBitmask", "VisibilityBitmaskBackFaces")
FILTERS = ("NoFilter", "BoxFilter", "SmartBoxFilter", "CrossBilateralFilter", "EdgeAwareFilter",
           "CrossBilateralFilter7")


def chain_fetches(technique: str, filter: str, catalog: Catalog,
                  params: Mapping[str, float] | None = None,
                  view: View | None = None) -> dict[tuple[str, str], PassFetches]:
    """Every quad pass of the chain ``SSAO/GBuffer -> technique -> filter``,
    by (compositor, material)."""
    passes = (technique_fetches(technique, catalog, params, view)
              + filter_fetches(filter, catalog, params))
    return {pf.key: pf for pf in passes}
