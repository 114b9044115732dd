"""The compiled contents of a resource group: every definition by name.

Produced by :func:`compositor.script.load.load_group` (the script compiler);
consumed by the render graph, the dump and the CLI.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from compositor.defs.model import (ChainDef, CompositorDef, GpuProgramDef, MaterialDef,
                                   SamplerDef, SharedParamsDef, UnknownObjectDef)
from compositor.errors import ScriptError


@dataclass
class Library:
    group: str = "General"
    materials: dict[str, MaterialDef] = field(default_factory=dict)
    compositors: dict[str, CompositorDef] = field(default_factory=dict)
    programs: dict[str, GpuProgramDef] = field(default_factory=dict)
    shared_params: dict[str, SharedParamsDef] = field(default_factory=dict)
    chains: dict[str, ChainDef] = field(default_factory=dict)
    unknown: list[UnknownObjectDef] = field(default_factory=list)
    #: Errors and warnings of every script, in load order.
    diagnostics: list[ScriptError] = field(default_factory=list)
    #: Script file display names, in load order.
    files: list[str] = field(default_factory=list)
    #: ``sampler NAME { ... }`` objects (OGRE 1.12), used through ``sampler_ref``.
    samplers: dict[str, SamplerDef] = field(default_factory=dict)

    @property
    def errors(self) -> list[ScriptError]:
        return [d for d in self.diagnostics if d.severity == "error"]

    @property
    def warnings(self) -> list[ScriptError]:
        return [d for d in self.diagnostics if d.severity == "warning"]

    def merge(self, other: "Library") -> None:
        """Add ``other``'s definitions (later ones do not replace earlier ones)."""
        for mine, theirs in ((self.materials, other.materials),
                             (self.compositors, other.compositors),
                             (self.programs, other.programs),
                             (self.shared_params, other.shared_params),
                             (self.chains, other.chains),
                             (self.samplers, other.samplers)):
            for k, v in theirs.items():
                mine.setdefault(k, v)
        self.unknown.extend(other.unknown)
        self.diagnostics.extend(other.diagnostics)
        self.files.extend(other.files)
