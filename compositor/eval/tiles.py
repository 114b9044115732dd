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
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from compositor.eval.cache import ArrayCache, scene_digest
from compositor.eval.radius import (RadiusSpec, ScreenRadius, screen_fields, screen_result)
from compositor.eval.reference import (DEFAULT_OFFSET, DEFAULT_RAYS, AOSettings, Band,
                                       BakeResult, _check_size, bake_band, check_bake_memory,
                                       reference_fields, world_result)
from compositor.scene.camera import Camera
from compositor.scene.model import Scene

if TYPE_CHECKING:
    from compositor.eval.cluster import Runner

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
                   radius_of: ScreenRadius | None, robust: bool,
                   share: dict[str, int] | None = None) -> Band:
    """One tile, on a worker (its Embree scene made once per process), with its
    share of the machine's cores (:func:`compositor.eval.cluster.task_threads`)."""
    from compositor.eval import worker
    from compositor.eval.cluster import task_threads

    threads = task_threads(share or {})
    check_bake_memory(int(size[0]), int(rows[1]) - int(rows[0]), settings.rays, threads)
    rs = worker.ray_scene(scene, key, robust)
    return bake_band(rs, camera, size, settings, rows, radius_of=radius_of, threads=threads)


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


class TiledBake:
    """One reference image to bake in tiles: what is cached, what is left to do,
    and the result once the missing tiles are in (:func:`bake_many`)."""

    def __init__(self, scene: Scene, size: tuple[int, int], spec: RadiusSpec | float,
                 rays: int = DEFAULT_RAYS, *, camera: Camera | None = None,
                 falloff: str = "none", seed: int = 0, offset: float = DEFAULT_OFFSET,
                 cache: ArrayCache | bool | None = True, robust: bool = True,
                 rows: int | None = None) -> None:
        self.start = time.perf_counter()
        self.scene = scene
        self.width, self.height = int(size[0]), int(size[1])
        _check_size((self.width, self.height))
        self.camera = camera if camera is not None else scene.camera
        self.robust = robust
        self.rays = int(rays)
        self.store = ArrayCache.default() if cache is True else (cache or None)
        self.world = spec if not isinstance(spec, RadiusSpec) else (
            spec.value if spec.mode == "world" else None)
        size = (self.width, self.height)
        if self.world is not None:
            self.settings = AOSettings(radius=self.world, rays=rays, falloff=falloff,
                                       seed=seed, offset=offset)
            self.fields = reference_fields(scene, self.camera, size, self.settings, robust)
            self.radius_of: ScreenRadius | None = None
        else:
            self.settings = AOSettings(radius=1.0, rays=rays, falloff=falloff, seed=seed,
                                       offset=offset)
            self.fraction = spec.value
            self.fields = screen_fields(scene, self.camera, size, self.settings, robust,
                                        spec.value)
            self.radius_of = spec.radius_function(self.camera)
        self.cached: BakeResult | None = None
        self.plan = tile_rows(size, rays, rows)
        self.bands: dict[int, Band] = {}
        self.todo: list[int] = []
        self.tiles = None
        if self.store is not None:
            found = self.store.load(self.fields, shape=(self.height, self.width),
                                    dtype=np.float32)
            if found is not None:
                self.cached = _cached(found, self.store, self.fields, self.settings,
                                      self.camera, self.world is None, self.start)
                return
            self.tiles = ArrayCache(self.store.root, TILE_NAMESPACE)
        for i, r in enumerate(self.plan):
            found = self.tiles.load(_tile_fields(self.fields, r), shape=(r[1] - r[0], self.width),
                                    dtype=np.float32) if self.tiles is not None else None
            if found is not None:
                info = found[1].get("band", {})
                rr = info.get("radius_range")
                self.bands[i] = Band(r, found[0], int(info.get("pixels", 0)),
                                     float(info.get("offset", 0.0)), tuple(rr) if rr else None)
            else:
                self.todo.append(i)

    def calls(self, shipped: Any, share: dict[str, int] | None = None) -> list[tuple]:
        """The arguments of :func:`bake_band_task` for every missing tile."""
        key = scene_digest(self.scene)
        return [(shipped, key, self.camera, (self.width, self.height), self.settings,
                 self.plan[i], self.radius_of, self.robust, share) for i in self.todo]

    def keep(self, k: int, band: Band) -> None:
        """Tile ``k`` of :meth:`calls` is done: keep it, and cache it at once."""
        self.bands[self.todo[k]] = band
        if self.tiles is not None:
            self.tiles.store(_tile_fields(self.fields, band.rows), band.ao,
                             {"band": {"pixels": band.pixels, "offset": band.offset,
                                       "radius_range": list(band.radius_range)
                                       if band.radius_range else None}})

    def result(self) -> BakeResult:
        """The assembled image (cached whole, its tiles then dropped)."""
        if self.cached is not None:
            return self.cached
        missing = [i for i in range(len(self.plan)) if i not in self.bands]
        if missing:
            raise RuntimeError(f"tiles {missing} of the reference were not baked")
        whole = _assemble([self.bands[i] for i in range(len(self.plan))], self.width,
                          self.height)
        if self.world is not None:
            result = world_result(whole, self.settings, self.camera, self.fields, self.store,
                                  self.start, self.scene)
        else:
            result = screen_result(whole, self.settings, self.camera, self.fields, self.store,
                                   self.start, self.scene, self.fraction)
        result = replace(result, rays_cast=sum(self.bands[i].pixels for i in self.todo)
                         * self.rays)
        result.info["tiles"] = len(self.plan)
        result.info["tiles_from_cache"] = len(self.plan) - len(self.todo)
        if self.tiles is not None and result.cache_path:
            for r in self.plan:
                for p in self.tiles.paths(tiles_key(self.fields, r)):
                    p.unlink(missing_ok=True)
        return result


