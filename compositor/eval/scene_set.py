"""A scene set: the scenes (and radii) one ``compositor evaluate --scenes FILE`` evaluates.

TOML (the usual form), one ``[[scene]]`` table per scene::

    [[scene]]
    sample = "cornell"                  # a scene of samples.cfg ...
    radii = [1.0, 2.0]                  # one evaluation per radius

    [[scene]]
    name = "bunny-close"                # default: the sample's or the mesh file's name
    mesh = "meshes/bunny.glb"           # ... or a mesh file, relative to this file
    camera = "0,1,5, 0,1,0, 45, 0.1,100"   # as --camera takes it (a list of numbers too)
    screen_radius = 0.06                # radius, radii, screen_radius or screen_radii

The same as JSON: ``{"scenes": [{"sample": "cornell"}, ...]}`` or the bare
list. A ``samples.cfg`` (any ``.cfg`` file in its form) is a set of all its
``Scene=`` blocks. A scene without a radius takes the command's
(``--radius`` / ``--screen-radius``, default the sample's 2).

Each (scene, radius) pair is one :class:`SceneCase`. Mistakes are located
(``FILE:LINE:COL: error: ...``): the line of the key at fault, or of its
scene's table when the key is missing.
"""
from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from compositor.errors import CompositorError, ScriptError, SourceLoc, UsageError
from compositor.eval.radius import RadiusSpec
from compositor.scene.model import Scene

if TYPE_CHECKING:
    from compositor.scene.camera import Camera

KEYS = ("name", "sample", "mesh", "camera", "radius", "radii", "screen_radius", "screen_radii")
RADIUS_KEYS = ("radius", "radii", "screen_radius", "screen_radii")


@dataclass
class SceneCase:
    """One scene at one radius: one evaluation of the set."""

    name: str            # the scene's name in the report
    scene: Scene
    radius: RadiusSpec
    loc: SourceLoc

    @property
    def label(self) -> str:
        return f"{self.name} ({self.radius.mode} r={self.radius.value:g})"


class _Locator:
    """Line and column of an entry's keys in the file's text (TOML or JSON)."""

    def __init__(self, path: Path, text: str, kind: str) -> None:
        self.path = path
        self.lines = text.splitlines()
        self.starts = self._toml_starts() if kind == "toml" else self._json_starts(text)

    def _toml_starts(self) -> list[int]:
        return [i for i, line in enumerate(self.lines)
                if re.match(r"\s*\[\[\s*scenes?\s*\]\]", line)]

    def _json_starts(self, text: str) -> list[int]:
        # The line of every object opened at the depth of the scenes' list.
        starts, depth, in_str, esc, line = [], 0, False, False, 0
        list_depth = None
        for ch in text:
            if ch == "\n":
                line += 1
            if in_str:
                esc = (ch == "\\") and not esc
                if ch == '"' and not esc:
                    in_str = False
                continue
            if ch == '"':
                in_str, esc = True, False
            elif ch in "[{":
                if ch == "[" and list_depth is None:
                    list_depth = depth + 1
                if ch == "{" and list_depth is not None and depth == list_depth:
                    starts.append(line)
                depth += 1
            elif ch in "]}":
                depth -= 1
        return starts

    def at(self, entry: int, key: str | None = None) -> SourceLoc:
        first = self.starts[entry] if entry < len(self.starts) else 0
        end = self.starts[entry + 1] if entry + 1 < len(self.starts) else len(self.lines)
        if key is not None:
            pat = re.compile(r'(^|[\s{,])"?' + re.escape(key) + r'"?\s*[=:]')
            for i in range(first, end):
                m = pat.search(self.lines[i])
                if m:
                    col = m.start() + len(m.group(1)) + 1
                    return SourceLoc(str(self.path), i + 1, col, self.lines[i])
        line = self.lines[first] if first < len(self.lines) else ""
        return SourceLoc(str(self.path), first + 1, len(line) - len(line.lstrip()) + 1, line)


def _error(message: str, loc: SourceLoc) -> ScriptError:
    return ScriptError(message, loc)


def _decode(path: Path, text: str) -> tuple[list[Any], str]:
    if path.suffix.lower() == ".json":
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            line = text.splitlines()[exc.lineno - 1] if text.splitlines() else ""
            raise _error(f"not JSON: {exc.msg}",
                         SourceLoc(str(path), exc.lineno, exc.colno, line)) from None
        kind = "json"
        entries = data.get("scenes", data.get("scene")) if isinstance(data, dict) else data
        unknown = [k for k in data if k not in ("scene", "scenes")] \
            if isinstance(data, dict) else []
        if unknown:
            raise _error(f"unknown top-level key '{unknown[0]}'; a scene set is "
                         f"{{\"scenes\": [...]}} or a list", SourceLoc(str(path), 1, 1, ""))
    else:
        import tomllib

        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            m = re.search(r"\(at line (\d+), column (\d+)\)", str(exc))
            ln, col = (int(m.group(1)), int(m.group(2))) if m else (1, 1)
            lines = text.splitlines()
            msg = re.sub(r"\s*\(at line \d+, column \d+\)", "", str(exc))
            raise _error(f"not TOML: {msg}", SourceLoc(
                str(path), ln, col, lines[ln - 1] if 0 < ln <= len(lines) else "")) from None
        kind = "toml"
        entries = data.get("scene", data.get("scenes"))
        unknown = [k for k in data if k not in ("scene", "scenes")]
        if unknown:
            raise _error(f"unknown top-level key '{unknown[0]}'; a scene set is a list of "
                         f"[[scene]] tables", SourceLoc(str(path), 1, 1, ""))
    if not isinstance(entries, list) or not entries:
        raise _error("a scene set needs at least one scene ([[scene]] tables, or a JSON "
                     "list of objects)", SourceLoc(str(path), 1, 1,
                                                   text.splitlines()[0] if text else ""))
    return entries, kind


