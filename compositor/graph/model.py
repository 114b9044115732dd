"""The render graph's data: passes, the images they read and write, versions.

A frame graph in the manner of Filament's ``fg/``: the builder
(:mod:`compositor.graph.build`) turns a chain of compositor definitions into
:class:`PassNode` s that declare which :class:`Version` of which
:class:`Surface` they read and write; :mod:`~compositor.graph.cull` marks what
the output needs; :mod:`~compositor.graph.lifetimes` groups versions into
:class:`Segment` s (one physical texture each) and gives them first/last uses;
:mod:`~compositor.graph.pool` hands out physical textures.

Vocabulary:

- a *logical texture* is a compositor ``texture`` declaration instantiated in
  one chain (or the chain's output); it has one *surface* per pixel format
  (several for an MRT) and possibly a depth surface;
- a *surface* is one 2D image: the unit of allocation;
- a *version* is the content of a surface after one pass wrote it; version 0
  is what the surface held when the frame began (the previous frame's
  content, or nothing);
- a write is *full* when the pass overwrites every texel (a clear, an opaque
  full-screen quad) and *partial* otherwise (a scene render draws only where
  there is geometry); a partial write depends on the version before it;
- a *segment* is a run of versions linked by partial writes: they must live
  in one texture, while a full write may start a fresh one (which is how a
  pass that reads a target and writes it again gets a ping-pong pair instead
  of a feedback loop).

Nothing here holds a GL object or parses text.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from compositor.defs.model import (CompositorDef, CompositorPassDef, CompositorTechniqueDef,
                                   CompositorTextureDef, GpuProgramDef, MaterialDef, ParamDef,
                                   PassDef, TargetDef, TechniqueDef, TextureUnitDef)
from compositor.errors import SourceLoc
from compositor.graph.pixelformat import PixelFormat

#: The MRT index of a depth surface.
DEPTH = -1
#: Name of the implicit first compositor, whose output is the plain scene (OGRE's name).
SCENE_COMPOSITOR = "Ogre/Scene"
#: Logical-texture key of the chain's output (the viewport).
OUTPUT = "<output>"


@dataclass(frozen=True)
class TextureDesc:
    """What a physical texture is: the pool key."""

    width: int
    height: int
    storage: str              # PixelFormat.storage ("rgba32f", "depth24", ...)
    bytes_per_texel: int

    @property
    def nbytes(self) -> int:
        return self.width * self.height * self.bytes_per_texel

    @property
    def is_depth(self) -> bool:
        return self.storage.startswith("depth")

    def __str__(self) -> str:
        return f"{self.width}x{self.height} {self.storage}"


@dataclass(eq=False)
class Surface:
    """One allocatable image of a logical texture (MRT surface or depth)."""

    id: int
    texture: "LogicalTexture"
    index: int                          # MRT index, DEPTH for the depth surface
    format: PixelFormat
    desc: TextureDesc
    versions: list["Version"] = field(default_factory=list)
    # -- set by cull ------------------------------------------------------
    needed: bool = False
    #: Content must survive from one frame to the next (global scope, written
    #: only initially, read before written, kept for readback): never shared.
    persistent: bool = False
    persistent_reason: str = ""
    reason: str = ""                    # why it is not allocated
    # -- set by lifetimes -------------------------------------------------
    segments: list["Segment"] = field(default_factory=list)

    @property
    def name(self) -> str:
        if self.index == DEPTH:
            return f"{self.texture.key}.depth"
        if len(self.texture.surfaces) > 1:
            return f"{self.texture.key}.{self.index}"
        return self.texture.key

    @property
    def is_depth(self) -> bool:
        return self.index == DEPTH

    def current(self) -> "Version":
        return self.versions[-1]

    def __repr__(self) -> str:
        return f"<Surface {self.name} {self.desc}>"


@dataclass(eq=False)
class LogicalTexture:
    """A compositor texture in one chain, or the output."""

    key: str                            # unique in the graph: "Compositor:name" or OUTPUT
    name: str                           # the name in its compositor
    compositor: str                     # owning compositor instance (display name)
    scope: Literal["local", "chain", "global", "output"]
    width: int
    height: int
    surfaces: list[Surface] = field(default_factory=list)
    depth: Surface | None = None
    defn: CompositorTextureDef | None = None
    loc: SourceLoc | None = None
    #: A depth surface is added lazily, when a pass needs one; False when the
    #: declaration forbids it (``depth_pool 0``).
    depth_allowed: bool = True
    depth_format: PixelFormat | None = None

    @property
    def is_output(self) -> bool:
        return self.scope == "output"

    def all_surfaces(self) -> list[Surface]:
        return self.surfaces + ([self.depth] if self.depth is not None else [])


@dataclass(eq=False)
class Version:
    """The content of a surface after a write (number 0: at frame start)."""

    surface: Surface
    number: int
    writer: "PassNode | None" = None
    #: The version this one was drawn on top of (partial writes), else None.
    base: "Version | None" = None
    readers: list["PassNode"] = field(default_factory=list)
    needed: bool = False
    segment: "Segment | None" = None

    @property
    def name(self) -> str:
        return f"{self.surface.name}@{self.number}"

    def __repr__(self) -> str:
        return f"<Version {self.name}>"


@dataclass(eq=False)
class Segment:
    """Versions of one surface that must share one physical texture."""

    surface: Surface
    versions: list[Version] = field(default_factory=list)
    first: int = -1                     # index of the first pass using it
    last: int = -1                      # index of the last pass using it
    slot: int = -1                      # physical texture slot (see pool)
    #: True while nothing else is placed in its texture after it, so the
    #: content is still there when the frame ends (readback).
    intact_at_end: bool = False

    @property
    def desc(self) -> TextureDesc:
        return self.surface.desc


# --------------------------------------------------------------------------
# Materials resolved for a pass (no GL: definitions and file names)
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
# Passes
# --------------------------------------------------------------------------

PassType = Literal["clear", "render_scene", "render_quad"]


@dataclass(eq=False)
class PassNode:
    index: int
    name: str
    type: PassType
    compositor: str                     # the compositor that declared the pass
    target: str                         # logical texture key the pass renders into
    defn: CompositorPassDef | None
    target_def: TargetDef | None
    target_texture: LogicalTexture
    loc: SourceLoc | None = None
    reads: list[Version] = field(default_factory=list)
    writes: list[Version] = field(default_factory=list)
    only_initial: bool = False
    # -- clear --
    clear_colour: tuple[float, float, float, float] | None = None   # None: scene background
    clear_depth: float | None = None
    clear_stencil: int | None = None
    clear_buffers: frozenset[str] = frozenset()
    # -- render_scene --
    scheme: str = ""
    visibility_mask: int = 0xFFFFFFFF
    first_render_queue: int = 0
    last_render_queue: int = 95
    #: Bit i set: MRT surface i is used by a later pass (COMPOSITOR_MRT_MASK).
    mrt_mask: int = 0
    #: Fallback material for objects whose material lacks ``scheme`` (or None).
    scheme_fallback: str | None = None
    # -- render_quad --
    material: str = ""
    material_passes: list[ResolvedPass] = field(default_factory=list)
    quad_normals: str = ""
    identifier: int = 0
    uses_depth: bool = False            # the target has a depth surface this pass tests/writes
    # -- set by cull --
    culled: bool = False
    reason: str = ""

    @property
    def colour_writes(self) -> list[Version]:
        return [v for v in self.writes if not v.surface.is_depth]

    def __repr__(self) -> str:
        return f"<PassNode {self.index} {self.name}{' culled' if self.culled else ''}>"


@dataclass
class CulledDeclaration:
    """A declared pass that never made it into the frame (e.g. the output
    target of a compositor whose output nobody takes as ``input previous``)."""

    name: str
    type: str
    compositor: str
    target: str
    reason: str
    loc: SourceLoc | None = None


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


@dataclass
class GraphWarning:
    message: str
    loc: SourceLoc | None = None

    def __str__(self) -> str:
        return f"{self.loc}: warning: {self.message}" if self.loc else f"warning: {self.message}"


@dataclass
class RenderGraph:
    """A compiled chain for one viewport size: what to run, what to allocate."""

    chain: list[str]
    chain_name: str
    size: tuple[int, int]
    instances: list[Instance]
    textures: list[LogicalTexture]
    surfaces: list[Surface]
    passes: list[PassNode]
    output: LogicalTexture
    never_emitted: list[CulledDeclaration] = field(default_factory=list)
    warnings: list[GraphWarning] = field(default_factory=list)
    #: Physical slots per description after aliasing: slot -> desc.
    slots: list[TextureDesc] = field(default_factory=list)
    #: Slots reserved for persistent surfaces (never shared with others).
    persistent_slots: set[int] = field(default_factory=set)
    #: Surfaces kept for readback (names as given to ``keep``).
    kept: set[str] = field(default_factory=set)

    @property
    def live_passes(self) -> list[PassNode]:
        return [p for p in self.passes if not p.culled]

    @property
    def culled_passes(self) -> list[PassNode]:
        return [p for p in self.passes if p.culled]

    def texture(self, name: str) -> LogicalTexture:
        """A logical texture by key ("Comp:tex") or by its local name if unique."""
        from compositor.graph.lookup import find_texture
        return find_texture(self, name)

    # -- memory figures ----------------------------------------------------
    def declared_bytes(self) -> int:
        """Bytes if every declared texture surface of the chain were allocated
        on its own (as OGRE does), depth buffers included; the output excluded."""
        return sum(s.desc.nbytes for s in self.surfaces if not s.texture.is_output)

    def allocated_bytes(self) -> int:
        """Bytes of the physical textures this graph uses (after culling and
        sharing), the output excluded."""
        return sum(d.nbytes for d in self.slots)
