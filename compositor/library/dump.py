"""The model dump: definitions as plain data, with OGRE's own field names.

``compositor dump --json`` prints :func:`dump_libraries`. Materials and
compositors use exactly the fields of OGRE 1.12's model dump
(``ogre-1.12-model.json``: see its README), so the two compare field by
field; we add a few of our own (``loc``, a pass's ``programs`` by stage,
``samplers``, ``chains``, ``programs``, ``diagnostics``).

Where the dump differs from OGRE's by design:

- ``material_scheme`` of a target is what the script says; OGRE with its
  runtime shader system fills an unset one with
  ``ShaderGeneratorDefaultScheme``, we leave it ``""``;
- pixel formats are printed as written in the script (``PF_BYTE_RGBA``);
  OGRE prints the native name it resolved the alias to (``PF_A8B8G8R8`` on
  a little-endian machine): :func:`compositor.defs.pixel_formats.native`
  maps ours to theirs;
- a texture's depth format, which we keep apart (``depth_format``), is put
  back at the end of its ``formats`` list, where OGRE has it;
- ``texture_ref`` lines appear among ``textures``, in script order, with a
  ``ref`` field ``[compositor, texture]``, as in OGRE's model;
- a technique without ``target_output`` is dumped with OGRE's implicit one
  (input none, no passes); the definitions themselves have no such target
  (``CompositorTechniqueDef.output_target`` is None).
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Iterable

from compositor.defs.model import (ChainDef, ClearPassDef, CompositorDef, CompositorTechniqueDef,
                                   ComputePassDef, GpuProgramDef, MaterialDef, ParamDef, PassDef,
                                   RenderQuadPassDef, RenderScenePassDef, SamplerDef,
                                   SharedParamsDef, StencilPassDef, TargetDef, TechniqueDef,
                                   TextureUnitDef)

if TYPE_CHECKING:       # the registry of kinds names this module's dumps
    from compositor.library import Library

_BUFFER_BITS = {"colour": 1, "depth": 2, "stencil": 4}


def _num(x: float) -> float | int:
    """Whole numbers as ints, as OGRE's dump prints them (1, not 1.0)."""
    return int(x) if float(x).is_integer() and abs(x) < 2 ** 53 else float(x)


def _loc(loc) -> str:
    return str(loc)


# -- materials ---------------------------------------------------------------

def _texture_unit(tu: TextureUnitDef) -> dict:
    out: dict[str, Any] = {"name": tu.name, "content_type": tu.content_type,
                           "texture": tu.texture, "texture_type": tu.texture_type}
    if tu.compositor_ref is not None:
        out["compositor"] = [tu.compositor_ref.compositor, tu.compositor_ref.texture,
                             tu.compositor_ref.mrt]
    out.update(tex_coord_set=tu.tex_coord_set, address_mode=list(tu.address_mode),
               filtering=list(tu.filtering), sampler_ref=tu.sampler_ref)
    if tu.unordered_access_mip is not None:
        out["unordered_access_mip"] = tu.unordered_access_mip
    return out


def _pass(ps: PassDef) -> dict:
    return {
        "name": ps.name,
        "vertex_program": ps.vertex_program,
        "fragment_program": ps.fragment_program,
        "depth_check": ps.depth_check,
        "depth_write": ps.depth_write,
        "lighting": ps.lighting,
        "texture_units": len(ps.texture_units),
        # ours
        "programs": {stage: ref.name for stage, ref in ps.programs.items()},
        "scene_blend": [ps.scene_blend.src, ps.scene_blend.dst],
        "cull_hardware": ps.cull_hardware,
        "texture_unit_states": [_texture_unit(tu) for tu in ps.texture_units],
    }


def _technique(t: TechniqueDef) -> dict:
    return {"name": t.name, "scheme": t.scheme, "passes": [_pass(p) for p in t.passes]}


def material(m: MaterialDef) -> dict:
    return {"name": m.name, "group": m.group, "origin": m.origin,
            "techniques": [_technique(t) for t in m.techniques], "loc": _loc(m.loc)}


# -- compositors -------------------------------------------------------------

