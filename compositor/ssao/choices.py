"""The SSAO sample as the browser sees it: techniques, filters, debug views,
the chain they make, and the sliders of the OGRE sample.

Techniques, filters and debug views are found in the compiled scripts by
name, so a script author's own ``SSAO/MyTechnique`` compositor appears in the
browser next to the sample's: a technique is any ``SSAO/<Name>`` compositor
that is not the G-buffer, a debug view or a post filter; a filter is any
``SSAO/Post/<Name>`` but ``Modulate``; a debug view is ``SSAO/Show<Name>``.
The sample's own names come first, in the OGRE sample's order.

A chain is ``SSAO/GBuffer -> technique -> filter [-> SSAO/Post/Modulate]``
(or ``SSAO/GBuffer -> debug view``). When the scripts declare the chain
(``chain SSAO/<T>/<F>`` in ``SSAO.chain``) that declaration is used, so an
edit of the ``.chain`` file is what the browser shows; otherwise the chain is
composed from the names.

Sliders: :data:`PARAMS` lists the OGRE sample's parameters with its ranges and
defaults (``../shared/notes/ssao-sample-reference.md``) in the units its
sliders show; ``scale`` turns a slider value into the uniform's value (the
sample shows lengths in % of the screen, the shaders take fractions).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Literal, Sequence

from compositor.defs.model import ChainEntryDef
from compositor.graph.catalog import Catalog
from compositor.graph.chain import ChainSpec

GBUFFER = "SSAO/GBuffer"
MODULATE = "SSAO/Post/Modulate"
PREFIX = "SSAO/"
POST_PREFIX = "SSAO/Post/"
DEBUG_PREFIX = "SSAO/Show"

#: The OGRE sample's techniques, filters and G-buffer views, in its order;
#: then the techniques this project adds (issue 13: GTAO, the visibility bitmask).
TECHNIQUES = ("HemisphereMC", "Crytek", "HorizonBased", "Volumetric", "CreaseShading",
              "UnsharpMask", "GTAO", "VisibilityBitmask", "VisibilityBitmaskBackFaces")
FILTERS = ("NoFilter", "BoxFilter", "SmartBoxFilter", "CrossBilateralFilter", "EdgeAwareFilter")
DEBUG_VIEWS = ("ShowDepth", "ShowNormals", "ShowViewPos")

DEFAULT_TECHNIQUE = "HemisphereMC"
DEFAULT_FILTER = "NoFilter"

#: The techniques that march slices around the view vector.
_SLICES = ("GTAO", "VisibilityBitmask", "VisibilityBitmaskBackFaces")

#: The techniques that take a screen- or world-space sample length.
_SAMPLING = ("Crytek", "HemisphereMC", "HorizonBased", "Volumetric", "GTAO",
             "VisibilityBitmask", "VisibilityBitmaskBackFaces")


@dataclass(frozen=True)
class ParamSpec:
    """One slider (or checkbox) of the sample browser."""

    uniform: str
    label: str
    lo: float
    hi: float
    default: float                      # in slider units
    scale: float = 1.0                  # uniform value = slider value * scale
    #: "int": a float uniform that holds a count (an integer slider).
    kind: Literal["float", "bool", "int"] = "float"
    used_by: tuple[str, ...] = ()
    description: str = ""
    #: False for our shaders' extra uniforms, which the OGRE sample lacks.
    ogre: bool = True
    #: The OGRE sample's name for the slider (the reference notes' wording).
    reference: str = ""

    def to_uniform(self, slider: float) -> float:
        if self.kind == "bool":
            return 1.0 if slider else 0.0
        if self.kind == "int":
            return float(int(round(float(slider))))
        return float(slider) * self.scale

    def from_uniform(self, value: Any) -> float:
        v = float(value[0] if isinstance(value, (tuple, list)) else value)
        if self.kind == "bool":
            return 1.0 if v != 0.0 else 0.0
        return v / self.scale

    @property
    def default_uniform(self) -> float:
        return self.to_uniform(self.default)


PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("cSampleInScreenspace", "sample in screen space", 0, 1, 0, kind="bool",
              used_by=_SAMPLING, reference="sample in screen space (checkbox)",
              description="sample lengths are a fraction of the screen, not world units"),
    ParamSpec("cSampleLengthScreenSpace", "screen-space length (%)", 0, 100, 6, scale=0.01,
              used_by=_SAMPLING, reference="screen-space sample length (% of screen)"),
    ParamSpec("cSampleLengthWorldSpace", "world-space length", 0, 10, 2, used_by=_SAMPLING,
              reference="world-space sample length (units)"),
    ParamSpec("cSampleLengthExponent", "length exponent", 0, 5, 1, used_by=("HemisphereMC",),
              reference="sample length exponent",
              description="sample distances d_i = ((i+1)/n)^exponent r"),
    ParamSpec("cOffsetScale", "offset scale (%)", 0, 100, 1, scale=0.01, used_by=("Crytek",),
              reference="offset scale (% of sample length)"),
    ParamSpec("cEdgeHighlight", "edge highlight", 0, 1, 0, used_by=("Crytek",),
              reference="edge highlight"),
    ParamSpec("cDefaultAccessibility", "default accessibility", 0, 1, 0.5, used_by=("Crytek",),
              reference="default accessibility",
              description="accessibility of samples behind distant occluders"),
    ParamSpec("cAngleBias", "angle bias (rad)", 0, math.pi / 2, 0.2, used_by=("HorizonBased",),
              reference="angle bias (radians)"),
    ParamSpec("cMinimumCrease", "minimum crease", 0, 1, 0.2, used_by=("CreaseShading",),
              reference="minimum crease"),
    ParamSpec("cRange", "crease range", 0, 10, 1, used_by=("CreaseShading",),
              reference="crease range"),
    ParamSpec("cBias", "bias", 0, 2, 1, used_by=("CreaseShading",), reference="bias"),
    ParamSpec("cAverager", "averager", 0, 100, 24, used_by=("CreaseShading",),
              reference="averager"),
    ParamSpec("cKernelSize", "kernel size", 0, 10, 3, used_by=("CreaseShading",),
              reference="kernel size"),
    ParamSpec("cKernelWidthBias", "kernel width bias", 0, 10, 1, used_by=("UnsharpMask",),
              reference="kernel width bias"),
    ParamSpec("cLambda", "lambda", 0, 10, 5, used_by=("UnsharpMask",), reference="lambda"),
    ParamSpec("cPhotometricExponent", "photometric exponent", 0, 50, 10,
              used_by=("CrossBilateralFilter", "SmartBoxFilter"),
              reference="photometric exponent",
              description="photometric weight 1 / (1 + |dz|)^exponent"),
)

#: Uniforms of our shaders that the OGRE sample has no slider for; the ranges
#: are what the shaders accept (their MAX_* loop bounds).
EXTRA_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("cSampleCount", "sample count", 1, 256, 32, kind="int",
              used_by=("Crytek", "HemisphereMC", "Volumetric"), ogre=False),
    ParamSpec("cMarchSteps", "march steps (0 = one point)", 0, 16, 0, kind="int",
              used_by=("HemisphereMC",), ogre=False,
              description="each direction marched at M points to r: blocked if any is"),
    ParamSpec("cIterativeScaling", "iterative scaling", 0, 1, 0, kind="bool",
              used_by=("Crytek",), ogre=False,
              description="Kajalin's iterative sample lengths instead of the closed form"),
    ParamSpec("cNumDirections", "directions", 1, 32, 4, kind="int", used_by=("HorizonBased",),
              ogre=False),
    ParamSpec("cNumSteps", "steps per direction", 1, 64, 7, kind="int",
              used_by=("HorizonBased",), ogre=False),
    ParamSpec("cSliceCount", "slices", 1, 16, 2, kind="int", used_by=_SLICES, ogre=False,
              description="slices around the view vector (each 2 horizon searches)"),
    ParamSpec("cStepsPerSide", "steps per side", 1, 32, 8, kind="int", used_by=_SLICES,
              ogre=False),
    ParamSpec("cFalloffRange", "falloff range (of r)", 0, 1, 0.02, used_by=("GTAO",),
              ogre=False, description="samples fade from (1 - f) r to r; 0 = binary"),
    ParamSpec("cSampleDistribution", "step spacing (0 linear, 1 quadratic)", 0, 1, 0.5,
              used_by=_SLICES, ogre=False),
    ParamSpec("cThickness", "thickness (of r, 0 = infinite)", 0, 4, 1.5,
              used_by=("VisibilityBitmask", "VisibilityBitmaskBackFaces"), ogre=False,
              description="what a sample hides: from its point to t behind it"),
    ParamSpec("cThinOccluder", "thin occluder compensation", 0, 2, 0, used_by=("GTAO",),
              ogre=False, description="samples far in depth from p fade sooner (XeGTAO)"),
    ParamSpec("cEdgeTolerance", "edge tolerance (of depth)", 0, 0.2, 0.02,
              used_by=("EdgeAwareFilter",), ogre=False,
              description="taps farther than 1.25 x this x depth from the tangent plane get 0"),
    ParamSpec("cSpatialSigma", "spatial sigma (px)", 0.25, 16, 3,
              used_by=("CrossBilateralFilter",), ogre=False),
    ParamSpec("cDepthScale", "depth scale", 0, 100, 10, used_by=("ShowDepth",), ogre=False),
    ParamSpec("cPositionScale", "position scale", 0, 1, 0.05, used_by=("ShowViewPos",),
              ogre=False),
)

SPECS: dict[str, ParamSpec] = {p.uniform: p for p in PARAMS + EXTRA_PARAMS}


def generic_spec(uniform: str, value: Any) -> ParamSpec:
    """A slider for a uniform the sample does not know (a user's script):
    its range is guessed from the script's value, which is its default."""
    v = float(value[0] if isinstance(value, (tuple, list)) and value else value or 0.0)
    if v > 0:
        lo, hi = 0.0, max(1.0, 4.0 * v)
    elif v < 0:
        lo, hi = 4.0 * v, -4.0 * v
    else:
        lo, hi = 0.0, 1.0
    return ParamSpec(uniform, uniform, lo, hi, v)


def spec_for(uniform: str, script_value: Any) -> ParamSpec:
    """The sample's slider for ``uniform``, its range widened to hold the
    script's value if the script goes beyond the OGRE sample's range."""
    spec = SPECS.get(uniform)
    if spec is None:
        return generic_spec(uniform, script_value)
    if script_value is None:
        return spec
    v = spec.from_uniform(script_value)
    if spec.kind == "bool" or spec.lo <= v <= spec.hi:
        return spec
    return replace(spec, lo=min(spec.lo, v), hi=max(spec.hi, v))


# --------------------------------------------------------------------------
# techniques, filters, views found in the scripts
# --------------------------------------------------------------------------

def _ordered(found: Sequence[str], preferred: Sequence[str]) -> list[str]:
    first = [n for n in preferred if n in found]
    return first + sorted(n for n in found if n not in preferred)


@dataclass
class SampleChoices:
    """What the browser can switch between, found in a catalog."""

    techniques: list[str] = field(default_factory=list)
    filters: list[str] = field(default_factory=list)
    debug_views: list[str] = field(default_factory=list)
    has_gbuffer: bool = False
    has_modulate: bool = False
    #: Techniques' variants (``SSAO/<Group>/<Technique>`` compositors whose
    #: last part is a technique, e.g. ``HalfRes/Crytek``): chosen by name,
    #: never part of the default set.
    variants: list[str] = field(default_factory=list)

    @classmethod
    def from_catalog(cls, catalog: Catalog) -> "SampleChoices":
        techniques, filters, views, variants = [], [], [], []
        for name in catalog.compositors:
            if not name.startswith(PREFIX) or name == GBUFFER:
                continue
            if name.startswith(POST_PREFIX):
                tail = name[len(POST_PREFIX):]
                if name != MODULATE and "/" not in tail:
                    filters.append(tail)
            elif name.startswith(DEBUG_PREFIX):
                tail = name[len(PREFIX):]
                if "/" not in tail:
                    views.append(tail)
            else:
                tail = name[len(PREFIX):]
                if "/" not in tail:
                    techniques.append(tail)
                elif tail.count("/") == 1 and not tail.startswith("GBuffer/"):
                    variants.append(tail)
        return cls(_ordered(techniques, TECHNIQUES), _ordered(filters, FILTERS),
                   _ordered(views, DEBUG_VIEWS), GBUFFER in catalog.compositors,
                   MODULATE in catalog.compositors,
                   # a variant names its technique last; other helpers
                   # (SSAO/Limit/DepthMarch) are no technique's variant
                   sorted(v for v in variants if v.rpartition("/")[2] in techniques))

    @property
    def usable(self) -> bool:
        """Whether the scripts hold the sample (a G-buffer, a technique, a filter)."""
        return self.has_gbuffer and bool(self.techniques) and bool(self.filters)


def chain_name(technique: str, filter: str, modulate: bool = False,
               debug_view: str | None = None) -> str:
    """How the browser names a chain: the declared chain's name form."""
    if debug_view:
        return f"{GBUFFER}/{debug_view}"
    return f"{PREFIX}{technique}/{filter}" + (" +Modulate" if modulate else "")


def sample_chain(catalog: Catalog, technique: str, filter: str, modulate: bool = False,
                 debug_view: str | None = None) -> ChainSpec:
    """The chain of a technique and filter (or a debug view), the declared one
    when the scripts have it."""
    if debug_view:
        declared = catalog.chains.get(f"{GBUFFER}/{debug_view}")
        if declared is not None:
            return ChainSpec(declared.name, list(declared.entries), declared.loc)
        return ChainSpec(chain_name(technique, filter, debug_view=debug_view),
                         [ChainEntryDef(GBUFFER), ChainEntryDef(PREFIX + debug_view)])
    declared = catalog.chains.get(f"{PREFIX}{technique}/{filter}")
    if declared is not None:
        spec = ChainSpec(declared.name, list(declared.entries), declared.loc)
        if any(e.compositor == MODULATE for e in spec.entries):
            return spec.with_enabled(MODULATE, modulate)
    else:
        spec = ChainSpec(chain_name(technique, filter),
                         [ChainEntryDef(GBUFFER), ChainEntryDef(PREFIX + technique),
                          ChainEntryDef(POST_PREFIX + filter)])
    if modulate:
        spec = ChainSpec(spec.name, spec.entries + [ChainEntryDef(MODULATE)], spec.loc)
    return spec


def split_chain(names: Sequence[str]) -> tuple[str, str, bool] | None:
    """(technique, filter, modulate) when ``names`` (the enabled compositors)
    are a sample chain, else None; how ``--chain`` is recognised."""
    names = list(names)
    if len(names) not in (3, 4) or names[0] != GBUFFER:
        return None
    t, f = names[1], names[2]
    if not t.startswith(PREFIX) or t.startswith(POST_PREFIX) or not f.startswith(POST_PREFIX):
        return None
    if len(names) == 4 and names[3] != MODULATE:
        return None
    return t[len(PREFIX):], f[len(POST_PREFIX):], len(names) == 4