def _numbers(value: Any, what: str, loc: SourceLoc, many: bool) -> list[float]:
    items = value if many else [value]
    if many and (not isinstance(value, list) or not value):
        raise _error(f"'{what}' must be a non-empty list of numbers", loc)
    out = []
    for v in items:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                or v <= 0:
            raise _error(f"'{what}' must be finite numbers > 0, got {v!r}", loc)
        out.append(float(v))
    return out


def _camera(value: Any, loc: SourceLoc) -> "Camera":
    from compositor.scene.camera import Camera

    if isinstance(value, list):
        value = ",".join(str(v) for v in value)
    if not isinstance(value, str):
        raise _error("'camera' must be a string 'px,py,pz,tx,ty,tz[,fovy[,near,far]]' or a "
                     "list of numbers", loc)
    try:
        return Camera.parse(value)
    except CompositorError as exc:
        raise _error(f"camera: {exc.message}", loc) from None


def _radii(entry: dict, at: Any, default: RadiusSpec) -> list[RadiusSpec]:
    given = [k for k in RADIUS_KEYS if k in entry]
    if len(given) > 1:
        raise _error(f"give one of {', '.join(RADIUS_KEYS)}, not '{given[0]}' and "
                     f"'{given[1]}'", at(given[1]))
    if not given:
        return [default]
    key = given[0]
    values = _numbers(entry[key], key, at(key), many=key.endswith("radii"))
    make = RadiusSpec.screen if key.startswith("screen") else RadiusSpec.world
    return [make(v) for v in values]


def load_scene_set(path: str | Path, default_radius: RadiusSpec) -> list[SceneCase]:
    """The cases of the scene set at ``path`` (TOML, JSON or samples.cfg)."""
    from compositor.scene.load import load_mesh
    from compositor.scene.presets import load_sample, sample_names

    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise UsageError(f"cannot read scene set '{path}': {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise UsageError(f"scene set '{path}' is not UTF-8 text") from None
    if path.suffix.lower() == ".cfg":
        names = sample_names(path)
        if not names:
            raise _error("no Scene= blocks in this samples.cfg", SourceLoc(str(path), 1, 1, ""))
        return [SceneCase(n, load_sample(n, path), default_radius,
                          SourceLoc(str(path), 1, 1, "")) for n in names]
    entries, kind = _decode(path, text)
    where = _Locator(path, text, kind)
    cases: list[SceneCase] = []
    seen: dict[tuple, SourceLoc] = {}
    for i, entry in enumerate(entries):
        def at(key: str | None = None, i: int = i) -> SourceLoc:
            return where.at(i, key)

        if not isinstance(entry, dict):
            raise _error(f"scene {i + 1}: expected a table of keys, got {type(entry).__name__}",
                         at())
        for k in entry:
            if k not in KEYS:
                from compositor.graph.lookup import suggest
                raise _error(f"unknown key '{k}' in scene {i + 1}{suggest(k, KEYS)}; known: "
                             f"{', '.join(KEYS)}", at(k))
        which = [k for k in ("sample", "mesh") if k in entry]
        if len(which) != 1:
            raise _error(f"scene {i + 1}: give exactly one of 'sample' and 'mesh'",
                         at(which[1]) if len(which) > 1 else at())
        src = which[0]
        value = entry[src]
        if not isinstance(value, str) or not value.strip():
            raise _error(f"'{src}' must be a non-empty string", at(src))
        camera = _camera(entry["camera"], at("camera")) if "camera" in entry else None
        name = entry.get("name", value if src == "sample" else Path(value).stem)
        if not isinstance(name, str) or not name.strip():
            raise _error("'name' must be a non-empty string", at("name"))
        try:
            if src == "sample":
                scene = load_sample(value)
                if camera is not None:
                    scene.camera = camera
            else:
                mesh = Path(value)
                scene = load_mesh(mesh if mesh.is_absolute() else path.parent / mesh,
                                  camera=camera)
        except ScriptError:
            raise
        except CompositorError as exc:
            raise _error(f"scene {i + 1}: {exc}", at(src)) from None
        scene.name = name
        for spec in _radii(entry, at, default_radius):
            ident = (name, spec.mode, spec.value)
            if ident in seen:
                raise _error(f"scene '{name}' at {spec.mode} radius {spec.value:g} is already "
                             f"in the set (line {seen[ident].line}); give it another 'name'",
                             at())
            seen[ident] = at()
            cases.append(SceneCase(name, scene, spec, at()))
    return cases

