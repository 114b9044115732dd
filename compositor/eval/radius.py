"""One radius of influence for the technique and its reference.

An SSAO technique and the ray-traced reference are only comparable when both
integrate occlusion over the same radius ``r``. The SSAO sample's sampling
techniques (Crytek, HemisphereMC, HorizonBased, Volumetric) take it in one of
two forms (``docs/ssao.md``, "Radius", and every shader's ``sampleRadius``):

* **world space** (``cSampleInScreenspace`` = 0): ``r = cSampleLengthWorldSpace``
  scene units, the same at every pixel. The reference is baked with that
  ``r`` (:func:`compositor.eval.reference.bake_reference`).
* **screen space** (``cSampleInScreenspace`` = 1): ``r`` is the fraction
  ``f = cSampleLengthScreenSpace`` of the height of the view frustum at the
  fragment's depth, ``r(p) = f * 2 z(p) tan(fovy / 2)`` with ``z`` the view
  depth of ``p``. The reference is baked with that per-pixel radius
  (:func:`bake_screen_reference`): the same primary hits and directions as
  the world-space baker, each pixel's rays ending at its own ``r(p)``.

:class:`RadiusSpec` holds one of the two; :meth:`RadiusSpec.technique_params`
are the uniforms that make a technique use it, and :func:`apply_radius` sets
those a compiled chain has. Techniques without a sample length
(CreaseShading's kernel is in pixels, UnsharpMask has no radius) and user
chains without these uniforms are compared against the same reference
unchanged: their error then includes their mismatch in scale.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from compositor.errors import UsageError
from compositor.eval.cache import ArrayCache, fields_key
from compositor.eval.raycast import RayScene
from compositor.eval.reference import (DEFAULT_BATCH_RAYS, DEFAULT_OFFSET, DEFAULT_RAYS,
                                       AOSettings, BakeResult, _check_size, bake_band,
                                       bake_reference, check_bake_memory, reference_fields)
from compositor.scene.camera import Camera
from compositor.scene.model import Scene

if TYPE_CHECKING:
    from compositor.api import Graph

#: The uniforms by which the SSAO sample's techniques take their radius.
SCREEN_SWITCH = "cSampleInScreenspace"
WORLD_LENGTH = "cSampleLengthWorldSpace"
SCREEN_LENGTH = "cSampleLengthScreenSpace"
RADIUS_PARAMS = (SCREEN_SWITCH, WORLD_LENGTH, SCREEN_LENGTH)


@dataclass(frozen=True)
class RadiusSpec:
    """The radius of influence: ``value`` scene units, or ``value`` of the screen height."""

    mode: Literal["world", "screen"]
    value: float

    def __post_init__(self) -> None:
        if self.mode not in ("world", "screen"):
            raise UsageError(f"radius mode must be 'world' or 'screen', got '{self.mode}'")
        v = self.value
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
            what = "radius" if self.mode == "world" else "screen-space radius"
            raise UsageError(f"{what} must be a finite number > 0, got {v!r}")

    @classmethod
    def world(cls, r: float) -> "RadiusSpec":
        return cls("world", float(r))

    @classmethod
    def screen(cls, fraction: float) -> "RadiusSpec":
        return cls("screen", float(fraction))

    def technique_params(self) -> dict[str, float]:
        """The sample-length uniforms that make a technique use this radius."""
        if self.mode == "world":
            return {SCREEN_SWITCH: 0.0, WORLD_LENGTH: self.value}
        return {SCREEN_SWITCH: 1.0, SCREEN_LENGTH: self.value}

    def describe(self) -> str:
        if self.mode == "world":
            return f"r = {self.value:g} scene units"
        return (f"r = {self.value:g} of the screen height at each pixel's depth "
                f"(r(p) = {self.value:g} * 2 z tan(fovy/2))")

    def radius_function(self, camera: Camera) -> "ScreenRadius":
        """:meth:`radius_at` for ``camera``'s field of view, as a picklable callable."""
        return ScreenRadius(self, float(camera.fovy))

    def radius_at(self, depth: np.ndarray, fovy_degrees: float) -> np.ndarray:
        """The radius at view depths ``depth`` (float64)."""
        z = np.asarray(depth, dtype=np.float64)
        if self.mode == "world":
            return np.full(z.shape, self.value)
        return self.value * 2.0 * z * math.tan(math.radians(fovy_degrees) / 2.0)


@dataclass(frozen=True)
class ScreenRadius:
    """Depth -> radius of one :class:`RadiusSpec` and field of view (what a tile
    of a screen-space bake is given; a closure would not travel to a worker)."""

    spec: RadiusSpec
    fovy: float

    def __call__(self, depth: np.ndarray) -> np.ndarray:
        return self.spec.radius_at(depth, self.fovy)


