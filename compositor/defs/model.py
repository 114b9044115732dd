"""Typed definitions: what the translators make of scripts.

This is the contract between the script side (``compositor.script`` and the
translators in ``compositor.defs``) and everything downstream (the render
graph, the executor, the dump). Definitions are plain data: they never hold a
GL object and never refer back to the syntax tree, only to the
:class:`~compositor.errors.SourceLoc` each came from, so later stages can name
the script line of whatever they reject.

Defaults are OGRE 1.x's defaults. Field names follow OGRE's own model
(``ogre-1.12-model.json``) where it has one, so the dump compares field by
field.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Union

from compositor.defs.slider import SliderDef
from compositor.errors import SourceLoc

_NOWHERE = SourceLoc("<builtin>")

# --------------------------------------------------------------------------
# GPU programs
# --------------------------------------------------------------------------

Stage = Literal["vertex", "fragment", "geometry", "tessellation_hull",
                "tessellation_domain", "compute", "mesh", "task"]

ParamKind = Literal["named", "named_auto", "indexed", "indexed_auto", "shared_ref"]


@dataclass
class ParamDef:
    """One parameter line of a ``default_params`` or ``*_program_ref`` block.

    - ``named``: ``param_named NAME TYPE V...`` -> ``type``, ``values``.
    - ``named_auto``: ``param_named_auto NAME AUTO [EXTRA...]`` -> ``auto``, ``extra``.
    - ``indexed``/``indexed_auto``: as above with ``index`` instead of ``name``.
    - ``shared_ref``: ``shared_params_ref NAME`` -> ``name``.
    """

    kind: ParamKind
    name: str = ""
    index: int | None = None
    type: str | None = None            # "float", "float4", "int", "matrix4x4", ...
    values: tuple[float, ...] = ()     # ints stay ints
    auto: str | None = None            # OGRE auto-constant name, lower case
    extra: tuple[float, ...] = ()      # auto-constant extra info
    loc: SourceLoc = _NOWHERE
    #: The ``//!`` slider declaration of a ``param_named`` line, if any.
    slider: "SliderDef | None" = None


@dataclass
class GpuProgramDef:
    """``vertex_program NAME LANG [LANG...] { ... }`` and its siblings."""

    name: str
    stage: Stage
    #: Languages in order of preference (``glsl glsles``); ``("unified",)``
    #: for a unified program, whose ``delegates`` are tried in order.
    languages: tuple[str, ...]
    source: str | None = None
    entry_point: str = "main"
    delegates: tuple[str, ...] = ()
    default_params: list[ParamDef] = field(default_factory=list)
    #: ``preprocessor_defines A=1,B`` parsed into a dict (value "" for bare names).
    defines: dict[str, str] = field(default_factory=dict)
    #: Every other property kept verbatim (profiles, target, syntax, ...).
    attributes: dict[str, tuple[str, ...]] = field(default_factory=dict)
    origin: str = ""                   # script file name
    loc: SourceLoc = _NOWHERE
    #: Where ``source FILE`` names the file (for "not found" messages).
    source_loc: SourceLoc | None = field(default=None, compare=False, repr=False)

    @property
    def is_unified(self) -> bool:
        return self.languages[:1] == ("unified",)


@dataclass
class SamplerDef:
    """``sampler NAME { tex_address_mode ...  filtering ... }`` (OGRE 1.12),
    shared by texture units through ``sampler_ref NAME``."""

    name: str
    address_mode: tuple[str, str, str] = ("wrap", "wrap", "wrap")
    border_colour: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    filtering: tuple[str, str, str] = ("linear", "linear", "point")
    max_anisotropy: int = 1
    mipmap_bias: float = 0.0
    compare: bool = False
    comp_func: str = "less_equal"
    origin: str = ""
    loc: SourceLoc = _NOWHERE


@dataclass
class SharedParamsDef:
    """``shared_params NAME { shared_param_named NAME TYPE [N] [V...] }``."""

    name: str
    params: list[ParamDef] = field(default_factory=list)
    origin: str = ""
    loc: SourceLoc = _NOWHERE


# --------------------------------------------------------------------------
# Materials
# --------------------------------------------------------------------------

@dataclass
class ProgramRefDef:
    """``vertex_program_ref NAME { params }`` (and the other stages)."""

    stage: Stage
    name: str
    params: list[ParamDef] = field(default_factory=list)
    loc: SourceLoc = _NOWHERE


@dataclass
class CompositorTextureRef:
    """``content_type compositor COMP TEX [MRT]``."""

    compositor: str
    texture: str
    mrt: int = 0
    loc: SourceLoc = _NOWHERE


@dataclass
class TextureUnitDef:
    name: str = ""
    texture: str | None = None                 # file name (resource lookup)
    texture_type: str = "2d"                   # 1d|2d|3d|cubic|2darray
    content_type: Literal["named", "shadow", "compositor"] = "named"
    compositor_ref: CompositorTextureRef | None = None
    #: (u, v, w): wrap|clamp|mirror|border
    address_mode: tuple[str, str, str] = ("wrap", "wrap", "wrap")
    border_colour: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    #: (min, mag, mip): none|point|linear|anisotropic; OGRE's default is bilinear.
    filtering: tuple[str, str, str] = ("linear", "linear", "point")
    max_anisotropy: int = 1
    mipmap_bias: float = 0.0
    tex_coord_set: int = 0
    binding_type: Literal["fragment", "vertex"] = "fragment"
    sampler_ref: str | None = None
    #: ``texture NAME ... gamma``: sample as sRGB.
    hw_gamma: bool = False
    #: ``texture NAME ... PF_FORMAT``: the desired format, as written.
    pixel_format: str | None = None
    #: ``texture NAME ... N|unlimited``: mipmap count; None = OGRE's default,
    #: -1 = unlimited.
    mipmaps: int | None = None
    #: ``compare_test on`` / ``comp_func F``: depth-compare sampling.
    compare: bool = False
    comp_func: str = "less_equal"
    #: ``unordered_access_mip N``: bound as an image of mip N (compute programs
    #: load and store it), not sampled; None: sampled.
    unordered_access_mip: int | None = None
    #: Properties with no effect on a programmable pipeline (colour_op, env_map,
    #: scroll_anim, ...) are validated and kept here verbatim.
    attributes: dict[str, tuple[str, ...]] = field(default_factory=dict)
    loc: SourceLoc = _NOWHERE
    #: Where ``texture FILE`` names the file (for "not found" messages).
    texture_loc: SourceLoc | None = field(default=None, compare=False, repr=False)


@dataclass
class BlendDef:
    """Resolved ``scene_blend``: GL-style factors and operation."""

    src: str = "one"          # one|zero|dest_colour|src_colour|one_minus_*|*_alpha
    dst: str = "zero"
    op: str = "add"           # add|subtract|reverse_subtract|min|max
    src_alpha: str | None = None
    dst_alpha: str | None = None
    #: ``separate_scene_blend_op OP ALPHA_OP``: the alpha operation.
    op_alpha: str | None = None

    @property
    def enabled(self) -> bool:
        return not (self.src == "one" and self.dst == "zero" and self.op == "add")


@dataclass
class RtssPropDef:
    """One property of an ``rtshader_system`` block, kept as written
    (``lighting_stage gbuffer normal_viewdepth viewpos``): what OGRE's RTSS
    makes of it is decided where its programs are generated
    (:mod:`compositor.ffp`)."""

    name: str
    values: tuple[str, ...] = ()
    loc: SourceLoc = _NOWHERE


@dataclass
class RtssDef:
    """``rtshader_system [SCHEME] { ... }`` in a pass: OGRE's run-time shader
    system's sub-render states for the pass, used when the pass is drawn in
    ``scheme`` (empty: OGRE's default shader-generator scheme)."""

    scheme: str = ""
    properties: list[RtssPropDef] = field(default_factory=list)
    loc: SourceLoc = _NOWHERE


@dataclass
class PassDef:
    """A material pass with its render state and programs."""

    name: str = ""
    depth_check: bool = True
    depth_write: bool = True
    depth_func: str = "less_equal"
    depth_bias: tuple[float, float] = (0.0, 0.0)
    cull_hardware: Literal["none", "clockwise", "anticlockwise"] = "clockwise"
    cull_software: Literal["none", "back", "front"] = "back"
    lighting: bool = True
    colour_write: bool = True
    polygon_mode: Literal["solid", "wireframe", "points"] = "solid"
    scene_blend: BlendDef = field(default_factory=BlendDef)
    alpha_rejection: tuple[str, float] = ("always_pass", 0.0)
    ambient: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    diffuse: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    #: (r, g, b, a, shininess); OGRE's default is black (alpha 1), shininess 0.
    specular: tuple[float, float, float, float, float] = (0.0, 0.0, 0.0, 1.0, 0.0)
    emissive: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    #: stage -> program reference (at most one per stage).
    programs: dict[str, ProgramRefDef] = field(default_factory=dict)
    texture_units: list[TextureUnitDef] = field(default_factory=list)
    iteration: tuple[str, ...] = ("once",)
    #: ``rtshader_system`` blocks (OGRE's RTSS), at most one per scheme.
    rtshader: list[RtssDef] = field(default_factory=list)
    attributes: dict[str, tuple[str, ...]] = field(default_factory=dict)
    loc: SourceLoc = _NOWHERE

    @property
    def vertex_program(self) -> str:
        ref = self.programs.get("vertex")
        return ref.name if ref else ""

    @property
    def fragment_program(self) -> str:
        ref = self.programs.get("fragment")
        return ref.name if ref else ""


@dataclass
class TechniqueDef:
    name: str = ""
    scheme: str = "Default"
    lod_index: int = 0
    passes: list[PassDef] = field(default_factory=list)
    attributes: dict[str, tuple[str, ...]] = field(default_factory=dict)
    loc: SourceLoc = _NOWHERE


@dataclass
class MaterialDef:
    name: str
    techniques: list[TechniqueDef] = field(default_factory=list)
    receive_shadows: bool = True
    attributes: dict[str, tuple[str, ...]] = field(default_factory=dict)
    group: str = "General"
    origin: str = ""
    loc: SourceLoc = _NOWHERE

    def technique_for(self, scheme: str = "Default") -> TechniqueDef | None:
        """The first technique of ``scheme``, as OGRE picks it; None if none."""
        for t in self.techniques:
            if t.scheme == scheme:
                return t
        return None


# --------------------------------------------------------------------------
# Compositors
# --------------------------------------------------------------------------

Scope = Literal["local", "chain", "global"]


@dataclass
class CompositorTextureDef:
    """``texture NAME W H [PF...] [pooled] [gamma] [no_fsaa] [scope]``.

    A width/height of 0 means relative to the target, scaled by the factor
    (``target_width`` = factor 1, ``target_width_scaled 0.5`` = factor 0.5).
    ``formats`` lists the colour surfaces (several = MRT); a depth format
    (``PF_DEPTH*``) is kept apart in ``depth_format``.
    """

    name: str
    width: int = 0
    height: int = 0
    width_factor: float = 1.0
    height_factor: float = 1.0
    formats: tuple[str, ...] = ("PF_A8R8G8B8",)
    depth_format: str | None = None
    scope: Scope = "local"
    pooled: bool = False
    hw_gamma: bool = False
    fsaa: bool = True
    depth_pool: int = 1
    #: Position among the technique's ``texture`` and ``texture_ref`` lines
    #: (OGRE keeps both in one list, in script order).
    order: int = 0
    loc: SourceLoc = _NOWHERE

    @property
    def is_mrt(self) -> bool:
        return len(self.formats) > 1


@dataclass
class TextureRefDef:
    """``texture_ref LOCAL COMPOSITOR TEXTURE``."""

    name: str
    compositor: str
    texture: str
    #: Position among the technique's ``texture`` and ``texture_ref`` lines.
    order: int = 0
    loc: SourceLoc = _NOWHERE


@dataclass
class QuadInputDef:
    """``input UNIT TEXTURE [MRT]`` of a render_quad pass."""

    index: int
    name: str
    mrt: int = 0
    loc: SourceLoc = _NOWHERE


@dataclass
class ClearPassDef:
    type: Literal["clear"] = "clear"
    buffers: frozenset[str] = frozenset({"colour", "depth"})
    colour: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    depth: float = 1.0
    stencil: int = 0
    identifier: int = 0
    #: ``colour_value auto``: clear to the viewport's background colour.
    automatic_colour: bool = False
    loc: SourceLoc = _NOWHERE


@dataclass
class RenderScenePassDef:
    type: Literal["render_scene"] = "render_scene"
    first_render_queue: int = 0
    last_render_queue: int = 95
    material_scheme: str = ""
    camera: str = ""
    identifier: int = 0
    loc: SourceLoc = _NOWHERE


@dataclass
class RenderQuadPassDef:
    type: Literal["render_quad"] = "render_quad"
    material: str = ""
    inputs: list[QuadInputDef] = field(default_factory=list)
    identifier: int = 0
    #: "" | "camera_far_corners_view_space" | "camera_far_corners_world_space"
    quad_normals: str = ""
    loc: SourceLoc = _NOWHERE


@dataclass
class StencilPassDef:
    type: Literal["stencil"] = "stencil"
    check: bool = False
    comp_func: str = "always_pass"
    ref_value: int = 0
    mask: int = 0xFFFFFFFF
    fail_op: str = "keep"
    depth_fail_op: str = "keep"
    pass_op: str = "keep"
    two_sided: bool = False
    identifier: int = 0
    loc: SourceLoc = _NOWHERE


@dataclass
class ComputePassDef:
    type: Literal["compute"] = "compute"
    material: str = ""
    thread_groups: tuple[int, int, int] = (1, 1, 1)
    inputs: list[QuadInputDef] = field(default_factory=list)
    identifier: int = 0
    loc: SourceLoc = _NOWHERE
    #: Where ``thread_groups`` is written (for "out of GL's limits").
    thread_groups_loc: SourceLoc | None = field(default=None, compare=False, repr=False)


CompositorPassDef = Union[ClearPassDef, RenderScenePassDef, RenderQuadPassDef,
                          StencilPassDef, ComputePassDef]


@dataclass
class TargetDef:
    """``target NAME [SLICE] { ... }`` or, with ``output`` None, ``target_output``."""

    output: str | None
    slice: int = 0
    input: Literal["none", "previous"] = "none"
    only_initial: bool = False
    visibility_mask: int = 0xFFFFFFFF
    lod_bias: float = 1.0
    material_scheme: str = ""
    shadows: bool = True
    passes: list[CompositorPassDef] = field(default_factory=list)
    loc: SourceLoc = _NOWHERE

    @property
    def is_output(self) -> bool:
        return self.output is None


@dataclass
class CompositorTechniqueDef:
    scheme: str = ""
    compositor_logic: str = ""
    textures: list[CompositorTextureDef] = field(default_factory=list)
    texture_refs: list[TextureRefDef] = field(default_factory=list)
    #: Targets in script order; the ``target_output`` (if any) is last.
    targets: list[TargetDef] = field(default_factory=list)
    loc: SourceLoc = _NOWHERE
    #: Where ``compositor_logic`` is written (for the error that it is ignored).
    compositor_logic_loc: SourceLoc | None = None

    @property
    def output_target(self) -> TargetDef | None:
        for t in self.targets:
            if t.is_output:
                return t
        return None


@dataclass
class CompositorDef:
    name: str
    techniques: list[CompositorTechniqueDef] = field(default_factory=list)
    group: str = "General"
    origin: str = ""
    loc: SourceLoc = _NOWHERE


# --------------------------------------------------------------------------
# Chains (our extension: OGRE 1.x chains compositors in C++ only)
# --------------------------------------------------------------------------

@dataclass
class ChainEntryDef:
    compositor: str
    enabled: bool = True
    loc: SourceLoc = _NOWHERE


@dataclass
class ChainDef:
    """``chain NAME { compositor A  compositor B [off] ... }``."""

    name: str
    entries: list[ChainEntryDef] = field(default_factory=list)
    group: str = "General"
    origin: str = ""
    loc: SourceLoc = _NOWHERE

    @property
    def enabled(self) -> list[str]:
        return [e.compositor for e in self.entries if e.enabled]


# --------------------------------------------------------------------------
# Unknown object classes are kept, not dropped (rtshader_system, particles, ...)
# --------------------------------------------------------------------------

@dataclass
class UnknownObjectDef:
    cls: str
    name: str = ""
    origin: str = ""
    loc: SourceLoc = _NOWHERE
    #: Where it was found: "" at the top level, else e.g. "pass of material 'X'".
    parent: str = ""