def bake_many(runner: "Runner", bakes: Sequence[TiledBake], shipped: Sequence[Any] | None = None,
              progress: bool | None = False) -> list[BakeResult]:
    """Bake the missing tiles of every one of ``bakes`` in one batch of tasks
    (``shipped[i]``: bake i's scene as sent to the cluster, if it was)."""
    calls: list[tuple] = []
    owner: list[tuple[int, int]] = []
    share = runner.host_threads() if any(b.todo for b in bakes) else {}
    for b, bake in enumerate(bakes):
        if not bake.todo:
            continue
        ref = shipped[b] if shipped is not None else runner.scatter(bake.scene)
        for k, args in enumerate(bake.calls(ref, share)):
            calls.append(args)
            owner.append((b, k))
    if calls:
        def keep(j: int, band: Band) -> None:
            b, k = owner[j]
            bakes[b].keep(k, band)

        names = ", ".join(dict.fromkeys(b.scene.name for b in bakes if b.todo))
        runner.map(bake_band_task, calls, desc=f"reference tiles ({names})",
                   progress=progress, on_done=keep)
    return [b.result() for b in bakes]


def bake_tiled(runner: "Runner", scene: Scene, size: tuple[int, int], spec: RadiusSpec | float,
               rays: int = DEFAULT_RAYS, *, progress: bool | None = False,
               scene_ref: Any = None, **kw: Any) -> BakeResult:
    """:func:`~compositor.eval.radius.bake_matching_reference`, as tiles run by
    ``runner`` (:mod:`compositor.eval.cluster`); keywords as :class:`TiledBake`.
    ``scene_ref``: the scene already sent to the cluster
    (``runner.scatter(scene)``), if it was. A number for ``spec`` is a
    world-space radius (``inf``: unlimited), as
    :func:`~compositor.eval.reference.bake_reference` takes it."""
    bake = TiledBake(scene, size, spec, rays, **kw)
    return bake_many(runner, [bake], [scene_ref] if scene_ref is not None else None,
                     progress)[0]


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
