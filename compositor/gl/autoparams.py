"""``param_named_auto``: the values OGRE's engine fills in, computed per frame.

Each supported auto constant is a function of the frame (camera, viewport,
time, scene light) and of where it is used: the geometry kind (a scene mesh
or the full-screen quad), the size of the render target, the material pass
(surface colours) and the textures bound (``texture_size N``). The executor
resolves every auto uniform at build time to a key; per frame each distinct
key is computed once and its bytes written to every uniform that uses it.

Conventions (documented because shaders depend on them):

- Meshes are given in world space, so ``world_matrix`` is the identity for
  scene geometry; ``view_matrix`` and ``projection_matrix`` are the camera's
  (OpenGL conventions, aspect ratio of the render target).
- The full-screen quad is already in clip space, as OGRE's quad is: every
  matrix that transforms its vertices (any ``world*`` matrix, ``viewproj``
  and ``worldviewproj`` and their inverses/transposes) is the identity, so
  OGRE's ``StdQuad_vp`` (``worldViewProj * vertex``) works unchanged. The
  camera-only matrices (``view_matrix``, ``projection_matrix`` and their
  inverses/transposes) stay the camera's, so a quad shader can reconstruct
  view-space positions (OGRE gives the identity there; our SSAO shaders need
  the camera).
- ``viewport_size`` is (w, h, 1/w, 1/h) of the target being rendered (a
  half-resolution target gives its own size); ``fov`` is the vertical field
  of view in radians; ``render_target_flipping`` is 1, or -1 for a target
  stored top row first.
- OGRE's v convention (geometry ``scene/flip``, ``quad/flip``: a graph of
  OGRE's quad programs, see :func:`compositor.gl.convention.uses_ogre_convention`):
  a render target other than the output is stored top row first, as OGRE's
  GL render systems store it, so every matrix that ends in clip space
  (``projection``, ``viewproj``, ``worldviewproj``; the quad's
  ``worldviewproj`` becomes diag(1, -1, 1, 1)) mirrors y, as OGRE's GL3+
  does for render textures.
- The light (``light_position``, ``light_direction``, their ``_view_space``
  forms, ``light_diffuse_colour``, ...) is the scene's one light, index 0;
  other indices give a black light far away. A directional light's
  ``light_position`` is (towards-light direction, 0), as in OGRE.
  ``ambient_light_colour`` is the scene's ambient.
- ``time`` is seconds since the graph was made (or the ``time`` given to a
  render); ``time_0_x X`` wraps it at X, ``sintime_0_x`` etc. as in OGRE.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from compositor.defs.model import PassDef
from compositor.errors import GraphError, SourceLoc
from compositor.scene.camera import Camera

Geometry = str   # "scene" | "quad"


@dataclass
class FrameValues:
    """What a frame's auto constants are computed from."""

    camera: Camera
    time: float = 0.0
    frame_time: float = 0.0
    light: object = None           # compositor.scene.model.Light
    ambient: tuple[float, float, float] = (0.2, 0.2, 0.2)
    fog: object = None             # compositor.scene.model.Fog
    _cache: dict = field(default_factory=dict)

    def matrices(self, aspect: float) -> tuple[np.ndarray, np.ndarray]:
        key = ("vp", aspect)
        got = self._cache.get(key)
        if got is None:
            got = (self.camera.view_matrix(), self.camera.projection_matrix(aspect))
            self._cache[key] = got
        return got


@dataclass(frozen=True)
class AutoKey:
    """Everything an auto constant's value depends on besides the frame."""

    name: str
    geometry: Geometry
    target: tuple[int, int]
    extra: tuple[float, ...] = ()


# -- matrices ----------------------------------------------------------------

_BASES = ("world", "view", "projection", "viewproj", "worldview", "worldviewproj")
_MODS = ("", "inverse_", "transpose_", "inverse_transpose_")


#: y mirrored in clip space: rendering into a target stored top row first.
FLIP_Y = np.diag([1.0, -1.0, 1.0, 1.0])


