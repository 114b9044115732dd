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

Sliders: :data:`PARAMS` lists the OGRE sample's parameters, the techniques
sharing each and the OGRE sample's name for it. Their ranges, units and
defaults live only in the materials (``//!`` declarations beside each
``param_named``, the OGRE sample's ranges from
``../shared/notes/ssao-sample-reference.md``); :func:`sample_specs` reads
them from the compiled scripts.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Iterator, Sequence

from compositor.defs.model import ChainEntryDef, ParamDef
from compositor.defs.slider import ParamSpec, guessed_spec, spec_for  # noqa: F401 (re-export)
from compositor.errors import UsageError
from compositor.frontend.catalog import Catalog
from compositor.frontend.chain import ChainSpec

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
#: Issue 14's cross-bilateral filters besides the sample's: its compute forms
#: (the same picture) and a 7-tap kernel (docs/ssao.md); in the chain template,
#: so that evaluate and bench compare them, but not swept again where FILTERS is.
FILTER_VARIANTS = ("CrossBilateralFilter7", "CrossBilateralFilterCS",
                   "CrossBilateralFilterBlockCS")
#: Filters that compute another filter's picture, bit for bit (tested,
#: tests/ssao/test_ssao_filter_compute.py): the default sets of evaluate,
#: sheet and stability leave them out, as their error and their numbers are
#: their twin's; bench and the viewer offer them, where their speed is the
#: point. Named with --filters, any command runs them.
SAME_PICTURE = {"CrossBilateralFilterCS": "CrossBilateralFilter",
                "CrossBilateralFilterBlockCS": "CrossBilateralFilter"}
DEBUG_VIEWS = ("ShowDepth", "ShowNormals", "ShowViewPos")

DEFAULT_TECHNIQUE = "HemisphereMC"
DEFAULT_FILTER = "NoFilter"

#: The techniques that march slices around the view vector.
_SLICES = ("GTAO", "VisibilityBitmask", "VisibilityBitmaskBackFaces")

#: The techniques that take a screen- or world-space sample length.
_SAMPLING = ("Crytek", "HemisphereMC", "HorizonBased", "Volumetric", "GTAO",
             "VisibilityBitmask", "VisibilityBitmaskBackFaces")


@dataclass(frozen=True)
class SampleParam:
    """A uniform the sample's sliders stand for. Its range, units, label and
    default are the materials' (``//!`` declarations, :mod:`compositor.defs.slider`);
    this says only which techniques share it and what the OGRE sample calls it."""

    uniform: str
    used_by: tuple[str, ...] = ()
    #: The OGRE sample's name for the slider (the reference notes' wording).
    reference: str = ""
    #: False for our shaders' extra uniforms, which the OGRE sample lacks.
    ogre: bool = True


PARAMS: tuple[SampleParam, ...] = (
    SampleParam("cSampleInScreenspace", _SAMPLING, "sample in screen space (checkbox)"),
    SampleParam("cSampleLengthScreenSpace", _SAMPLING, "screen-space sample length (% of screen)"),
    SampleParam("cSampleLengthWorldSpace", _SAMPLING, "world-space sample length (units)"),
    SampleParam("cSampleLengthExponent", ("HemisphereMC",), "sample length exponent"),
    SampleParam("cOffsetScale", ("Crytek",), "offset scale (% of sample length)"),
    SampleParam("cEdgeHighlight", ("Crytek",), "edge highlight"),
    SampleParam("cDefaultAccessibility", ("Crytek",), "default accessibility"),
    SampleParam("cAngleBias", ("HorizonBased",), "angle bias (radians)"),
    SampleParam("cMinimumCrease", ("CreaseShading",), "minimum crease"),
    SampleParam("cRange", ("CreaseShading",), "crease range"),
    SampleParam("cBias", ("CreaseShading",), "bias"),
    SampleParam("cAverager", ("CreaseShading",), "averager"),
    SampleParam("cKernelSize", ("CreaseShading",), "kernel size"),
    SampleParam("cKernelWidthBias", ("UnsharpMask",), "kernel width bias"),
    SampleParam("cLambda", ("UnsharpMask",), "lambda"),
    SampleParam("cPhotometricExponent", ("CrossBilateralFilter", "SmartBoxFilter"),
                "photometric exponent"),
)

