"""The built-in scenes, listed in ``samples.cfg``.

``samples.cfg`` keeps OGRE's ``Key=Value`` form (OGRE's own keys,
``SampleFolder`` and ``SamplePlugin``, are accepted and kept). A
``Scene=NAME`` line opens a scene; the keys after it, up to the next
``Scene=``, describe it:

==============  ================================================================
``Mesh``        the mesh file (any format trimesh reads, or OGRE's ``.mesh`` and
                ``.mesh.xml``): a path relative to samples.cfg, else a name
                looked up in the resource group (``resources.cfg``); required
``Camera``      ``px,py,pz,tx,ty,tz[,fovy[,near,far]]`` as ``--camera`` takes it;
                without it the scene is framed
``Up``          the camera's up vector (default ``0,1,0``)
``Background``  ``r,g,b[,a]`` in [0, 1] (default ``0.5,0.5,0.5``)
``Material``    the material every mesh is drawn with (default: the materials
                the mesh file names, BaseWhite where it names none)
``Group``       the resource group to look the mesh up in (default ``General``)
``Description`` one line for listings
==============  ================================================================

Comments are whole lines starting with ``#`` or ``;``. Every mistake is a
:class:`~compositor.errors.ScriptError` at its file, line and column.
"""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path

from compositor.errors import ResourceNotFound, ScriptError, SourceLoc, UsageError
from compositor.resource_groups import (DEFAULT_GROUP, ResourceConfig, SampleEntry,
                                        default_resources_cfg, default_samples_cfg,
                                        parse_samples_cfg)
from compositor.scene.camera import Camera
from compositor.scene.model import Scene

#: OGRE's keys, kept but not used here.
GLOBAL_KEYS = ("SampleFolder", "SamplePlugin")
SCENE_KEYS = ("Mesh", "Camera", "Up", "Background", "Material", "Group", "Description")


@dataclass
class SampleSpec:
    """One ``Scene=`` block of samples.cfg."""

    name: str
    mesh: str
    camera: Camera | None = None
    background: tuple[float, float, float, float] = (0.5, 0.5, 0.5, 1.0)
    material: str | None = None
    group: str = DEFAULT_GROUP
    description: str = ""
    loc: SourceLoc = field(default_factory=lambda: SourceLoc("<samples.cfg>"))
    up: tuple[float, float, float] | None = None
    up_loc: SourceLoc | None = None
    camera_values: tuple[float, ...] = ()
    camera_loc: SourceLoc | None = None


@dataclass
class SamplesConfig:
    path: Path
    scenes: dict[str, SampleSpec]
    globals: dict[str, str]


def _value_loc(entry: SampleEntry) -> SourceLoc:
    """The location of an entry's value (column of the first character after '=')."""
    raw = entry.loc.line_text
    col = raw.find("=") + 2
    while col - 1 < len(raw) and raw[col - 1] in " \t":
        col += 1
    return SourceLoc(entry.loc.file, entry.loc.line, col, raw)


def _key_loc(entry: SampleEntry) -> SourceLoc:
    raw = entry.loc.line_text
    return SourceLoc(entry.loc.file, entry.loc.line, len(raw) - len(raw.lstrip()) + 1, raw)


def _floats(entry: SampleEntry, counts: tuple[int, ...], what: str) -> tuple[float, ...]:
    try:
        values = tuple(float(s) for s in entry.value.split(","))
    except ValueError:
        raise ScriptError(f"{entry.key} expects {what}, got '{entry.value}'",
                          _value_loc(entry)) from None
    if len(values) not in counts or not all(math.isfinite(x) for x in values):
        raise ScriptError(f"{entry.key} expects {what}, got '{entry.value}'", _value_loc(entry))
    return values