def _base_matrix(base: str, key: AutoKey, f: FrameValues) -> np.ndarray:
    w, h = key.target
    flip = key.geometry.endswith("/flip")
    if key.geometry.startswith("quad") and ("world" in base or base == "viewproj"):
        return FLIP_Y.copy() if flip and base in ("worldviewproj", "viewproj") else np.identity(4)
    if base == "world":
        return np.identity(4)
    view, proj = f.matrices(w / h)
    if flip:
        proj = FLIP_Y @ proj
    return {"view": view, "projection": proj, "viewproj": proj @ view,
            "worldview": view, "worldviewproj": proj @ view}[base]


def _matrix_fn(base: str, mod: str) -> Callable[[AutoKey, FrameValues], np.ndarray]:
    def fn(key: AutoKey, f: FrameValues) -> np.ndarray:
        m = _base_matrix(base, key, f)
        if "inverse" in mod:
            m = np.linalg.inv(m)
        if "transpose" in mod:
            m = m.T
        return m
    return fn


# -- vectors and scalars -----------------------------------------------------

def _light(f: FrameValues, key: AutoKey):
    index = int(key.extra[0]) if key.extra else 0
    return f.light if index == 0 else None


def _light_dir_world(f: FrameValues, light) -> np.ndarray:
    d = np.asarray(light.direction, dtype=np.float64)
    n = np.linalg.norm(d)
    d = d / n if n > 0 else np.array([0.0, 0.0, -1.0])
    if getattr(light, "space", "world") == "view":
        r, u, b = f.camera.basis()
        d = d[0] * r + d[1] * u + d[2] * b
    return d


def _light_pos_world(f: FrameValues, light) -> np.ndarray:
    p = np.asarray(light.position, dtype=np.float64)
    if getattr(light, "space", "world") == "view":
        r, u, b = f.camera.basis()
        p = np.asarray(f.camera.position) + p[0] * r + p[1] * u + p[2] * b
    return p


def _light_position(key: AutoKey, f: FrameValues, view_space: bool) -> np.ndarray:
    light = _light(f, key)
    if light is None:
        return np.array([0.0, 0.0, 1e6, 1.0])
    if getattr(light, "type", "directional") == "directional":
        v = np.append(-_light_dir_world(f, light), 0.0)
    else:
        v = np.append(_light_pos_world(f, light), 1.0)
    if view_space:
        v = f.camera.view_matrix() @ v
    return v


def _light_direction(key: AutoKey, f: FrameValues, view_space: bool) -> np.ndarray:
    light = _light(f, key)
    if light is None:
        return np.array([0.0, 0.0, -1.0, 0.0])
    d = np.append(_light_dir_world(f, light), 0.0)
    if view_space:
        d = f.camera.view_matrix() @ d
    return d


def _colour(rgb, alpha: float = 1.0) -> np.ndarray:
    c = list(rgb)[:4]
    if len(c) == 3:
        c.append(alpha)
    return np.asarray(c, dtype=np.float64)


def _light_colour(attr: str):
    def fn(key: AutoKey, f: FrameValues) -> np.ndarray:
        light = _light(f, key)
        return _colour(getattr(light, attr, (0.0, 0.0, 0.0)) if light else (0.0, 0.0, 0.0))
    return fn


def _time(key: AutoKey, f: FrameValues) -> float:
    return f.time * (key.extra[0] if key.extra else 1.0)


def _cycle(key: AutoKey, default: float) -> float:
    x = key.extra[0] if key.extra else default
    return x if x > 0 else default


def _fog_params(fog) -> tuple[float, float, float, float]:
    """OGRE's ``fog_params``: density, start, end, 1 / (end - start) (0 when
    start = end)."""
    if fog is None:
        return (0.001, 0.0, 1.0, 1.0)
    span = fog.end - fog.start
    return (fog.density, fog.start, fog.end, 1.0 / span if span else 0.0)


def _cam(key: AutoKey, f: FrameValues):
    return f.camera


