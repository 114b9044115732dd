"""A reference image baked as bands of rows, one task each, on any runner.

    ref = bake_tiled(runner, scene, (1600, 1200), RadiusSpec.world(2.0), 512)

Each task bakes rows ``y0 .. y1 - 1`` with :func:`~compositor.eval.reference.bake_band`
in the worker's own Embree scene (:func:`compositor.eval.worker.ray_scene`:
built once per process, the scene itself shipped once per worker). A pixel's
value depends only on the pixel (its primary ray and its randomisation are
indexed by it), so the assembled image is the whole-image bake of
:func:`~compositor.eval.radius.bake_matching_reference`, bit for bit, and it
is cached under the same key: either one finds the other's result.

Tiles are cached too, on the machine that runs the client, as each one comes
back (namespace ``reference-tiles``): a run that is stopped part-way resumes
with only the missing tiles, and the tiles are dropped once the whole image
is cached.
"""
from __future__ import annotations

import math
import time
from dataclasses import replace
from typing import Any

import numpy as np

from compositor.eval.cache import ArrayCache, scene_digest
from compositor.eval.radius import (RadiusSpec, ScreenRadius, screen_fields, screen_result)
from compositor.eval.reference import (DEFAULT_OFFSET, DEFAULT_RAYS, AOSettings, Band,
                                       BakeResult, _check_size, bake_band, reference_fields,
                                       world_result)
from compositor.scene.camera import Camera
from compositor.scene.model import Scene

#: Rays per tile by default: about a third of a second of this machine's
#: baker (24 Mrays/s), long enough that a task's overhead (a few ms) is
#: lost in it, short enough that a 1600x1200 bake at 512 rays makes 120 tiles.
TILE_RAYS = 1 << 23
TILE_NAMESPACE = "reference-tiles"


