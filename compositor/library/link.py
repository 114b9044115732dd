"""Putting a group's scripts together: duplicates and cross-references.

Each script compiles on its own (that is what makes per-file caching
possible); what depends on the whole resource group is checked here, once
every script of the group is compiled:

- names are unique per class: a second ``material X`` is an error naming
  where the first one is (the first one is kept, as OGRE keeps it);
- a pass's ``*_program_ref`` names a program of the right stage, a
  ``shared_params_ref`` a shared parameter set, a ``sampler_ref`` a sampler
  (whose state the texture unit then takes, for the fields the unit leaves at
  their defaults), a chain entry a compositor: errors otherwise;
- references only a later stage resolves (a compositor pass's material, a
  ``texture_ref`` or ``content_type compositor`` target, a unified program's
  delegates) draw a warning when nothing in the group matches.

OGRE resolves program references in the order scripts load; we resolve them
against the whole group, so a script that works in OGRE works here, and one
that defines a program after the material using it works too.
"""
from __future__ import annotations

from dataclasses import fields
from typing import Iterable, Sequence

from compositor.defs.model import (ComputePassDef, MaterialDef, ParamDef, RenderQuadPassDef,
                                   SamplerDef, TextureUnitDef)
from compositor.defs.sampler import SAMPLER_FIELDS
from compositor.errors import ScriptError
from compositor.library import Library
from compositor.script.report import Reporter, did_you_mean

_TU_DEFAULTS = {f.name: f.default for f in fields(TextureUnitDef) if f.name in SAMPLER_FIELDS}


def merge(lib: Library, results: Iterable, rep: Reporter) -> None:
    """Add each script's definitions to ``lib`` (:meth:`Library.merge`),
    reporting duplicates."""
    for r in results:
        lib.files.append(r.display)
        rep.extend(lib.merge(r.defs))


class _Lookup:
    """Names of a group, then of the other groups (OGRE falls back to any
    group when a program is not in the material's own)."""

    def __init__(self, lib: Library, others: Sequence[Library]) -> None:
        self.libs = [lib, *[o for o in others if o is not lib]]

    def get(self, attr: str, name: str):
        for lib in self.libs:
            d = getattr(lib, attr).get(name)
            if d is not None:
                return d
        return None

    def names(self, attr: str) -> list[str]:
        out: list[str] = []
        for lib in self.libs:
            out.extend(getattr(lib, attr))
        return out


def cross_reference(lib: Library, rep: Reporter, others: Sequence[Library] = ()) -> None:
    look = _Lookup(lib, others)
    group = lib.group
    for mat in lib.materials.values():
        _check_material(mat, look, rep, group)
    for prog in lib.programs.values():
        _check_params(prog.default_params, look, rep, group)
        if prog.is_unified:
            for d in prog.delegates:
                if look.get("programs", d) is None:
                    rep.warning(prog.loc, f"unified program '{prog.name}': delegate '{d}' is not "
                                          f"defined in resource group '{group}'"
                                + did_you_mean(d, look.names("programs")))
    for comp in lib.compositors.values():
        for tech in comp.techniques:
            for ref in tech.texture_refs:
                other = look.get("compositors", ref.compositor)
                if other is None:
                    rep.warning(ref.loc, f"texture_ref '{ref.name}': compositor "
                                         f"'{ref.compositor}' is not defined in resource group "
                                         f"'{group}'"
                                + did_you_mean(ref.compositor, look.names("compositors")))
                elif not any(t.name == ref.texture and t.scope != "local"
                             for tt in other.techniques for t in tt.textures):
                    rep.warning(ref.loc, f"texture_ref '{ref.name}': compositor "
                                         f"'{ref.compositor}' has no chain_scope or global_scope "
                                         f"texture '{ref.texture}'")
            for tgt in tech.targets:
                for ps in tgt.passes:
                    if isinstance(ps, (RenderQuadPassDef, ComputePassDef)):
                        if not ps.material:
                            rep.error(ps.loc, f"{ps.type} pass of compositor '{comp.name}' has no "
                                              f"'material'")
                        elif look.get("materials", ps.material) is None:
                            rep.warning(ps.loc, f"material '{ps.material}' ({ps.type} pass of "
                                                f"compositor '{comp.name}') is not defined in "
                                                f"resource group '{group}'"
                                        + did_you_mean(ps.material, look.names("materials")))
    for chain in lib.chains.values():
        for e in chain.entries:
            if look.get("compositors", e.compositor) is None:
                rep.error(e.loc, f"chain '{chain.name}': compositor '{e.compositor}' is not "
                                 f"defined in resource group '{group}'"
                          + did_you_mean(e.compositor, look.names("compositors")))


def _check_material(mat: MaterialDef, look: _Lookup, rep: Reporter, group: str) -> None:
    for tech in mat.techniques:
        for ps in tech.passes:
            for stage, ref in ps.programs.items():
                prog = look.get("programs", ref.name)
                if prog is None:
                    rep.error(ref.loc, f"{stage} program '{ref.name}' (material '{mat.name}') is "
                                       f"not defined in resource group '{group}'"
                              + did_you_mean(ref.name, look.names("programs")))
                elif prog.stage != stage:
                    rep.error(ref.loc, f"'{ref.name}' is a {prog.stage} program, not a {stage} "
                                       f"program (defined at {prog.loc})")
                _check_params(ref.params, look, rep, group)
            for tu in ps.texture_units:
                if tu.sampler_ref is None:
                    continue
                sampler = look.get("samplers", tu.sampler_ref)
                if sampler is None:
                    rep.error(tu.loc, f"sampler '{tu.sampler_ref}' (material '{mat.name}') is not "
                                      f"defined in resource group '{group}'"
                              + did_you_mean(tu.sampler_ref, look.names("samplers")))
                else:
                    apply_sampler(tu, sampler)


def apply_sampler(tu: TextureUnitDef, sampler: SamplerDef) -> None:
    """Give ``tu`` the sampler's state where the unit kept the defaults."""
    for name in SAMPLER_FIELDS:
        if getattr(tu, name) == _TU_DEFAULTS[name]:
            setattr(tu, name, getattr(sampler, name))


def _check_params(params: list[ParamDef], look: _Lookup, rep: Reporter, group: str) -> None:
    for p in params:
        if p.kind == "shared_ref" and look.get("shared_params", p.name) is None:
            rep.error(p.loc, f"shared parameters '{p.name}' are not defined in resource group "
                             f"'{group}'" + did_you_mean(p.name, look.names("shared_params")))


def dedupe(diagnostics: Iterable[ScriptError]) -> list[ScriptError]:
    """Drop repeats (an imported file's errors show up in each importer)."""
    seen: set[tuple] = set()
    out: list[ScriptError] = []
    for d in diagnostics:
        key = (d.loc.file, d.loc.line, d.loc.column, d.severity, d.message)
        if key in seen:
            continue
        seen.add(key)
        out.append(d)
    return out


def sort_diagnostics(diags: list[ScriptError], files: Sequence[str]) -> list[ScriptError]:
    """In load order of their files, then by line and column (stable)."""
    order = {f: i for i, f in enumerate(files)}
    return sorted(diags, key=lambda d: (order.get(d.loc.file, len(order)), d.loc.line,
                                        d.loc.column))