#: Uniforms of our shaders that the OGRE sample has no slider for (their
#: ranges, declared in the materials, are what the shaders accept).
EXTRA_PARAMS: tuple[SampleParam, ...] = (
    SampleParam("cSampleCount", ("Crytek", "HemisphereMC", "Volumetric"), ogre=False),
    SampleParam("cMarchSteps", ("HemisphereMC",), ogre=False),
    SampleParam("cIterativeScaling", ("Crytek",), ogre=False),
    SampleParam("cNumDirections", ("HorizonBased",), ogre=False),
    SampleParam("cNumSteps", ("HorizonBased",), ogre=False),
    SampleParam("cSliceCount", _SLICES, ogre=False),
    SampleParam("cStepsPerSide", _SLICES, ogre=False),
    SampleParam("cFalloffRange", ("GTAO",), ogre=False),
    SampleParam("cSampleDistribution", _SLICES, ogre=False),
    SampleParam("cThickness", ("VisibilityBitmask", "VisibilityBitmaskBackFaces"), ogre=False),
    SampleParam("cThinOccluder", ("GTAO",), ogre=False),
    SampleParam("cEdgeTolerance", ("EdgeAwareFilter",), ogre=False),
    SampleParam("cNormalTolerance", ("EdgeAwareFilter",), ogre=False),
    SampleParam("cGradientCorrection", ("EdgeAwareFilter",), ogre=False),
    SampleParam("cRadiusTolerance", ("EdgeAwareFilter",), ogre=False),
    SampleParam("cRatioOfSums", ("EdgeAwareFilter",), ogre=False),
    SampleParam("cSequence", _SLICES, ogre=False),
    SampleParam("cSpatialSigma", ("CrossBilateralFilter",), ogre=False),
    SampleParam("cDepthScale", ("ShowDepth",), ogre=False),
    SampleParam("cPositionScale", ("ShowViewPos",), ogre=False),
)

SAMPLE_PARAMS: dict[str, SampleParam] = {p.uniform: p for p in PARAMS + EXTRA_PARAMS}


def _named_params(catalog: Catalog) -> Iterator[ParamDef]:
    """Every ``param_named`` line of the sample's materials and programs, in
    the order OGRE applies them (program defaults, then the material's)."""
    for name in sorted(catalog.materials):
        if not name.startswith(PREFIX):
            continue
        for tech in catalog.materials[name].techniques:
            for p in tech.passes:
                for ref in p.programs.values():
                    prog = catalog.programs.get(ref.name)
                    for param in (prog.default_params if prog else []) + list(ref.params):
                        if param.kind == "named":
                            yield param


def sample_specs(catalog: Catalog) -> dict[str, ParamSpec]:
    """uniform -> the slider of each of :data:`PARAMS` and :data:`EXTRA_PARAMS`,
    as the scripts declare it: range, scale and label from its ``//!``
    declaration, default from the value set beside it."""
    out: dict[str, ParamSpec] = {}
    for param in _named_params(catalog):
        meta = SAMPLE_PARAMS.get(param.name)
        if meta is None or param.slider is None or param.name in out:
            continue
        value = param.values[0] if len(param.values) == 1 else tuple(param.values)
        spec = spec_for(param.name, value, param.slider)
        out[param.name] = replace(spec, used_by=meta.used_by, reference=meta.reference,
                                  ogre=meta.ogre)
    return out


def sample_default(catalog: Catalog, uniform: str) -> float:
    """The scripts' value of one of the sample's uniforms (uniform units)."""
    spec = sample_specs(catalog).get(uniform)
    if spec is None:
        raise UsageError(f"no SSAO material declares the slider of '{uniform}' (a '//!' "
                         f"comment on its param_named line)")
    return spec.default_uniform


def material_defaults(catalog: Catalog, material: str) -> dict[str, float]:
    """The scalar ``param_named`` floats a material binds, as the executor
    applies them (each fragment and vertex program's defaults, then the
    material's own values): the one place the sample's defaults live. A
    material the catalog lacks has none."""
    mat = catalog.materials.get(material)
    out: dict[str, float] = {}
    if mat is None:
        return out
    for tech in mat.techniques[:1]:
        for p in tech.passes:
            for ref in p.programs.values():
                prog = catalog.programs.get(ref.name)
                for param in (prog.default_params if prog else []) + list(ref.params):
                    if (param.kind == "named" and param.type == "float"
                            and len(param.values) == 1):
                        out[param.name] = float(param.values[0])
    return out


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
                # a filter renders the output; a pass between a technique and
                # a filter (SSAO/Post/Temporal writes the occlusion back) is none
                if name != MODULATE and "/" not in tail \
                        and _renders_output(catalog.compositors[name]):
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
        return cls(_ordered(techniques, TECHNIQUES), _ordered(filters, FILTERS + FILTER_VARIANTS),
                   _ordered(views, DEBUG_VIEWS), GBUFFER in catalog.compositors,
                   MODULATE in catalog.compositors,
                   # a variant names its technique last; other helpers
                   # (SSAO/Limit/DepthMarch) are no technique's variant
                   sorted(v for v in variants if v.rpartition("/")[2] in techniques))

    @property
    def picture_filters(self) -> list[str]:
        """The filters whose pictures differ: :attr:`filters` without a form
        of a filter that is also there (:data:`SAME_PICTURE`)."""
        return [f for f in self.filters if SAME_PICTURE.get(f) not in self.filters]

    @property
    def usable(self) -> bool:
        """Whether the scripts hold the sample (a G-buffer, a technique, a filter)."""
        return self.has_gbuffer and bool(self.techniques) and bool(self.filters)


def _renders_output(comp: object) -> bool:
    """Whether a compositor definition may draw to the output: false only for
    one whose first technique has no output target with passes."""
    techniques = getattr(comp, "techniques", None) or []
    return not techniques or any(t.is_output and t.passes for t in techniques[0].targets)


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
