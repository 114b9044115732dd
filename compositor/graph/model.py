"""The render graph's data: passes, the images they read and write, versions.

A frame graph in the manner of Filament's ``fg/``: a front end (OGRE's
compositor scripts are one: :mod:`compositor.frontend`) emits
:class:`PassNode` s that declare which :class:`Version` of which
:class:`Surface` they read and write (:mod:`~compositor.graph.access`);
:mod:`~compositor.graph.cull` marks what the output needs;
:mod:`~compositor.graph.lifetimes` groups versions into :class:`Segment` s
(one physical texture each) and gives them first/last uses;
:mod:`~compositor.graph.pool` hands out physical textures.

A pass has a ``kind`` (``"clear"``, ``"render_scene"``, ``"render_quad"``, a
string key a front end and the executor's pass recorders agree on) and a
``payload`` the front end defines (what to draw and with what); the graph
never looks inside the payload. It only asks it, for people, to describe
itself (:class:`Payload`).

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

import enum
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol

from compositor.errors import SourceLoc

#: The MRT index of a depth surface.
DEPTH = -1
#: Logical-texture key of the chain's output (the viewport).
OUTPUT = "<output>"


@dataclass(frozen=True)
class PixelFormat:
    """What a surface's pixel format is to the graph and the executor; a front
    end names formats (OGRE's ``PF_*``: :mod:`compositor.frontend.pixelformat`)."""

    name: str            # the front end's canonical name
    channels: int        # channels the format declares (1..4)
    storage: str         # storage class (pool key): "rgba8", "r32f", "depth24", ...
    components: int      # channels actually stored (3 -> 4)
    dtype: str           # moderngl dtype of a stored channel: f1 f2 f4 nu2 u1 ...
    bytes_per_texel: int
    renderable: bool = True
    depth: bool = False
    stencil: bool = False
    #: Swizzle applied when sampling, so luminance/alpha formats read as OGRE
    #: reads them (L8 -> (L, L, L, 1)); "" when the identity.
    swizzle: str = ""

    @property
    def is_float(self) -> bool:
        return self.dtype in ("f2", "f4")


class Persistence(enum.Enum):
    """Why a surface's content must survive from one frame to the next (so it
    is never shared); the value is the message for people."""

    #: Named by the caller to be read back after the frame.
    KEPT_FOR_READBACK = "kept for readback"
    #: Shared by every graph that declares it (OGRE's ``global_scope``).
    GLOBAL_SCOPE = "global_scope: shared by every chain"
    #: Its content at frame start is read: the previous frame's.
    READ_BEFORE_WRITE = "read before it is written in the frame: keeps the previous frame's content"
    #: Written only on the first frame (OGRE's ``only_initial``).
    ONLY_INITIAL = "written only on the first frame (only_initial)"
    #: Its final content becomes a READ_BEFORE_WRITE surface's at frame end,
    #: the copy into that surface elided (:mod:`compositor.graph.elide`).
    SWAPPED = "handed to the history it was copied into, at frame end (copy elided)"

    @property
    def message(self) -> str:
        return self.value

    @property
    def is_sink(self) -> bool:
        """Whether the surface's final content is needed whatever reads it in
        this frame: someone outside the graph reads it."""
        return self in (Persistence.KEPT_FOR_READBACK, Persistence.GLOBAL_SCOPE)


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
    #: Why the content must survive from one frame to the next (None: it
    #: need not): a persistent surface is never shared.
    persistence: Persistence | None = None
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

    @property
    def persistent(self) -> bool:
        return self.persistence is not None

    @property
    def persistent_reason(self) -> str:
        """The message of :attr:`persistence` ("" when not persistent)."""
        return self.persistence.message if self.persistence is not None else ""

    def persist(self, why: Persistence) -> None:
        """Make the content survive frames; the first reason given is kept."""
        if self.persistence is None:
            self.persistence = why

    def current(self) -> "Version":
        return self.versions[-1]

    def __repr__(self) -> str:
        return f"<Surface {self.name} {self.desc}>"


@dataclass(eq=False)
class LogicalTexture:
    """A declared texture of the graph (a compositor texture in one chain), or
    the output."""

    key: str                            # unique in the graph: "Compositor:name" or OUTPUT
    name: str                           # the name its declaration gives
    compositor: str                     # who declared it (a compositor instance's name)
    scope: Literal["local", "chain", "global", "output"]
    width: int
    height: int
    surfaces: list[Surface] = field(default_factory=list)
    depth: Surface | None = None
    #: The front end's declaration (opaque here).
    defn: Any = None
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
# Passes
# --------------------------------------------------------------------------

class DefinitionLookup(Protocol):
    """Where a front end's definitions are found again by kind and name."""

    def get(self, kind: str, name: str) -> Any: ...


class Payload(Protocol):
    """What a front end attaches to a pass for the executor's recorder of its
    kind. The graph only asks it for the fields :func:`describe` lists."""

    def describe(self, node: "PassNode") -> dict[str, Any]: ...


@dataclass
class Dependencies:
    """What a pass (or a whole graph) was built from: files and definitions,
    recorded by the front end as it resolves them (hot reload reads them)."""

    #: file (display path) -> who uses it ("material SSAO/Crytek", ...)
    files: dict[str, set[str]] = field(default_factory=dict)
    #: (kind, name) -> the definition as it was when the graph was built
    definitions: dict[tuple[str, str], Any] = field(default_factory=dict)

    def add_file(self, path: str | None, user: str) -> None:
        # "<string>"-like names are text made in memory: no file to watch
        if path and not path.startswith("<"):
            self.files.setdefault(path, set()).add(user)

    def add_definition(self, kind: str, name: str, defn: Any, file: str | None = None) -> None:
        """Record ``defn``; ``file``: the script it was read from."""
        if defn is None:
            return
        self.definitions[(kind, name)] = defn
        self.add_file(file, f"{kind} {name}")

    def update(self, other: "Dependencies") -> None:
        for path, users in other.files.items():
            self.files.setdefault(path, set()).update(users)
        self.definitions.update(other.definitions)

    def uses(self, path: str) -> bool:
        return path in self.files

    def users(self, paths: set[str]) -> list[str]:
        """Who uses any of ``paths``, for messages."""
        return sorted({u for p in paths for u in self.files.get(p, ())})

    def changed_definitions(self, lookup: "DefinitionLookup") -> list[str]:
        """Definitions that differ in ``lookup`` (a front end's table of them:
        the OGRE front end's Catalog) or are gone, as "kind name"."""
        return [f"{kind} {name}" for (kind, name), old in self.definitions.items()
                if lookup.get(kind, name) != old]


@dataclass(eq=False)
class PassNode:
    index: int
    name: str
    kind: str                           # "clear", "render_scene", "render_quad", ...
    compositor: str                     # who declared the pass (a compositor instance)
    target: str                         # logical texture key the pass renders into
    target_texture: LogicalTexture
    #: The front end's description of the pass, read by the executor's
    #: recorder of ``kind``; opaque to the graph.
    payload: Any = None
    loc: SourceLoc | None = None
    reads: list[Version] = field(default_factory=list)
    writes: list[Version] = field(default_factory=list)
    only_initial: bool = False
    #: What it draws with, for people (a quad's material); "" when nothing.
    label: str = ""
    uses_depth: bool = False            # the target has a depth surface this pass tests/writes
    deps: Dependencies = field(default_factory=Dependencies)
    #: A front end's fact: the pass writes this version's texel at every texel
    #: of its one colour surface, unchanged (same size, no blending): a copy,
    #: which :mod:`compositor.graph.elide` may turn into a swap. None: not known
    #: to be one.
    copy_of: "Version | None" = None
    # -- set by cull --
    culled: bool = False
    reason: str = ""
    #: Culled because its copy became a swap at frame end (the graph's ``swaps``).
    elided: bool = False

    @property
    def type(self) -> str:
        """The former name of :attr:`kind`."""
        return self.kind

    @property
    def colour_writes(self) -> list[Version]:
        return [v for v in self.writes if not v.surface.is_depth]

    @property
    def mrt_mask(self) -> int:
        """Bit i set: the MRT surface i this pass writes is needed by a later
        pass (valid once culled; 0 for a culled pass)."""
        return sum(1 << v.surface.index for v in self.writes
                   if v.needed and v.surface.index != DEPTH)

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


@dataclass(eq=False)
class Swap:
    """A copy elided: ``source``'s final content is ``history``'s at the next
    frame's start, so at frame end the two surfaces trade physical textures
    instead of ``copy`` running (Filament's history ping-pong)."""

    source: Surface
    history: Surface
    #: The copy pass left out (culled, ``elided``).
    copy: PassNode

    @property
    def slots(self) -> tuple[int, int]:
        return self.source.segments[0].slot, self.history.segments[0].slot

    def describe(self) -> str:
        return (f"copy elided: {self.source.name} -> {self.history.name} swapped at frame end")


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
    #: The front end's record of what the graph was made from (OGRE: the
    #: compositor instances of the chain); opaque here.
    instances: list[Any]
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
    #: Copies elided into swaps of physical textures at frame end.
    swaps: list[Swap] = field(default_factory=list)
    #: What the whole graph was built from beyond its passes (the chain, its
    #: compositors); each pass has its own :attr:`PassNode.deps`.
    deps: Dependencies = field(default_factory=Dependencies)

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