_FRAME: dict[str, Callable[[AutoKey, FrameValues], object]] = {
    "viewport_size": lambda k, f: (k.target[0], k.target[1], 1.0 / k.target[0], 1.0 / k.target[1]),
    "viewport_width": lambda k, f: float(k.target[0]),
    "viewport_height": lambda k, f: float(k.target[1]),
    "inverse_viewport_width": lambda k, f: 1.0 / k.target[0],
    "inverse_viewport_height": lambda k, f: 1.0 / k.target[1],
    "near_clip_distance": lambda k, f: f.camera.near,
    "far_clip_distance": lambda k, f: f.camera.far,
    "fov": lambda k, f: f.camera.fovy_radians,
    "camera_position": lambda k, f: np.append(np.asarray(f.camera.position, float), 1.0),
    "camera_position_object_space": lambda k, f: np.append(np.asarray(f.camera.position, float), 1.0),
    "view_direction": lambda k, f: np.append(-f.camera.basis()[2], 0.0),
    "view_side_vector": lambda k, f: np.append(f.camera.basis()[0], 0.0),
    "view_up_vector": lambda k, f: np.append(f.camera.basis()[1], 0.0),
    "render_target_flipping": lambda k, f: -1.0 if k.geometry.endswith("/flip") else 1.0,
    "time": _time,
    "time_0_x": lambda k, f: math.fmod(f.time, _cycle(k, 1.0)),
    "costime_0_x": lambda k, f: math.cos(math.fmod(f.time, _cycle(k, 1.0))),
    "sintime_0_x": lambda k, f: math.sin(math.fmod(f.time, _cycle(k, 1.0))),
    "tantime_0_x": lambda k, f: math.tan(math.fmod(f.time, _cycle(k, 1.0))),
    "time_0_x_packed": lambda k, f: (lambda t: (t, math.sin(t), math.cos(t), math.tan(t)))(
        math.fmod(f.time, _cycle(k, 1.0))),
    "time_0_1": lambda k, f: math.fmod(f.time, _cycle(k, 1.0)) / _cycle(k, 1.0),
    "costime_0_1": lambda k, f: math.cos(math.fmod(f.time, _cycle(k, 1.0)) / _cycle(k, 1.0)),
    "sintime_0_1": lambda k, f: math.sin(math.fmod(f.time, _cycle(k, 1.0)) / _cycle(k, 1.0)),
    "time_0_2pi": lambda k, f: math.fmod(f.time, _cycle(k, 1.0)) / _cycle(k, 1.0) * 2 * math.pi,
    "frame_time": lambda k, f: f.frame_time * (k.extra[0] if k.extra else 1.0),
    "fps": lambda k, f: 1.0 / f.frame_time if f.frame_time > 0 else 0.0,
    "ambient_light_colour": lambda k, f: _colour(f.ambient),
    "fog_colour": lambda k, f: _colour(f.fog.colour if f.fog is not None else (1, 1, 1)),
    "fog_params": lambda k, f: _fog_params(f.fog),
    "light_position": lambda k, f: _light_position(k, f, False),
    "light_position_object_space": lambda k, f: _light_position(k, f, False),
    "light_position_view_space": lambda k, f: _light_position(k, f, True),
    "light_direction": lambda k, f: _light_direction(k, f, False),
    "light_direction_object_space": lambda k, f: _light_direction(k, f, False),
    "light_direction_view_space": lambda k, f: _light_direction(k, f, True),
    "light_diffuse_colour": _light_colour("diffuse"),
    "light_specular_colour": _light_colour("specular"),
    "light_attenuation": lambda k, f: (1e6, 1.0, 0.0, 0.0),
    "light_power": lambda k, f: 1.0 if _light(f, k) is not None else 0.0,
    "light_count": lambda k, f: 1.0 if f.light is not None else 0.0,
}
for _b in _BASES:
    for _m in _MODS:
        _FRAME[f"{_m}{_b}_matrix"] = _matrix_fn(_b, _m)
_FRAME["normal_matrix"] = _matrix_fn("worldview", "inverse_transpose_")