def apply_radius(graph: "Graph", spec: RadiusSpec) -> dict[str, float]:
    """Set the radius uniforms ``graph`` (a compiled :class:`~compositor.api.Graph`)
    has; returns those set (empty for a chain without a sample length)."""
    known = set(graph.params)
    applied = {}
    for name, value in spec.technique_params().items():
        if name in known:
            graph.set_param(name, value)
            applied[name] = value
    return applied


def bake_matching_reference(scene: Scene, size: tuple[int, int], spec: RadiusSpec,
                            rays: int = DEFAULT_RAYS, **kw: Any) -> BakeResult:
    """The reference of ``scene`` for ``spec``: world or screen-space radius."""
    if spec.mode == "world":
        return bake_reference(scene, size, spec.value, rays, **kw)
    return bake_screen_reference(scene, size, spec.value, rays, **kw)


def bake_screen_reference(scene: Scene, size: tuple[int, int], fraction: float,
                          rays: int = DEFAULT_RAYS, *, camera: Camera | None = None,
                          falloff: str = "none", seed: int = 0,
                          offset: float = DEFAULT_OFFSET, threads: int | None = None,
                          progress: bool | None = None,
                          cache: ArrayCache | bool | None = True, robust: bool = True,
                          batch_rays: int = DEFAULT_BATCH_RAYS) -> BakeResult:
    """Reference AO with the screen-space radius ``r(p) = fraction * 2 z(p) tan(fovy/2)``.

    Everything else (primary hits, normals, directions, origin lift, seed,
    falloff) is :func:`~compositor.eval.reference.bake_reference`'s, so at a
    pixel whose ``r(p)`` equals a world radius both give the same estimate.
    ``BakeResult.settings.radius`` is the largest per-pixel radius;
    ``info["screen_fraction"]`` the fraction.
    """
    start = time.perf_counter()
    width, height = int(size[0]), int(size[1])
    _check_size((width, height))
    spec = RadiusSpec.screen(fraction)
    camera = camera if camera is not None else scene.camera
    # Validates rays, falloff, seed and offset; the radius is a placeholder
    # for the key (the fraction is keyed on its own).
    keyed = AOSettings(radius=1.0, rays=rays, falloff=falloff, seed=seed, offset=offset)
    store = ArrayCache.default() if cache is True else (cache or None)
    fields = screen_fields(scene, camera, (width, height), keyed, robust, fraction)
    key = fields_key(fields)
    if store is not None:
        found = store.load(fields, shape=(height, width), dtype=np.float32)
        if found is not None:
            array, meta = found
            info = meta.get("info", {})
            settings = AOSettings(radius=float(info.get("max_radius", fraction)) or fraction,
                                  rays=rays, falloff=falloff, seed=seed, offset=offset)
            return BakeResult(array, settings, camera, key, True,
                              time.perf_counter() - start, 0, str(store.paths(key)[0]),
                              info=info)
    check_bake_memory(width, height, rays, threads, batch_rays)
    rs = RayScene(scene, robust=robust)
    band = bake_band(rs, camera, (width, height), keyed, radius_of=spec.radius_function(camera),
                     threads=threads, progress=progress, batch_rays=batch_rays,
                     desc="reference AO (screen-space radius)")
    return screen_result(band, keyed, camera, fields, store, start, scene, fraction)


def screen_fields(scene: Scene, camera: Camera, size: tuple[int, int], keyed: AOSettings,
                  robust: bool, fraction: float) -> dict:
    """The cache key's fields of a screen-space bake (``keyed``: radius 1, a placeholder)."""
    return {**reference_fields(scene, camera, size, keyed, robust),
            "kind": "reference-ao-screen", "screen_fraction": repr(float(fraction))}


def screen_result(band: Any, keyed: AOSettings, camera: Camera, fields: dict,
                  store: ArrayCache | None, start: float, scene: Scene,
                  fraction: float) -> BakeResult:
    """The :class:`BakeResult` of a finished screen-space bake (whole or tiled):
    ``band`` carries its pixel count, offset and radius range; stored in ``store``."""
    rmin, rmax = band.radius_range or (float(fraction), float(fraction))
    settings = AOSettings(radius=max(rmax, 1e-30), rays=keyed.rays, falloff=keyed.falloff,
                          seed=keyed.seed, offset=keyed.offset)
    seconds = time.perf_counter() - start
    info = {"scene": scene.name, "source": scene.source, "seconds": seconds,
            "pixels": band.pixels, "rays_cast": band.pixels * keyed.rays,
            "triangles": scene.triangle_count, "offset": band.offset,
            "radius_mode": "screen", "screen_fraction": float(fraction),
            "max_radius": rmax, "min_radius": rmin}
    path, error = "", ""
    if store is not None:
        written = store.store(fields, band.ao, {"info": info})
        path, error = (str(written), "") if written else ("", store.last_error or "")
    return BakeResult(band.ao, settings, camera, fields_key(fields), False, seconds,
                      band.pixels * keyed.rays, path, error, info)
