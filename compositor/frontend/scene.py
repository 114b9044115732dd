"""What a scene pass draws each mesh with: the front end's answer to the
executor, which asks it at draw time (the scene is known only then).

OGRE's rules: a mesh's material name maps to a script material by name; one
no script defines is drawn with ``BaseWhite`` (with a warning); a material
without a technique of the pass's scheme is replaced by the scheme's
fallback material (:meth:`Catalog.scheme_fallback`, what OGRE's SSAO sample
does with a MaterialManager listener), else drawn with its first technique.
"""
from __future__ import annotations

from typing import Iterable

from compositor.errors import CompositorError, GraphError, SourceLoc
from compositor.frontend.catalog import Catalog
from compositor.frontend.deps import record_material
from compositor.frontend.materials import resolve_material
from compositor.frontend.payloads import ResolvedPass
from compositor.graph.lookup import suggest
from compositor.graph.model import Dependencies

#: The material of a mesh whose material no script defines (OGRE's choice).
FALLBACK_MATERIAL = "BaseWhite"


class SceneMaterials:
    """The materials of one scene pass (its scheme and fallback), bound to the
    catalog the graph was built from."""

    def __init__(self, catalog: Catalog, scheme: str, scheme_fallback: str | None,
                 loc: SourceLoc | None) -> None:
        self.catalog = catalog
        self.scheme = scheme
        self.scheme_fallback = scheme_fallback
        self.loc = loc

    def _in_scheme(self, name: str) -> str:
        mat = self.catalog.materials[name]
        scheme = self.scheme or "Default"
        if self.scheme_fallback and not any(t.scheme == scheme for t in mat.techniques):
            return self.scheme_fallback
        return name

    def for_mesh(self, scene: str, mesh: str, name: str) -> tuple[str, str | None]:
        """The material mesh ``mesh`` of scene ``scene``, whose material is
        ``name``, is drawn with, and a warning when that is not ``name``'s own
        (it is not defined)."""
        warning = None
        if name not in self.catalog.materials and name != FALLBACK_MATERIAL:
            warning = (f"mesh '{mesh}' of scene '{scene}' uses material '{name}', which "
                       f"is not defined{suggest(name, self.catalog.materials)}; drawn with "
                       f"{FALLBACK_MATERIAL}")
            name = FALLBACK_MATERIAL
        if name not in self.catalog.materials:
            raise GraphError(f"mesh '{mesh}' of scene '{scene}' uses material '{name}', "
                             f"which is not defined{suggest(name, self.catalog.materials)}")
        return self._in_scheme(name), warning

    def of_meshes(self, names: Iterable[str]) -> set[str]:
        """The materials meshes with material ``names`` are drawn with; names
        no script defines are left out (they are drawn with BaseWhite, with a
        warning)."""
        return {self._in_scheme(n) for n in names if n in self.catalog.materials}

    def passes(self, material: str) -> list[ResolvedPass]:
        """The passes ``material`` draws with in this pass's scheme."""
        return resolve_material(self.catalog, material, self.scheme, self.loc)

    def dependencies(self, names: Iterable[str]) -> Dependencies:
        """What drawing meshes whose materials are ``names`` depends on (see
        :mod:`compositor.frontend.deps`), recorded as the materials resolve;
        one that does not resolve is left out (the executor reports it)."""
        deps = Dependencies()
        for material in sorted(self.of_meshes(names)):
            try:
                passes = self.passes(material)
            except CompositorError:
                continue
            for rp in passes:
                record_material(deps, self.catalog, rp)
        return deps