def tile_rows(size: tuple[int, int], rays: int, rows: int | None = None) -> list[tuple[int, int]]:
    """The bands of a ``size`` image: ``rows`` rows each (default: about
    :data:`TILE_RAYS` rays per band)."""
    width, height = int(size[0]), int(size[1])
    if rows is None:
        rows = max(1, TILE_RAYS // max(1, width * int(rays)))
    rows = max(1, int(rows))
    return [(y, min(y + rows, height)) for y in range(0, height, rows)]


def bake_band_task(scene: Scene, key: str, camera: Camera, size: tuple[int, int],
                   settings: AOSettings, rows: tuple[int, int],
                   radius_of: ScreenRadius | None, robust: bool) -> Band:
    """One tile, on a worker (its Embree scene made once per process)."""
    from compositor.eval import worker

    rs = worker.ray_scene(scene, key, robust)
    return bake_band(rs, camera, size, settings, rows, radius_of=radius_of)


def _assemble(bands: list[Band], width: int, height: int) -> Band:
    ao = np.full((height, width), np.nan, dtype=np.float32)
    ranges = []
    for b in bands:
        ao[b.rows[0]:b.rows[1]] = b.ao
        if b.radius_range is not None:
            ranges.append(b.radius_range)
    offset = bands[0].offset if bands else 0.0
    rr = (min(r[0] for r in ranges), max(r[1] for r in ranges)) if ranges else None
    return Band((0, height), ao, sum(b.pixels for b in bands), offset, rr)


def _tile_fields(fields: dict, rows: tuple[int, int]) -> dict:
    return {**fields, "kind": fields["kind"] + "-tile", "rows": [int(rows[0]), int(rows[1])]}


def bake_tiled(runner: Any, scene: Scene, size: tuple[int, int], spec: RadiusSpec | float,
               rays: int = DEFAULT_RAYS, *, camera: Camera | None = None,
               falloff: str = "none", seed: int = 0, offset: float = DEFAULT_OFFSET,
               cache: ArrayCache | bool | None = True, robust: bool = True,
               rows: int | None = None, progress: bool | None = False,
               scene_ref: Any = None) -> BakeResult:
    """:func:`~compositor.eval.radius.bake_matching_reference`, as tiles run by
    ``runner`` (:mod:`compositor.eval.cluster`). ``scene_ref``: the scene
    already sent to the cluster (``runner.scatter(scene)``), if it was. A
    number for ``spec`` is a world-space radius (``inf``: unlimited), as
    :func:`~compositor.eval.reference.bake_reference` takes it."""
    start = time.perf_counter()
    width, height = int(size[0]), int(size[1])
    _check_size((width, height))
    camera = camera if camera is not None else scene.camera
    store = ArrayCache.default() if cache is True else (cache or None)
    world = spec if not isinstance(spec, RadiusSpec) else (
        spec.value if spec.mode == "world" else None)
    if world is not None:
        settings = AOSettings(radius=world, rays=rays, falloff=falloff, seed=seed,
                              offset=offset)
        fields = reference_fields(scene, camera, (width, height), settings, robust)
        radius_of = None
    else:
        settings = AOSettings(radius=1.0, rays=rays, falloff=falloff, seed=seed,
                              offset=offset)
        fields = screen_fields(scene, camera, (width, height), settings, robust, spec.value)
        radius_of = spec.radius_function(camera)
    if store is not None:
        found = store.load(fields, shape=(height, width), dtype=np.float32)
        if found is not None:
            return _cached(found, store, fields, settings, camera, world is None, start)
    tiles = store.__class__(store.root, TILE_NAMESPACE) if store is not None else None
    bands: dict[int, Band] = {}
    todo: list[int] = []
    plan = tile_rows((width, height), rays, rows)
    for i, r in enumerate(plan):
        found = tiles.load(_tile_fields(fields, r), shape=(r[1] - r[0], width),
                           dtype=np.float32) if tiles is not None else None
        if found is not None:
            info = found[1].get("band", {})
            rr = info.get("radius_range")
            bands[i] = Band(r, found[0], int(info.get("pixels", 0)),
                            float(info.get("offset", 0.0)), tuple(rr) if rr else None)
        else:
            todo.append(i)
    if todo:
        key = scene_digest(scene)
        shipped = scene_ref if scene_ref is not None else runner.scatter(scene)

        def keep(k: int, band: Band) -> None:
            bands[todo[k]] = band
            if tiles is not None:
                tiles.store(_tile_fields(fields, band.rows), band.ao,
                            {"band": {"pixels": band.pixels, "offset": band.offset,
                                      "radius_range": list(band.radius_range)
                                      if band.radius_range else None}})

        runner.map(bake_band_task,
                   [(shipped, key, camera, (width, height), settings, plan[i], radius_of, robust)
                    for i in todo],
                   desc=f"reference tiles of {scene.name}", progress=progress, on_done=keep)
    whole = _assemble([bands[i] for i in range(len(plan))], width, height)
    if world is not None:
        result = world_result(whole, settings, camera, fields, store, start, scene)
    else:
        result = screen_result(whole, settings, camera, fields, store, start, scene, spec.value)
    result = replace(result, rays_cast=sum(bands[i].pixels for i in todo) * rays)
    result.info["tiles"] = len(plan)
    result.info["tiles_from_cache"] = len(plan) - len(todo)
    if tiles is not None and result.cache_path:
        for r in plan:
            for p in tiles.paths(tiles_key(fields, r)):
                p.unlink(missing_ok=True)
    return result


def tiles_key(fields: dict, rows: tuple[int, int]) -> str:
    from compositor.eval.cache import fields_key

    return fields_key(_tile_fields(fields, rows))


def _cached(found: tuple[np.ndarray, dict], store: ArrayCache, fields: dict,
            settings: AOSettings, camera: Camera, screen: bool, start: float
            ) -> BakeResult:
    from compositor.eval.cache import fields_key

    array, meta = found
    info = meta.get("info", {})
    if screen:
        rmax = float(info.get("max_radius", 0.0))
        if math.isfinite(rmax) and rmax > 0.0:
            settings = replace(settings, radius=rmax)
    key = fields_key(fields)
    return BakeResult(array, settings, camera, key, True, time.perf_counter() - start, 0,
                      str(store.paths(key)[0]), info=info)
