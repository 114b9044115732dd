"""Every chain the project's own scripts declare compiles into a render
graph (no GL), and the G-buffer is specialised by what each chain reads."""
from __future__ import annotations

import pytest

from compositor.api import Resources


@pytest.fixture(scope="module")
def res():
    return Resources.from_cfg()


def test_project_scripts_compile_without_errors(res):
    errors = [d.format() for d in res.diagnostics() if d.severity == "error"]
    assert not errors, "\n".join(errors)


def test_every_declared_chain_builds(res):
    chains = sorted(res.catalog.chains)
    assert chains, "the project declares no chain"
    for name in chains:
        g = res.plan(name, (200, 150))
        assert g.live_passes[-1].target == "<output>", name
        assert g.allocated_bytes() < g.declared_bytes(), name


def test_basewhite_is_the_default_material(res):
    from compositor.frontend.materials import resolve_material
    passes = resolve_material(res.catalog, "BaseWhite", "", None)
    # lit per vertex, as OGRE's run-time shader system lights OGRE's BaseWhite
    autos = {p.auto for p in passes[0].programs["vertex"].params if p.kind == "named_auto"}
    assert {"ambient_light_colour", "light_diffuse_colour",
            "light_position_view_space"} <= autos
    assert passes[0].defn.cull_hardware == "clockwise"         # back faces culled, as OGRE's