def parse(path: str | Path) -> SamplesConfig:
    """Read samples.cfg; raises :class:`ScriptError` at the first mistake."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(f"samples config '{path}' not found")
    try:
        entries = parse_samples_cfg(path)
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"cannot read samples config '{path}': {exc}") from None
    scenes: dict[str, SampleSpec] = {}
    globals_: dict[str, str] = {}
    current: SampleSpec | None = None
    seen: set[str] = set()
    keys = {k.lower(): k for k in (*GLOBAL_KEYS, *SCENE_KEYS, "Scene")}

    def finish() -> None:
        if current is None:
            return
        if not current.mesh:
            raise ScriptError(f"scene '{current.name}' has no Mesh= line", current.loc)
        v = current.camera_values
        if v:
            # built when the scene is complete: Up= may come before or after Camera=
            kw: dict = {"position": v[0:3], "target": v[3:6]}
            if len(v) >= 7:
                kw["fovy"] = v[6]
            if len(v) == 9:
                kw["near"], kw["far"] = v[7], v[8]
            if current.up is not None:
                kw["up"] = current.up
            try:
                current.camera = Camera(**kw)
            except UsageError as exc:
                where = current.up_loc if "up vector" in str(exc) and current.up_loc else None
                raise ScriptError(str(exc), where or current.camera_loc or current.loc) from None

    for entry in entries:
        key = keys.get(entry.key.lower())
        if key is None:
            close = difflib.get_close_matches(entry.key, list(keys.values()), n=1)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            raise ScriptError(f"unknown key '{entry.key}'{hint}", _key_loc(entry),
                              notes=[f"keys: Scene, {', '.join(SCENE_KEYS)}, "
                                     f"{', '.join(GLOBAL_KEYS)}"])
        if key in GLOBAL_KEYS:
            globals_[key] = entry.value
            continue
        if key == "Scene":
            finish()
            name = entry.value.strip()
            if not name or any(c.isspace() for c in name):
                raise ScriptError(f"Scene expects a name without spaces, got '{entry.value}'",
                                  _value_loc(entry))
            if name in scenes:
                raise ScriptError(f"scene '{name}' is defined twice (first at "
                                  f"{scenes[name].loc})", _value_loc(entry))
            current = SampleSpec(name=name, mesh="", loc=_value_loc(entry))
            scenes[name] = current
            seen = set()
            continue
        if current is None:
            raise ScriptError(f"'{entry.key}' outside a scene: put a 'Scene=NAME' line "
                              f"before it", _key_loc(entry))
        if key in seen:
            raise ScriptError(f"'{key}' given twice for scene '{current.name}'", _key_loc(entry))
        seen.add(key)
        if key == "Mesh":
            if not entry.value:
                raise ScriptError("Mesh expects a file name", _value_loc(entry))
            current.mesh = entry.value
        elif key == "Camera":
            current.camera_values = _floats(
                entry, (6, 7, 9), "numbers px,py,pz,tx,ty,tz[,fovy[,near,far]]")
            current.camera_loc = _value_loc(entry)
        elif key == "Up":
            up = _floats(entry, (3,), "three numbers x,y,z")
            if all(c == 0.0 for c in up):
                raise ScriptError("Up must not be the zero vector", _value_loc(entry))
            current.up, current.up_loc = up, _value_loc(entry)
        elif key == "Background":
            rgba = _floats(entry, (3, 4), "r,g,b or r,g,b,a in [0, 1]")
            if not all(0.0 <= c <= 1.0 for c in rgba):
                raise ScriptError(f"Background components must be in [0, 1], got "
                                  f"'{entry.value}'", _value_loc(entry))
            current.background = tuple(rgba) + ((1.0,) if len(rgba) == 3 else ())
        elif key == "Material":
            current.material = entry.value
        elif key == "Group":
            current.group = entry.value
        elif key == "Description":
            current.description = entry.value
    finish()
    return SamplesConfig(path, scenes, globals_)


def _config(samples_cfg: str | Path | None) -> SamplesConfig:
    return parse(default_samples_cfg() if samples_cfg is None else samples_cfg)


def sample_names(samples_cfg: str | Path | None = None) -> list[str]:
    """The names of the built-in scenes, in samples.cfg order."""
    return list(_config(samples_cfg).scenes)


def sample_spec(name: str, samples_cfg: str | Path | None = None) -> SampleSpec:
    cfg = _config(samples_cfg)
    spec = cfg.scenes.get(name)
    if spec is None:
        known = ", ".join(cfg.scenes) or "(none)"
        close = difflib.get_close_matches(name, list(cfg.scenes), n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        raise UsageError(f"unknown sample '{name}'{hint} (known samples: {known}; "
                         f"from {cfg.path})")
    return spec


def load_sample(name: str, samples_cfg: str | Path | None = None,
                resources: ResourceConfig | None = None) -> Scene:
    """The built-in scene ``name``: its mesh with the camera and background of samples.cfg.

    The mesh is found relative to samples.cfg first, then by name in the
    spec's resource group of ``resources`` (default: the project's resources.cfg).
    """
    from compositor.scene.load import load_mesh, load_mesh_bytes

    cfg_path = Path(default_samples_cfg() if samples_cfg is None else samples_cfg)
    spec = sample_spec(name, cfg_path)
    local = cfg_path.parent / spec.mesh
    if local.is_file():
        scene = load_mesh(local, spec.camera, spec.material)
    else:
        if resources is None:
            resources = ResourceConfig.parse(default_resources_cfg())
        group = resources.groups.get(spec.group)
        searched = [str(cfg_path.parent)] + ([] if group is None else group.searched())
        if group is None or not group.exists(spec.mesh):
            raise ResourceNotFound(spec.mesh, spec.group, searched, spec.loc, what="mesh")
        rf = group.find(spec.mesh, spec.loc, what="mesh")
        if rf.path is not None:
            scene = load_mesh(rf.path, spec.camera, spec.material)
        else:
            scene = load_mesh_bytes(rf.read_bytes(), rf.name, spec.camera, spec.material,
                                    display=rf.display)
    scene.name = spec.name
    scene.background = spec.background
    return scene
