"""What the OGRE front end attaches to the graph's passes: the payload of
each pass kind (:attr:`compositor.graph.model.PassNode.payload`), read by
the executor's recorder of that kind, and the materials resolved for them.
No GL: definitions and file names.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

from compositor.defs.model import (CompositorDef, CompositorPassDef, CompositorTechniqueDef,
                                   GpuProgramDef, MaterialDef, ParamDef, PassDef,
                                   StencilPassDef, TargetDef, TechniqueDef, TextureUnitDef)
from compositor.errors import SourceLoc
from compositor.graph.model import LogicalTexture, PassNode, Surface, Version

if TYPE_CHECKING:
    from compositor.frontend.scene import SceneMaterials

#: Name of the implicit first compositor, whose output is the plain scene (OGRE's name).
SCENE_COMPOSITOR = "Ogre/Scene"


# --------------------------------------------------------------------------
# Materials resolved for a pass
# --------------------------------------------------------------------------

@dataclass
class ResolvedProgram:
    """A GLSL program chosen for one stage of a material pass."""

    stage: str
    defn: GpuProgramDef                 # the GLSL definition (after unified delegation)
    ref_name: str                       # the name the material used (may be unified)
    source: str                         # source file name (flat resource name)
    group: str                          # resource group to look the source up in
    #: default_params of the program followed by the ref's params (later wins).
    params: list[ParamDef] = field(default_factory=list)
    ref_loc: SourceLoc | None = None
    #: Made for a pass without programs (:mod:`compositor.ffp`), as OGRE's
    #: RTSS makes them: they see what OGRE's own programs see (v = 0 at the top).
    generated: bool = False
    #: The texture units a generated program reads; None: any (GLSL of a
    #: script, whose reads are not worked out).
    samples: frozenset[int] | None = None
    #: A generated program's animated-texture frames beyond the first, as
    #: (unit, file): bound in order to the texture units after the pass's own.
    frames: tuple[tuple[int, str], ...] = ()


@dataclass
class UnitBinding:
    """What texture unit ``unit`` of a material pass samples."""

    unit: int
    defn: TextureUnitDef | None
    kind: Literal["file", "surface", "generated", "none"]
    file: str = ""                      # image file name (kind "file"), texture name ("generated")
    group: str = ""
    surface: Surface | None = None      # compositor texture (kind "surface")
    version: Version | None = None      # the version read, set when the graph is wired
    loc: SourceLoc | None = None


@dataclass
class ResolvedPass:
    """One pass of a material's chosen technique, ready for the executor."""

    material: MaterialDef
    technique: TechniqueDef
    index: int
    defn: PassDef
    programs: dict[str, ResolvedProgram] = field(default_factory=dict)
    units: list[UnitBinding] = field(default_factory=list)

    @property
    def label(self) -> str:
        return f"{self.material.name}" + (f" pass {self.index}" if self.index else "")


# --------------------------------------------------------------------------
# Pass payloads, one per kind
# --------------------------------------------------------------------------

@dataclass
class ClearPass:
    """``pass clear``, or the plain scene's clear to the background."""

    defn: CompositorPassDef | None
    target_def: TargetDef | None
    buffers: frozenset[str] = frozenset()
    colour: tuple[float, float, float, float] | None = None   # None: scene background
    depth: float | None = None
    stencil: int | None = None

    def describe(self, node: PassNode) -> dict[str, Any]:
        return {}


@dataclass
class ScenePass:
    """``pass render_scene``, or the plain scene a first ``input previous`` reads."""

    defn: CompositorPassDef | None
    target_def: TargetDef | None
    #: The material scheme of the target (OGRE's ``material_scheme``); "" is Default.
    scheme: str = ""
    visibility_mask: int = 0xFFFFFFFF
    first_render_queue: int = 0
    last_render_queue: int = 95
    #: Material for objects whose material lacks ``scheme`` (or None).
    scheme_fallback: str | None = None
    #: What the scene's meshes are drawn with (the executor asks it at draw time).
    materials: "SceneMaterials | None" = None
    #: The ``pass stencil`` in force (the last one before it in its target).
    stencil: StencilPassDef | None = None

    def describe(self, node: PassNode) -> dict[str, Any]:
        return {"scheme": self.scheme or "Default", "scheme_fallback": self.scheme_fallback,
                "mrt_mask": node.mrt_mask}


@dataclass
class QuadPass:
    """``pass render_quad``: the material's passes, each a full-screen draw."""

    defn: CompositorPassDef | None
    target_def: TargetDef | None
    material: str = ""
    passes: list[ResolvedPass] = field(default_factory=list)
    quad_normals: str = ""
    identifier: int = 0
    #: The ``pass stencil`` in force (the last one before it in its target).
    stencil: StencilPassDef | None = None

    def describe(self, node: PassNode) -> dict[str, Any]:
        return {"material": self.material}


@dataclass
class ComputePass:
    """``pass compute``: dispatches of the material's compute programs.

    Texture units with ``unordered_access_mip`` are images the programs load
    and store (a read and a partial write of the surface bound to them);
    the others are sampled (reads). The target is not rendered into."""

    defn: CompositorPassDef | None
    target_def: TargetDef | None
    material: str = ""
    passes: list[ResolvedPass] = field(default_factory=list)
    thread_groups: tuple[int, int, int] = (1, 1, 1)
    thread_groups_loc: SourceLoc | None = None

    @staticmethod
    def is_image(u: UnitBinding) -> bool:
        return u.defn is not None and getattr(u.defn, "unordered_access_mip", None) is not None

    def describe(self, node: PassNode) -> dict[str, Any]:
        return {"material": self.material, "thread_groups": list(self.thread_groups)}


@dataclass
class StencilPass:
    """``pass stencil``: the stencil state of the later passes of its target
    (their payloads carry it; ``check off`` turns the test off)."""

    defn: StencilPassDef

    @property
    def stencil(self) -> StencilPassDef:
        return self.defn

    def describe(self, node: PassNode) -> dict[str, Any]:
        d = self.defn
        return {"check": d.check, "comp_func": d.comp_func, "ref_value": d.ref_value}


# --------------------------------------------------------------------------
# The chain
# --------------------------------------------------------------------------

@dataclass
class Instance:
    """A compositor in the chain: its definition and chosen technique."""

    position: int                       # 0.. in the enabled chain; -1 for the scene
    name: str                           # display name (unique in the chain)
    defn: CompositorDef | None
    technique: CompositorTechniqueDef | None
    #: name -> logical texture: local declarations and texture_ref aliases.
    textures: dict[str, LogicalTexture] = field(default_factory=dict)
    previous: "Instance | None" = None
    loc: SourceLoc | None = None