def _textures(t: CompositorTechniqueDef) -> list[dict]:
    items: list[tuple[int, dict]] = []
    for tex in t.textures:
        formats = list(tex.formats) + ([tex.depth_format] if tex.depth_format else [])
        items.append((tex.order, {
            "name": tex.name, "scope": tex.scope, "width": tex.width, "height": tex.height,
            "width_factor": _num(tex.width_factor), "height_factor": _num(tex.height_factor),
            "formats": formats, "fsaa": tex.fsaa, "hw_gamma": tex.hw_gamma,
            "depth_buffer_id": tex.depth_pool, "pooled": tex.pooled}))
    for ref in t.texture_refs:
        items.append((ref.order, {
            "name": ref.name, "scope": "local", "width": 0, "height": 0, "width_factor": 1,
            "height_factor": 1, "formats": [], "fsaa": True, "hw_gamma": False,
            "depth_buffer_id": 1, "pooled": False, "ref": [ref.compositor, ref.texture]}))
    return [d for _, d in sorted(items, key=lambda x: x[0])]


def _inputs(inputs) -> list[dict]:
    return [{"index": i.index, "name": i.name, "mrt": i.mrt} for i in inputs]


def _comp_pass(ps) -> dict:
    if isinstance(ps, ClearPassDef):
        return {"type": "clear", "identifier": ps.identifier,
                "buffers": sum(_BUFFER_BITS[b] for b in ps.buffers),
                "colour": [_num(c) for c in ps.colour], "depth": _num(ps.depth),
                "stencil": ps.stencil, "automatic_colour": ps.automatic_colour}
    if isinstance(ps, RenderScenePassDef):
        out = {"type": "render_scene", "identifier": ps.identifier,
               "first_render_queue": ps.first_render_queue,
               "last_render_queue": ps.last_render_queue, "material_scheme": ps.material_scheme}
        if ps.camera:
            out["camera"] = ps.camera
        return out
    if isinstance(ps, RenderQuadPassDef):
        return {"type": "render_quad", "identifier": ps.identifier, "material": ps.material,
                "quad_far_corners": bool(ps.quad_normals),
                "quad_far_corners_view_space": ps.quad_normals == "camera_far_corners_view_space",
                "inputs": _inputs(ps.inputs)}
    if isinstance(ps, ComputePassDef):
        return {"type": "compute", "identifier": ps.identifier, "material": ps.material,
                "inputs": _inputs(ps.inputs), "thread_groups": list(ps.thread_groups)}
    if isinstance(ps, StencilPassDef):
        return {"type": "stencil", "identifier": ps.identifier, "check": ps.check,
                "comp_func": ps.comp_func, "ref_value": ps.ref_value, "mask": ps.mask,
                "fail_op": ps.fail_op, "depth_fail_op": ps.depth_fail_op,
                "pass_op": ps.pass_op, "two_sided": ps.two_sided}
    raise TypeError(f"not a compositor pass: {ps!r}")


def _target(t: TargetDef) -> dict:
    return {"output": "<target_output>" if t.is_output else t.output, "input": t.input,
            "only_initial": t.only_initial, "visibility_mask": t.visibility_mask,
            "lod_bias": _num(t.lod_bias), "material_scheme": t.material_scheme,
            "shadows": t.shadows, "passes": [_comp_pass(p) for p in t.passes]}


#: What OGRE reports for a technique without ``target_output``: every
#: CompositionTechnique has an output target pass, empty unless declared.
_DEFAULT_OUTPUT = TargetDef(None)


def _targets(t: CompositorTechniqueDef) -> list[dict]:
    targets = [_target(tp) for tp in t.targets]
    if t.output_target is None:
        targets.append(_target(_DEFAULT_OUTPUT))
    return targets


def compositor(c: CompositorDef) -> dict:
    return {"name": c.name, "group": c.group, "origin": c.origin,
            "techniques": [{"scheme": t.scheme, "logic": t.compositor_logic,
                            "textures": _textures(t), "target_passes": _targets(t)}
                           for t in c.techniques],
            "loc": _loc(c.loc)}


# -- the rest ----------------------------------------------------------------

