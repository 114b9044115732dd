"""The import rules of docs/architecture.md, enforced.

Every module of the package is parsed (ast, nothing imported) and each
``import compositor.X...`` / ``from compositor.X... import`` it contains,
lazy and TYPE_CHECKING ones included, must name a layer its own layer may
import. A rule only ever gets stricter: when a later step of issue 11 cuts an
import, remove it from the table here.
"""
from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "compositor"

#: layer -> the layers it may import (a layer is a subpackage or a top-level
#: module of ``compositor``; a layer may always import itself).
ALLOWED: dict[str, set[str]] = {
    # foundations
    "errors": set(),
    "compat": set(),
    "memory": {"errors"},
    "extras": {"errors"},
    "cachedir": {"errors"},
    "resource_groups": {"errors"},
    # WxH sizes: the commands, the viewer's bench and the tools parse them alike
    "argtypes": {"errors"},
    # the benchmarks' machinery: clocks, interleaved runs, medians, baselines
    "bench": {"errors"},
    # script text -> syntax tree: nothing of what objects mean
    "script": {"errors", "compat", "cachedir"},
    # syntax tree -> definitions: the typed model and one translator per class
    "defs": {"errors", "script"},
    # OGRE's ScriptCompilerManager: kinds, load, translate, link, cache
    "library": {"errors", "cachedir", "resource_groups", "script", "defs"},
    "builtin": {"resource_groups", "library"},
    # textures made by code (OGRE's createManual): numpy arrays by name
    "textures": {"errors"},
    # The frame graph: passes with kinds and opaque payloads, versions, cull,
    # lifetimes, pool. Nothing of definitions, scripts, files or GL.
    "graph": {"errors"},
    # OGRE's front end of the frame graph: compositor definitions -> graph passes
    # (chains, materials and programs resolved, files found, payloads);
    # textures: a texture unit naming a texture made by code; ffp: the programs
    # of a pass without any (frontend/materials.py).
    "frontend": {"errors", "resource_groups", "defs", "library", "graph", "textures", "ffp"},
    # fixed-function and RTSS programs from pass definitions: data only, no GL
    "ffp": {"errors", "defs", "resource_groups"},
    # GL. frontend: the payload types its pass recorders read, the catalog's
    # file lookup (shader sources and images of resolved passes); textures: the
    # pixels of a unit's generated texture. No resource_groups: gl reads the
    # files the front end resolved and asks the catalog which are its own.
    "gl": {"errors", "compat", "cachedir", "memory", "defs", "graph",
           "frontend", "scene", "textures"},
    "scene": {"errors", "compat", "resource_groups"},
    # compositor logic (OGRE's CompositorLogic/Listener): hooked to an executor;
    # frontend: the compositor instances and render_quad payloads it listens to
    "logic": {"errors", "graph", "frontend", "gl"},
    # the Python API over all of the above
    "api": {"errors", "memory", "resource_groups", "library", "builtin", "graph", "frontend",
            "gl", "scene", "logic"},
    # Applications of the API. ``eval`` scores the SSAO sample, so it may
    # import ``ssao`` and not the other way round (the sheet's reference
    # column is baked by the command); the viewer imports nothing of
    # ``commands`` (the sizes both parse are ``argtypes``).
    # eval/worker.py checks a Dask worker has the resources.cfg path before opening it
    "eval": {"errors", "bench", "cachedir", "memory", "defs", "library", "graph", "frontend",
             "scene", "ssao", "api", "resource_groups"},
    "ssao": {"errors", "bench", "resource_groups", "defs", "graph", "frontend", "scene"},
    # defs: the slider a parameter's ``//!`` declaration makes (defs/slider.py)
    "viewer": {"errors", "argtypes", "bench", "cachedir", "resource_groups", "defs", "graph",
               "frontend", "gl", "scene", "api", "ssao"},
    "testing": {"cachedir", "api", "gl", "scene"},
    # logic: --logic FILE.py|MODULE imports users' compositor logic (logic/load.py)
    "commands": {"errors", "argtypes", "bench", "cachedir", "extras", "resource_groups", "library",
                 "graph", "frontend", "gl", "scene", "api", "eval", "ssao", "viewer", "logic"},
    "cli": {"errors", "extras"},
    "__main__": {"cli"},
    "__init__": {"errors", "cli", "api", "gl", "graph", "frontend", "scene"},
}


