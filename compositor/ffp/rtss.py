"""``rtshader_system`` blocks: which sub-render states a pass asks for.

OGRE 1.12's RTSS reads ``lighting_stage`` (and a few other properties) per
scheme. Supported here: ``lighting_stage gbuffer LAYOUT [LAYOUT]`` (the
GBuffer sub-render state: one or two render targets, each one of OGRE's
target layouts) and ``lighting_stage ffp|per_pixel`` (the fixed-function
lighting, which is per pixel here, as OGRE 1.12's RTSS does it), plus
``light_count`` (ignored: the scene has one light). Anything else is
:class:`~compositor.ffp.programs.Unsupported` at its line.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from compositor.defs.model import PassDef, RtssDef
from compositor.errors import SourceLoc

#: OGRE 1.12's GBuffer target layouts -> the codes FFP_fp.glsl knows.
GBUFFER_LAYOUTS = {"depth": 1, "normal": 2, "viewpos": 3, "normal_viewdepth": 4,
                   "diffuse_specular": 5}
#: Layouts that need the view-space position and normal.
VIEW_SPACE_LAYOUTS = {"normal", "viewpos", "normal_viewdepth"}
_LIGHTING_STAGES = ("ffp", "per_pixel", "gbuffer")
#: RTSS properties with no effect on what is drawn here.
_NO_EFFECT = {"light_count"}


@dataclass
class RtssState:
    """What a pass's RTSS block of the active scheme asks for."""

    gbuffer: list[str] = field(default_factory=list)     # layouts, one per target
    loc: SourceLoc | None = None


class RtssError(Exception):
    def __init__(self, message: str, loc: SourceLoc | None) -> None:
        super().__init__(message)
        self.message = message
        self.loc = loc


def block_for(p: PassDef, scheme: str) -> RtssDef | None:
    """The block OGRE's RTSS uses when ``p`` is drawn in ``scheme``: the one
    named after it, or the unnamed one (OGRE's default shader-generator
    scheme) for the default scheme."""
    for b in p.rtshader:
        if b.scheme == scheme:
            return b
    if scheme in ("", "Default"):
        return next((b for b in p.rtshader if b.scheme in ("", "Default")), None)
    return None


def read(block: RtssDef | None) -> RtssState:
    state = RtssState(loc=block.loc if block else None)
    if block is None:
        return state
    for prop in block.properties:
        if prop.name in _NO_EFFECT:
            continue
        if prop.name != "lighting_stage":
            raise RtssError(f"rtshader_system '{prop.name}' is not supported (supported: "
                            f"lighting_stage ffp|per_pixel|gbuffer, light_count)", prop.loc)
        stage = prop.values[0] if prop.values else ""
        if stage not in _LIGHTING_STAGES:
            raise RtssError(f"rtshader_system lighting_stage '{stage}' is not supported "
                            f"(supported: {', '.join(_LIGHTING_STAGES)})", prop.loc)
        if stage != "gbuffer":
            if len(prop.values) > 1:
                raise RtssError(f"lighting_stage {stage} takes no further arguments", prop.loc)
            continue
        layouts = list(prop.values[1:])
        if not 1 <= len(layouts) <= 2:
            raise RtssError(f"lighting_stage gbuffer expects one or two target layouts "
                            f"({'|'.join(GBUFFER_LAYOUTS)}), got {len(layouts)}", prop.loc)
        for lay in layouts:
            if lay not in GBUFFER_LAYOUTS:
                # OGRE's translator reads any other word as diffuse_specular;
                # a typo would silently give colours, so it is an error here.
                raise RtssError(f"unknown GBuffer layout '{lay}' "
                                f"(OGRE 1.12's layouts: {', '.join(GBUFFER_LAYOUTS)})",
                                prop.loc)
        state.gbuffer = layouts
        state.loc = prop.loc
    return state