def _param(p: ParamDef) -> dict:
    out: dict[str, Any] = {"kind": p.kind}
    if p.kind.startswith("indexed"):
        out["index"] = p.index
    else:
        out["name"] = p.name
    if p.kind in ("named", "indexed"):
        out.update(type=p.type, values=[_num(v) for v in p.values])
    elif p.kind.endswith("auto"):
        out.update(auto=p.auto, extra=[_num(v) for v in p.extra])
    return out


def program(p: GpuProgramDef, group: str) -> dict:
    return {"name": p.name, "group": group, "origin": p.origin, "stage": p.stage,
            "languages": list(p.languages), "source": p.source, "entry_point": p.entry_point,
            "delegates": list(p.delegates), "defines": dict(p.defines),
            "default_params": [_param(x) for x in p.default_params], "loc": _loc(p.loc)}


def shared_params(s: SharedParamsDef, group: str) -> dict:
    return {"name": s.name, "group": group, "origin": s.origin,
            "params": [_param(x) for x in s.params], "loc": _loc(s.loc)}


def sampler(s: SamplerDef, group: str) -> dict:
    return {"name": s.name, "group": group, "origin": s.origin,
            "address_mode": list(s.address_mode), "filtering": list(s.filtering),
            "max_anisotropy": s.max_anisotropy, "loc": _loc(s.loc)}


def chain(c: ChainDef) -> dict:
    return {"name": c.name, "group": c.group, "origin": c.origin,
            "entries": [{"compositor": e.compositor, "enabled": e.enabled} for e in c.entries],
            "loc": _loc(c.loc)}


def dump_libraries(libs: Iterable[Library]) -> dict:
    """Every definition of every library, as OGRE's model dump lays it out:
    one list per kind (by its table's name), then ``unknown`` and
    ``diagnostics``."""
    from compositor.library.kinds import KINDS     # it imports this module's dumps
    kinds = list(KINDS.values())
    out: dict[str, list] = {k.table: [] for k in kinds}
    out.update(unknown=[], diagnostics=[])
    for lib in libs:
        for kind in kinds:
            out[kind.table].extend(kind.dump(d, lib.group) for d in lib.table(kind).values())
        out["unknown"].extend({"class": u.cls, "name": u.name, "group": lib.group,
                               "origin": u.origin, "parent": u.parent, "loc": _loc(u.loc)}
                              for u in lib.unknown)
        out["diagnostics"].extend({"file": d.loc.file, "line": d.loc.line,
                                   "column": d.loc.column, "severity": d.severity,
                                   "message": d.message} for d in lib.diagnostics)
    return out


def outline(libs: Iterable[Library]) -> str:
    """A short human-readable listing (``compositor dump`` without --json)."""
    lines: list[str] = []
    for lib in libs:
        lines.append(f"[{lib.group}] {len(lib.files)} scripts: {len(lib.materials)} materials, "
                     f"{len(lib.compositors)} compositors, {len(lib.programs)} programs, "
                     f"{len(lib.chains)} chains")
        for c in lib.compositors.values():
            lines.append(f"  compositor {c.name}  ({c.loc})")
            for t in c.techniques:
                for tex in t.textures:
                    size = (f"{tex.width}x{tex.height}" if tex.width else
                            f"target*{_num(tex.width_factor)}x{_num(tex.height_factor)}")
                    lines.append(f"    texture {tex.name} {size} "
                                 f"{' '.join(tex.formats)} {tex.scope}")
                for ref in t.texture_refs:
                    lines.append(f"    texture_ref {ref.name} -> {ref.compositor}:{ref.texture}")
                for tgt in t.targets:
                    name = "<target_output>" if tgt.is_output else tgt.output
                    kinds = ", ".join(p.type + (f" {p.material}" if getattr(p, "material", "")
                                                else "") for p in tgt.passes)
                    lines.append(f"    target {name} (input {tgt.input}): {kinds}")
        for m in lib.materials.values():
            passes = sum(len(t.passes) for t in m.techniques)
            lines.append(f"  material {m.name}: {len(m.techniques)} technique(s), "
                         f"{passes} pass(es)  ({m.loc})")
        for ch in lib.chains.values():
            entries = ", ".join(e.compositor + ("" if e.enabled else " (off)")
                                for e in ch.entries)
            lines.append(f"  chain {ch.name}: {entries}")
    return "\n".join(lines)