#: Constants of the material pass (fixed for a build).
_SURFACE = {
    "surface_ambient_colour": lambda p: _colour(p.ambient),
    "surface_diffuse_colour": lambda p: _colour(p.diffuse),
    "surface_specular_colour": lambda p: _colour(p.specular[:4]),
    "surface_emissive_colour": lambda p: _colour(p.emissive),
    "surface_shininess": lambda p: float(p.specular[4]) if len(p.specular) > 4 else 0.0,
}
#: Derived per frame from the pass and the light / ambient.
_DERIVED = {
    "derived_ambient_light_colour": ("ambient", "ambient"),
    "derived_scene_colour": ("ambient", "ambient"),
    "derived_light_diffuse_colour": ("diffuse", "diffuse"),
    "derived_light_specular_colour": ("specular", "specular"),
}
_TEXTURE = ("texture_size", "inverse_texture_size", "packed_texture_size")


#: Constants that depend only on the target, not on the camera or time.
_TARGET_ONLY = {"viewport_size", "viewport_width", "viewport_height", "inverse_viewport_width",
                "inverse_viewport_height", "render_target_flipping"}


def _invariant(key: AutoKey) -> bool:
    """True when a value is the same every frame of a build (written once)."""
    if key.name in _TARGET_ONLY:
        return True
    if key.geometry.startswith("quad") and key.name.endswith("_matrix"):
        base = key.name.removeprefix("inverse_").removeprefix("transpose_")
        base = base.removesuffix("_matrix")
        return "world" in base or base in ("viewproj", "normal")
    return False


def supported() -> list[str]:
    return sorted(set(_FRAME) | set(_SURFACE) | set(_DERIVED) | set(_TEXTURE))


@dataclass
class ResolvedAuto:
    """An auto uniform resolved at build time: constant bytes, or a per-frame key."""

    constant: object | None = None           # value fixed for the build
    key: AutoKey | None = None               # computed each frame
    derived: tuple[str, tuple] | None = None  # (light attribute, surface colour)


def resolve(name: str, extra: tuple[float, ...], geometry: Geometry, target: tuple[int, int],
            pass_def: PassDef | None, unit_sizes: list[tuple[int, int] | None],
            loc: SourceLoc | None) -> ResolvedAuto:
    """How to get the value of ``param_named_auto X name [extra]``."""
    name = name.lower()
    if name in _SURFACE:
        return ResolvedAuto(constant=_SURFACE[name](pass_def or PassDef()))
    if name in _TEXTURE:
        unit = int(extra[0]) if extra else 0
        size = unit_sizes[unit] if 0 <= unit < len(unit_sizes) else None
        if size is None:
            raise GraphError(f"param_named_auto {name} {unit}: texture unit {unit} has no "
                             f"texture bound", loc)
        w, h = size
        value = {"texture_size": (w, h, 1.0, 1.0),
                 "inverse_texture_size": (1.0 / w, 1.0 / h, 1.0, 1.0),
                 "packed_texture_size": (w, h, 1.0 / w, 1.0 / h)}[name]
        return ResolvedAuto(constant=value)
    if name in _DERIVED:
        light_attr, surf = _DERIVED[name]
        p = pass_def or PassDef()
        return ResolvedAuto(key=AutoKey(name, geometry, target, extra),
                            derived=(light_attr, tuple(getattr(p, surf))[:4]))
    if name in _FRAME:
        key = AutoKey(name, geometry, target, tuple(extra))
        if _invariant(key):
            return ResolvedAuto(constant=_FRAME[name](key, FrameValues(Camera())))
        return ResolvedAuto(key=key)
    raise GraphError(f"param_named_auto '{name}' is not supported here; supported: "
                     + ", ".join(supported()), loc)


def evaluate(auto: ResolvedAuto, f: FrameValues) -> object:
    """The value of a per-frame auto constant for frame ``f``."""
    key = auto.key
    assert key is not None
    if auto.derived is not None:
        light_attr, surface = auto.derived
        if light_attr == "ambient":
            base = _colour(f.ambient)
        else:
            base = _light_colour(light_attr)(AutoKey("", key.geometry, key.target), f)
        return base * _colour(surface)
    return _FRAME[key.name](key, f)
