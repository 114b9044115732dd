"""Choosing what a material draws with: technique, passes, GLSL programs, units.

As OGRE does it: a material's technique is picked by material scheme (the
target's ``material_scheme``; ``Default`` otherwise), and among a scheme's
techniques the first *supported* one wins; here supported means that every
pass has GLSL vertex and fragment programs (a ``unified`` program delegates
to its first GLSL delegate) or none at all: a pass without programs gets the
programs OGRE's run-time shader system would generate for it
(:mod:`compositor.ffp`, from its fixed-function state and its
``rtshader_system`` block of the scheme drawn).

All of it is data and file-name lookups; the executor compiles the GLSL.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Callable

from compositor.defs.model import (GpuProgramDef, MaterialDef, PassDef, ProgramRefDef,
                                   TechniqueDef, TextureUnitDef)
from compositor import textures as generated_textures
from compositor.ffp.programs import anim_frames
from compositor.errors import GraphError, ResourceNotFound, SourceLoc
from compositor.frontend.catalog import Catalog
from compositor.frontend.cubemaps import cube_face_files
from compositor.frontend.payloads import ResolvedPass, ResolvedProgram, UnitBinding
from compositor.graph.lookup import suggest
from compositor.graph.model import Surface

#: Program languages this executor runs, in order of preference.
GLSL_LANGUAGES = ("glsl", "glsl330", "glsl400", "glsl150", "glsl140", "glsl130", "glsl120",
                  "glsles")

_DEFAULT_SCHEME = "Default"

#: Resolves ``content_type compositor`` of a texture unit to the surface it reads.
CompositorRefResolver = Callable[[TextureUnitDef], "Surface | None"]


class Unsupported(Exception):
    """A technique this executor cannot run, with the reason and location."""

    def __init__(self, message: str, loc: SourceLoc | None) -> None:
        super().__init__(message)
        self.message = message
        self.loc = loc


def _is_glsl(defn: GpuProgramDef) -> bool:
    return any(lang.lower() in GLSL_LANGUAGES for lang in defn.languages)


def resolve_program(catalog: Catalog, ref: ProgramRefDef, material: str,
                    _depth: int = 0) -> ResolvedProgram:
    """The GLSL program a ``*_program_ref`` runs. Raises :class:`Unsupported`
    (no GLSL variant) or :class:`GraphError` (unknown name, wrong stage)."""
    defn = catalog.programs.get(ref.name)
    if defn is None:
        raise GraphError(f"{ref.stage} program '{ref.name}' used by material '{material}' "
                         f"is not defined{suggest(ref.name, catalog.programs)}", ref.loc)
    chosen, params = _glsl_variant(catalog, defn, ref, material)
    if chosen.stage != ref.stage:
        raise GraphError(f"material '{material}' uses '{ref.name}' as a {ref.stage} program, "
                         f"but it is declared as a {chosen.stage}_program", ref.loc)
    if not chosen.source:
        raise GraphError(f"program '{chosen.name}' has no 'source' file", chosen.loc)
    group = catalog.group_of_program(chosen.name)
    catalog.find_file(chosen.source, group, chosen.source_loc or chosen.loc,
                      what="program source")
    return ResolvedProgram(stage=ref.stage, defn=chosen, ref_name=ref.name,
                           source=chosen.source, group=group,
                           params=params + list(ref.params), ref_loc=ref.loc)


def _glsl_variant(catalog: Catalog, defn: GpuProgramDef, ref: ProgramRefDef, material: str,
                  depth: int = 0) -> tuple[GpuProgramDef, list]:
    if depth > 8:
        raise GraphError(f"unified program '{defn.name}' delegates in a cycle", defn.loc)
    if not defn.is_unified:
        if not _is_glsl(defn):
            raise Unsupported(f"program '{defn.name}' is {'/'.join(defn.languages)}, "
                              f"not GLSL", defn.loc)
        return defn, list(defn.default_params)
    reasons = []
    for name in defn.delegates:
        sub = catalog.programs.get(name)
        if sub is None:
            reasons.append(f"'{name}' is not defined")
            continue
        try:
            chosen, params = _glsl_variant(catalog, sub, ref, material, depth + 1)
        except Unsupported as exc:
            reasons.append(exc.message)
            continue
        return chosen, params + list(defn.default_params)
    raise Unsupported(f"unified program '{defn.name}' has no GLSL delegate "
                      f"({'; '.join(reasons) or 'no delegates'})", defn.loc)


def _generated(catalog: Catalog, material: MaterialDef, p: PassDef, scheme: str
               ) -> dict[str, ResolvedProgram]:
    """The programs of a pass without any (OGRE's RTSS, :mod:`compositor.ffp`)."""
    from compositor import ffp
    try:
        progs = ffp.generate(material, p, scheme)
    except ffp.Unsupported as exc:
        raise Unsupported(exc.message, exc.loc) from None
    if ffp.FFP_GROUP not in catalog.groups:
        catalog.groups[ffp.FFP_GROUP] = ffp.shader_group()
    return {d.stage: ResolvedProgram(d.stage, d, d.name, d.source or "", ffp.FFP_GROUP,
                                     list(d.default_params), p.loc, generated=True,
                                     samples=progs.samples, frames=progs.frames)
            for d in (progs.vertex, progs.fragment)}


_DRAW_STAGES = ("vertex", "fragment", "geometry", "tessellation_hull", "tessellation_domain")


def _check_pass(catalog: Catalog, material: MaterialDef, p: PassDef, scheme: str = "",
                compute: bool = False) -> dict[str, ResolvedProgram]:
    if compute:
        # A compute pass's material runs its compute program and nothing else.
        ref = p.programs.get("compute")
        if ref is None:
            raise Unsupported(f"material '{material.name}' has a pass without a compute "
                              f"program (compute_program_ref); a compute pass needs one", p.loc)
        other = next((r for s, r in p.programs.items() if s != "compute"), None)
        if other is not None:
            raise Unsupported(f"{other.stage} program '{other.name}' in the material of a "
                              f"compute pass: only its compute program runs", other.loc)
        return {"compute": resolve_program(catalog, ref, material.name)}
    if not p.programs:
        return _generated(catalog, material, p, scheme)
    if "vertex" not in p.programs or "fragment" not in p.programs:
        missing = [s for s in ("vertex", "fragment") if s not in p.programs]
        raise Unsupported(f"material '{material.name}' has a pass without a "
                          f"{' and '.join(missing)} program; a pass with programs needs both "
                          f"(or none: then its programs are generated from its "
                          f"fixed-function state)", p.loc)
    out = {}
    for stage, ref in p.programs.items():
        if stage not in _DRAW_STAGES:
            raise Unsupported(f"{stage} programs are not supported in a draw pass", ref.loc)
        out[stage] = resolve_program(catalog, ref, material.name)
    return out


def choose_technique(catalog: Catalog, material: MaterialDef, scheme: str = "",
                     compute: bool = False
                     ) -> tuple[TechniqueDef, list[dict[str, ResolvedProgram]]]:
    """The technique OGRE would draw ``material`` with in ``scheme``, with the
    programs of each of its passes. Raises GraphError naming why none fits."""
    scheme = scheme or _DEFAULT_SCHEME
    in_scheme = [t for t in material.techniques if t.scheme == scheme]
    if not in_scheme:
        # OGRE: no technique of the active scheme -> the first scheme's.
        first = material.techniques[0].scheme if material.techniques else _DEFAULT_SCHEME
        in_scheme = [t for t in material.techniques if t.scheme == first]
    reasons: list[Unsupported] = []
    for tech in in_scheme:
        try:
            return tech, [_check_pass(catalog, material, p, scheme, compute)
                          for p in tech.passes]
        except Unsupported as exc:
            reasons.append(exc)
    if not material.techniques:
        raise GraphError(f"material '{material.name}' has no technique", material.loc)
    first = reasons[0]
    raise GraphError(f"material '{material.name}' has no technique this renderer supports: "
                     f"{first.message}", first.loc or material.loc)


def resolve_material(catalog: Catalog, name: str, scheme: str, loc: SourceLoc | None,
                     resolve_ref: CompositorRefResolver | None = None,
                     what: str = "material", compute: bool = False) -> list[ResolvedPass]:
    """The passes ``name`` draws with in ``scheme``, texture units resolved.

    ``resolve_ref`` turns a ``content_type compositor`` unit into the surface
    it reads (the graph builder knows the chain); without one such a unit is
    an error. ``compute``: the material of a compute pass (its passes run a
    compute program only).
    """
    material = catalog.materials.get(name)
    if material is None:
        raise GraphError(f"{what} '{name}' is not defined{suggest(name, catalog.materials)}",
                         loc)
    tech, programs = choose_technique(catalog, material, scheme, compute)
    group = catalog.group_of_material(name)
    out = []
    for i, (p, progs) in enumerate(zip(tech.passes, programs)):
        rp = ResolvedPass(material, tech, i, p, progs)
        for unit, tu in enumerate(p.texture_units):
            rp.units.append(_resolve_unit(catalog, material, unit, tu, group, resolve_ref))
        fragment = progs.get("fragment")
        for k, name in fragment.frames if fragment is not None else ():
            # an animated texture's later frames, each on a unit of its own
            tu = replace(p.texture_units[k], attributes={}, texture=name)
            rp.units.append(_resolve_unit(catalog, material, len(rp.units), tu, group,
                                          resolve_ref))
        out.append(rp)
    return out


def _with_sampler(catalog: Catalog, material: MaterialDef, tu: TextureUnitDef) -> TextureUnitDef:
    """A unit with its ``sampler_ref``'s state (OGRE 1.12 shared samplers)."""
    s = catalog.samplers.get(tu.sampler_ref or "")
    if s is None:
        raise GraphError(f"material '{material.name}': sampler_ref '{tu.sampler_ref}' names no "
                         f"sampler{suggest(tu.sampler_ref or '', catalog.samplers)}", tu.loc)
    return replace(tu, address_mode=s.address_mode, border_colour=s.border_colour,
                   filtering=s.filtering, max_anisotropy=s.max_anisotropy,
                   mipmap_bias=s.mipmap_bias)


def _resolve_unit(catalog: Catalog, material: MaterialDef, unit: int, tu: TextureUnitDef,
                  group: str, resolve_ref: CompositorRefResolver | None) -> UnitBinding:
    if tu.sampler_ref:
        tu = _with_sampler(catalog, material, tu)
    frames = anim_frames(tu)
    if frames:
        tu = replace(tu, texture=frames[0])     # OGRE's first frame (NAME_0.EXT)
    if tu.content_type == "compositor":
        if resolve_ref is None:
            raise GraphError(f"material '{material.name}' samples a compositor texture, which "
                             f"only render_quad materials can do here", tu.loc)
        surface = resolve_ref(tu)
        return UnitBinding(unit, tu, "surface" if surface else "none", surface=surface,
                           loc=tu.loc)
    if tu.content_type == "shadow":
        raise GraphError(f"material '{material.name}': shadow texture units are not supported",
                         tu.loc)
    if tu.texture:
        if tu.texture_type not in ("2d", "1d", "3d", "cubic"):
            raise GraphError(f"material '{material.name}': {tu.texture_type} textures are not "
                             f"supported (1d, 2d, 3d and cubic images are)", tu.loc)
        if tu.texture_type == "cubic":
            faces = cube_face_files(tu)
            for name in faces or [tu.texture]:
                catalog.find_file(name, group, tu.loc, what="cube map face" if faces else
                                  "texture")
            return UnitBinding(unit, tu, "file", file=tu.texture, group=group, loc=tu.loc)
        try:
            catalog.find_file(tu.texture, group, tu.texture_loc or tu.loc, what="texture")
        except ResourceNotFound:
            # a file of the name wins; failing one, a texture made by code
            if tu.texture_type in ("2d", "3d") and generated_textures.is_generated(tu.texture):
                return UnitBinding(unit, tu, "generated", file=tu.texture, loc=tu.loc)
            raise
        return UnitBinding(unit, tu, "file", file=tu.texture, group=group, loc=tu.loc)
    gen = generated_textures.assigned(material.name, tu.name)
    if gen is not None:
        return UnitBinding(unit, tu, "generated", file=gen, loc=tu.loc)
    return UnitBinding(unit, tu, "none", loc=tu.loc)