def _layer(path: Path) -> str:
    parts = path.relative_to(PACKAGE).with_suffix("").parts
    return parts[0]


def _module(path: Path) -> list[str]:
    parts = list(path.relative_to(PACKAGE).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ["compositor", *parts]


def _imports(path: Path) -> list[tuple[int, str]]:
    """(line, absolute module name) of every compositor import in ``path``."""
    out = []
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    package = _module(path) if path.name == "__init__.py" else _module(path)[:-1]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.extend((node.lineno, a.name) for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                name = ".".join(base + ([node.module] if node.module else []))
            else:
                name = node.module or ""
            out.append((node.lineno, name))
            if name == "compositor":      # from compositor import api, ...
                out.extend((node.lineno, f"compositor.{a.name}") for a in node.names)
    return sorted((line, name) for line, name in out
                  if name == "compositor" or name.startswith("compositor."))


MODULES = sorted(PACKAGE.rglob("*.py"))


def violations(rules: dict[str, set[str]]) -> list[str]:
    found = []
    for path in MODULES:
        layer = _layer(path)
        allowed = rules.get(layer)
        for line, name in _imports(path):
            parts = name.split(".")
            if len(parts) < 2:
                continue
            target = parts[1]
            if allowed is None:
                found.append(f"{path.relative_to(PACKAGE.parent)}: layer '{layer}' has no "
                             f"import rule in tests/test_architecture.py (and "
                             f"docs/architecture.md)")
                break
            if target != layer and target not in allowed:
                found.append(f"{path.relative_to(PACKAGE.parent)}:{line}: {layer} may not "
                             f"import {target} ('{name}')")
    return found


def test_every_module_imports_only_what_its_layer_may():
    assert violations(ALLOWED) == []


def test_every_layer_has_a_rule():
    layers = {_layer(p) for p in MODULES}
    assert layers <= set(ALLOWED), sorted(layers - set(ALLOWED))


def test_script_is_text_to_tree_only():
    # the cycle issue 11 names: script -> defs/library -> script
    assert not ALLOWED["script"] & {"defs", "library", "graph", "gl", "resource_groups"}
    assert "library" not in ALLOWED["defs"]


def test_the_frame_graph_core_is_self_contained():
    # issue 11: the graph knows nothing of definitions, scripts, files or GL;
    # its OGRE front end knows nothing of GL or text
    assert ALLOWED["graph"] == {"errors"}
    assert not ALLOWED["frontend"] & {"gl", "script", "scene", "api"}


def test_the_applications_import_one_way():
    # issue 11: ssao <-> eval was a cycle, and the viewer reached into commands
    apps = ("ssao", "eval", "viewer", "testing", "commands", "cli")
    for a in apps:
        for b in ALLOWED[a] & set(apps):
            assert a not in ALLOWED[b], f"{a} and {b} may import each other"
    assert "eval" not in ALLOWED["ssao"] and "commands" not in ALLOWED["viewer"]


def test_the_rules_see_an_import_that_breaks_them(tmp_path, monkeypatch):
    bad = tmp_path / "compositor" / "script" / "bad.py"
    bad.parent.mkdir(parents=True)
    bad.write_text("def f():\n    from compositor.library.load import load_group\n"
                   "from .nodes import Obj\nfrom .. import defs\n")
    monkeypatch.setattr(__import__(__name__), "PACKAGE", tmp_path / "compositor")
    monkeypatch.setattr(__import__(__name__), "MODULES", [bad])
    assert violations(ALLOWED) == [
        "compositor/script/bad.py:2: script may not import library ('compositor.library.load')",
        "compositor/script/bad.py:4: script may not import defs ('compositor.defs')",
    ]


def test_every_allowed_import_is_used():
    # an import cut by a later step must leave the table too: rules only tighten
    used: dict[str, set[str]] = {layer: set() for layer in ALLOWED}
    for path in MODULES:
        for _, name in _imports(path):
            parts = name.split(".")
            if len(parts) > 1:
                used[_layer(path)].add(parts[1])
    unused = {layer: sorted(ALLOWED[layer] - used[layer]) for layer in ALLOWED
              if ALLOWED[layer] - used[layer]}
    assert unused == {}
