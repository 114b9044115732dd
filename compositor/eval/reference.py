"""Ray-traced reference ambient occlusion: the ground truth SSAO is measured against.

Definition
----------
For a surface point ``p`` with unit shading normal ``n``::

    AO(p) = 1/pi * integral over the hemisphere of V(p, w) max(n.w, 0) dw

where ``V(p, w) = 1`` when the ray from ``p`` in direction ``w`` meets no
geometry within the radius of influence ``r`` and 0 otherwise. ``AO = 1`` is
fully open, 0 fully occluded; the ``1/pi`` normalises the cosine-weighted
hemisphere to 1. With a distance falloff (off by default) a hit at distance
``t < r`` occludes only partly, ``V = 1 - W(t/r)``:

* ``"none"``: ``W = 1`` (binary visibility, the definition above);
* ``"linear"``: ``W(s) = 1 - s``;
* ``"quadratic"``: ``W(s) = 1 - s^2`` (HBAO's attenuation).

``r = inf`` (``falloff="none"`` only) is AO without a distance limit.

Estimator
---------
Directions are drawn with density ``cos(theta)/pi`` (see
:mod:`compositor.eval.directions`), which cancels the cosine and the ``1/pi``::

    AO_hat(p) = 1/N * sum_k V(p, w_k)

With binary ``V`` and independent directions its variance would be
``AO (1 - AO) / N``; the R2 sequence with a per-point Cranley-Patterson
rotation is randomised quasi-Monte Carlo: still unbiased, usually with far
less variance. Validation tests measure the variance from independent
rotations rather than assume either figure.

Pixels and normals
------------------
A reference image is integrated at the primary hits of
:mod:`compositor.eval.primary`: the same camera, pixel centres, positions and
normals as the G-buffer (read that module for why they agree and where they
do not). Background pixels are NaN.

Ray origins
-----------
Embree's ``tnear`` is 0, so a ray started on its own triangle may hit it at
``t ~ 0``. Origins are lifted by ``offset * scene extent``, at least 64
float32 ulps of the largest coordinate (:meth:`RayScene.offset_distance`),
along the geometric normal (the side the viewer sees) and, for pixels, by
as much again back along the primary ray. The second part matters at
creases: a point found on one wall within a float32 ulp of the ceiling it
meets would otherwise round onto the ceiling's plane, and every ray from
it would hit the ceiling at ``t = 0`` (AO 0 instead of about 1/2); the
stretch of primary ray just before the hit is free space the camera sees,
so the origin lands inside the room. ``tfar = r`` is measured from the
lifted origin: a radius below the offset sees only what lies within ``r``
of the lifted point, so open surfaces read 1.

Throughput
----------
Rays are generated and cast in batches of about ``batch_rays`` rays (whole
pixels), each thread reusing its own buffers; batches are spread over
threads (embreex and numpy release the GIL). Per ray, the baker adds to
Embree's own work only a gather of tabulated local directions, a 3x3 frame
transform, a 16-byte origin copy and a sign-bit count (about 10% of the
ray's cost here). Results do not depend on the thread count or the batch
size: each point's rotation depends only on ``(seed, point index)``, and
in an image the point index is the pixel's own (row-major) index, not its
rank among the pixels with geometry. So a band of rows baked alone
(:func:`bake_band`, what a worker of a cluster bakes) holds the same bits as
the same rows of the whole image.
"""
from __future__ import annotations

import math
import numbers
import os
import threading
import time
from concurrent.futures import FIRST_EXCEPTION, ThreadPoolExecutor, wait
from dataclasses import asdict, dataclass, field
from typing import Callable

import numpy as np

from compositor.errors import UsageError
from compositor.eval.cache import ArrayCache, fields_key, scene_digest
from compositor.eval.primary import primary_hits
from compositor.eval.progress import Progress
from compositor.eval.raycast import RayScene
from compositor.eval.directions import (SAMPLER_VERSION, direction_table,
                                         indexed_randomisation, point_randomisation,
                                         rotated_frames)
from compositor.scene.camera import Camera
from compositor.scene.model import Scene

#: Part of the cache key: bump when the primary-hit or normal conventions change.
#: 2: a pixel's randomisation is indexed by the pixel (was: by its rank among
#: the pixels with geometry), so that a tile of the image bakes alone.
REFERENCE_VERSION = 2
FALLOFFS = ("none", "linear", "quadratic")
DEFAULT_RAYS = 256
DEFAULT_OFFSET = 1e-5
#: Rays per batch (whole pixels). About 52 bytes of buffers per ray; measured
#: here (tools/bench_reference.py), 2^16 to 2^17 amortise the per-batch Python
#: overhead best (baker/raw 0.90 against 0.85 at 2^14 and 0.82 at 2^13).
DEFAULT_BATCH_RAYS = 1 << 16


def default_threads() -> int:
    """The cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def _real(x) -> bool:
    return isinstance(x, numbers.Real) and not isinstance(x, bool)


def _integer(x) -> bool:
    return isinstance(x, numbers.Integral) and not isinstance(x, bool)


@dataclass(frozen=True)
class AOSettings:
    """What an AO estimate depends on, besides the geometry and the points."""

    radius: float
    rays: int = DEFAULT_RAYS
    falloff: str = "none"
    seed: int = 0
    #: Origin lift, relative to the scene's extent (see the module docstring).
    offset: float = DEFAULT_OFFSET

    def __post_init__(self) -> None:
        r = self.radius
        if not _real(r) or math.isnan(r) or r <= 0.0:
            raise UsageError(f"AO radius must be a positive number, got {r!r}")
        if self.falloff not in FALLOFFS:
            raise UsageError(f"unknown AO falloff '{self.falloff}'; expected one of "
                             f"{', '.join(FALLOFFS)}")
        if r > float(np.finfo(np.float32).max) and self.falloff != "none":
            raise UsageError(f"falloff '{self.falloff}' needs a finite radius "
                             f"(below float32's 3.4e38), got {r!r}")
        if not _integer(self.rays) or self.rays < 1:
            raise UsageError(f"rays per pixel must be an integer >= 1, got {self.rays!r}")
        if not _integer(self.seed):
            raise UsageError(f"seed must be an integer, got {self.seed!r}")
        if not (_real(self.offset) and math.isfinite(self.offset) and self.offset >= 0.0):
            raise UsageError(f"origin offset must be a finite number >= 0, got {self.offset!r}")

    @property
    def tfar(self) -> np.float32:
        """The radius as Embree's float32 tfar (inf beyond float32's range)."""
        r = float(self.radius)
        return np.float32(r) if r <= float(np.finfo(np.float32).max) else np.float32(np.inf)

    def key_fields(self) -> dict:
        return {"radius": repr(float(self.radius)), "rays": int(self.rays),
                "falloff": self.falloff, "seed": int(self.seed),
                "offset": repr(float(self.offset))}


@dataclass
class AOJob:
    """Per-point inputs of one integration, prepared once, read by every batch."""

    origins: np.ndarray    # (P, 4) float32, lifted off the surface (w = 0 padding)
    frames: np.ndarray     # (P, 3, 3) float32, rows T', B', N (turned about N)
    starts: np.ndarray     # (P,) int64, first sequence index of each point
    offset: float          # the lift used, world units
    #: (P,) float32 radius of each point, when it has its own (a screen-space
    #: radius grows with depth); None: every point uses the settings' radius.
    radii: np.ndarray | None = None

    @property
    def count(self) -> int:
        return len(self.origins)


class _Scratch:
    """One thread's batch buffers, reused for every batch it casts."""

    def __init__(self, points: int, rays: int, tfar: np.float32) -> None:
        self.dirs = np.empty((points, rays, 3), dtype=np.float32)
        # Origins padded to 16 bytes, so that repeating one per ray is a
        # broadcast copy of complex128 elements (0.35 ns/ray) instead of an
        # inner dimension of 3 (about 2 ns/ray); Embree reads the strided
        # (n, 3) view as fast as a contiguous one.
        self.origins = np.empty((points * rays, 4), dtype=np.float32)
        self.tfar = np.full(points * rays, tfar, dtype=np.float32)
        self.dist = np.empty(points * rays, dtype=np.float32)


class AOIntegrator:
    """Estimates AO at surface points of one :class:`RayScene` with one :class:`AOSettings`."""

    def __init__(self, rays: RayScene, settings: AOSettings,
                 batch_rays: int = DEFAULT_BATCH_RAYS) -> None:
        if batch_rays < 1:
            raise UsageError(f"batch size must be >= 1 ray, got {batch_rays}")
        self.scene = rays
        self.settings = settings
        self.table = direction_table(settings.rays, settings.seed)
        self.points_per_batch = max(1, batch_rays // settings.rays)
        self._local = threading.local()

    # -- preparation -----------------------------------------------------------
    def prepare(self, points: np.ndarray, normals: np.ndarray,
                geometric_normals: np.ndarray | None = None,
                view_dirs: np.ndarray | None = None,
                indices: np.ndarray | None = None) -> AOJob:
        """Lift origins and build per-point frames and rotations.

        Origins are lifted by the offset along ``geometric_normals`` (default:
        ``normals``) and, given the primary rays' unit ``view_dirs``, by the
        same distance back towards the eye (see the module docstring).
        Point ``k`` gets randomisation ``indices[k]`` of the seed (default
        ``k``); an image passes its pixel indices.
        """
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        n = _unit(np.asarray(normals, dtype=np.float64).reshape(-1, 3), "normals")
        g = n if geometric_normals is None else _unit(
            np.asarray(geometric_normals, dtype=np.float64).reshape(-1, 3), "geometric normals")
        if not (len(p) == len(n) == len(g)):
            raise UsageError(f"points ({len(p)}), normals ({len(n)}) and geometric normals "
                             f"({len(g)}) must have the same length")
        if not np.all(np.isfinite(p)):
            raise UsageError("AO sample points must be finite")
        offset = self.scene.offset_distance(self.settings.offset)
        lift = g
        if view_dirs is not None:
            v = _unit(np.asarray(view_dirs, dtype=np.float64).reshape(-1, 3), "view directions")
            if len(v) != len(p):
                raise UsageError(f"view directions ({len(v)}) and points ({len(p)}) must "
                                 f"have the same length")
            lift = g - v
        if indices is None:
            starts, turns = point_randomisation(len(p), self.settings.seed)
        else:
            if len(indices) != len(p):
                raise UsageError(f"indices ({len(indices)}) and points ({len(p)}) must have "
                                 f"the same length")
            starts, turns = indexed_randomisation(indices, self.settings.seed)
        origins = np.zeros((len(p), 4), dtype=np.float32)
        origins[:, :3] = p + lift * offset
        return AOJob(origins=origins, frames=rotated_frames(n, turns), starts=starts,
                     offset=offset)

    def batches(self, count: int) -> list[tuple[int, int]]:
        """(first, end) point ranges of the batches for ``count`` points."""
        step = self.points_per_batch
        return [(lo, min(lo + step, count)) for lo in range(0, count, step)]

    def _scratch(self) -> _Scratch:
        s = getattr(self._local, "scratch", None)
        if s is None:
            s = _Scratch(self.points_per_batch, self.settings.rays, self.settings.tfar)
            self._local.scratch = s
        return s

    # -- the hot loop ------------------------------------------------------------
    def rays(self, job: AOJob, lo: int, hi: int,
             scratch: _Scratch | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The rays of points ``lo:hi``: (origins, directions, tfar), float32, (n, 3), (n, 3), (n,).

        The arrays are views of the thread's scratch buffers (valid until its
        next batch); the benchmark copies them to time Embree on the same rays.
        """
        s = scratch if scratch is not None else self._scratch()
        m = hi - lo
        n = self.settings.rays
        local = self.table.local(job.starts[lo:hi])
        dirs = np.matmul(local, job.frames[lo:hi], out=s.dirs[:m])
        padded = s.origins[:m * n]
        padded.view(np.complex128).reshape(m, n)[...] = job.origins[lo:hi].view(np.complex128)
        return padded[:, :3], dirs.reshape(m * n, 3), s.tfar[:m * n]

    def _estimate(self, job: AOJob, lo: int, hi: int, out: np.ndarray) -> None:
        s = self._scratch()
        origins, dirs, tfar = self.rays(job, lo, hi, s)
        m, n = hi - lo, self.settings.rays
        if job.radii is None:
            radius = np.float32(self.settings.radius)
        else:
            # each point's rays end at its own radius
            tfar = np.repeat(job.radii[lo:hi], n)
            radius = np.maximum(job.radii[lo:hi, None], np.float32(1e-30))
        if self.settings.falloff == "none":
            hit = self.scene.occluded(origins, dirs, tfar)
            # -1 = nothing hit, >= 0 = hit: the sign bit counts the open rays.
            out[lo:hi] = -np.right_shift(hit, 31).reshape(m, n).sum(axis=1) / n
            return
        dist = s.dist[:m * n]
        dist[...] = tfar  # Embree overwrites tfar with the hit distance
        t = self.scene.hit_distance(origins, dirs, dist).reshape(m, n)
        s_ = np.minimum(t / radius, np.float32(1.0))
        # V = 1 - W(s): linear W = 1 - s gives V = s; quadratic W = 1 - s^2 gives s^2.
        v = s_ if self.settings.falloff == "linear" else s_ * s_
        out[lo:hi] = v.mean(axis=1, dtype=np.float64)

    def integrate(self, job: AOJob, threads: int | None = None,
                  progress: bool | None = False, desc: str = "reference AO") -> np.ndarray:
        """AO at every point of ``job``: (P,) float64 in [0, 1]."""
        out = np.empty(job.count, dtype=np.float64)
        if job.count == 0:
            return out
        threads = default_threads() if threads is None else int(threads)
        if threads < 1:
            raise UsageError(f"threads must be >= 1, got {threads}")
        batches = self.batches(job.count)
        with Progress(job.count, desc, unit="px", enabled=progress) as bar:
            if threads == 1 or len(batches) == 1:
                for lo, hi in batches:
                    self._estimate(job, lo, hi, out)
                    bar.update(hi - lo)
                return out
            with ThreadPoolExecutor(max_workers=threads,
                                    thread_name_prefix="ao-bake") as pool:
                pending = {pool.submit(self._estimate, job, lo, hi, out): hi - lo
                           for lo, hi in batches}
                try:
                    while pending:
                        done, _ = wait(pending, timeout=0.25, return_when=FIRST_EXCEPTION)
                        for fut in done:
                            fut.result()  # re-raise a worker's exception here
                            bar.update(pending.pop(fut))
                except BaseException:
                    for fut in pending:
                        fut.cancel()
                    raise
        return out


def _unit(v: np.ndarray, what: str) -> np.ndarray:
    length = np.linalg.norm(v, axis=1, keepdims=True)
    if not np.all(np.isfinite(length)) or np.any(length <= 0.0):
        raise UsageError(f"{what} must be finite and non-zero")
    return v / length


# -- points ------------------------------------------------------------------------
def ambient_occlusion(scene: Scene | RayScene, points: np.ndarray, normals: np.ndarray, *,
                      radius: float, rays: int = DEFAULT_RAYS, falloff: str = "none",
                      seed: int = 0, offset: float = DEFAULT_OFFSET,
                      geometric_normals: np.ndarray | None = None,
                      threads: int | None = None, progress: bool | None = False,
                      batch_rays: int = DEFAULT_BATCH_RAYS) -> np.ndarray:
    """Reference AO at arbitrary surface points: (P,) float64.

    ``normals`` are the shading normals (the hemisphere's axis); origins are
    lifted along ``geometric_normals`` (default: ``normals``). Point ``i``'s
    estimate uses rotation ``i`` of ``seed``, so repeating one point P times
    gives P independent estimates (what the validation tests use to measure
    the estimator's variance).
    """
    settings = AOSettings(radius=radius, rays=rays, falloff=falloff, seed=seed, offset=offset)
    rs = scene if isinstance(scene, RayScene) else RayScene(scene)
    integrator = AOIntegrator(rs, settings, batch_rays)
    return integrator.integrate(integrator.prepare(points, normals, geometric_normals),
                                threads=threads, progress=progress)


# -- images ------------------------------------------------------------------------
@dataclass
class BakeResult:
    """A reference image and how it was obtained."""

    ao: np.ndarray             # (H, W) float32, NaN where no geometry
    settings: AOSettings
    camera: Camera
    key: str                   # cache key fields' hash
    cached: bool               # read from the cache, no rays cast
    seconds: float             # wall time of this call
    rays_cast: int             # AO rays cast by this call (0 on a cache hit)
    cache_path: str = ""       # the cache entry, "" if not cached
    cache_error: str = ""      # why the result could not be cached, "" if it was
    info: dict = field(default_factory=dict)

    @property
    def mask(self) -> np.ndarray:
        return np.isfinite(self.ao)

    @property
    def size(self) -> tuple[int, int]:
        return self.ao.shape[1], self.ao.shape[0]


def reference_fields(scene: Scene, camera: Camera, size: tuple[int, int],
                     settings: AOSettings, robust: bool = True) -> dict:
    """Everything a reference image depends on: the cache key's fields."""
    cam = asdict(camera)
    return {"kind": "reference-ao", "reference_version": REFERENCE_VERSION,
            "sampler": SAMPLER_VERSION, "geometry": scene_digest(scene),
            "camera": {k: [repr(float(x)) for x in v] if isinstance(v, tuple) else repr(float(v))
                       for k, v in cam.items()},
            "size": [int(size[0]), int(size[1])], "robust": bool(robust),
            **settings.key_fields()}


def _check_size(size: tuple[int, int]) -> None:
    w, h = size
    if w < 1 or h < 1 or w * h > 1 << 28:
        raise UsageError(f"image size must be at least 1x1 and at most 2^28 pixels, got {w}x{h}")


#: Peak bytes of a bake per pixel (primary hits, points, normals, frames,
#: results; measured: about 200 at 800x600 to 1600x1200), per ray of the
#: direction table while it is built, and per ray of a thread's batch.
BYTES_PER_PIXEL = 256
BYTES_PER_TABLE_RAY = 64
BYTES_PER_BATCH_RAY = 48


def bake_bytes(width: int, height: int, rays: int, threads: int | None = None,
               batch_rays: int = DEFAULT_BATCH_RAYS) -> int:
    """About the most memory a bake of this size and ray count takes."""
    t = threads or default_threads()
    return (BYTES_PER_PIXEL * width * height + BYTES_PER_TABLE_RAY * rays
            + BYTES_PER_BATCH_RAY * t * max(batch_rays, rays))


def check_bake_memory(width: int, height: int, rays: int, threads: int | None = None,
                      batch_rays: int = DEFAULT_BATCH_RAYS) -> None:
    """A UsageError, before anything is allocated, for a bake that cannot fit."""
    from compositor.memory import check_fits
    check_fits(bake_bytes(width, height, rays, threads, batch_rays),
               f"the reference at {width}x{height} with {rays} rays per pixel")


def bake_reference(scene: Scene, size: tuple[int, int], radius: float,
                   rays: int = DEFAULT_RAYS, *, camera: Camera | None = None,
                   falloff: str = "none", seed: int = 0, offset: float = DEFAULT_OFFSET,
                   threads: int | None = None, progress: bool | None = None,
                   cache: ArrayCache | bool | None = True, robust: bool = True,
                   batch_rays: int = DEFAULT_BATCH_RAYS) -> BakeResult:
    """The reference AO image of ``scene`` seen by ``camera`` (default: the scene's).

    ``size`` is (width, height). ``cache=True`` uses the project cache (none
    when ``COMPOSITOR_CACHE_DIR=off``), ``False``/``None`` none, an
    :class:`ArrayCache` that one.
    """
    start = time.perf_counter()
    width, height = int(size[0]), int(size[1])
    _check_size((width, height))
    camera = camera if camera is not None else scene.camera
    settings = AOSettings(radius=radius, rays=rays, falloff=falloff, seed=seed, offset=offset)
    store = ArrayCache.default() if cache is True else (cache or None)
    fields = reference_fields(scene, camera, (width, height), settings, robust)
    key = fields_key(fields)
    if store is not None:
        found = store.load(fields, shape=(height, width), dtype=np.float32)
        if found is not None:
            array, meta = found
            return BakeResult(array, settings, camera, key, True,
                              time.perf_counter() - start, 0,
                              str(store.paths(key)[0]), info=meta.get("info", {}))
    check_bake_memory(width, height, settings.rays, threads, batch_rays)
    rs = RayScene(scene, robust=robust)
    band = bake_band(rs, camera, (width, height), settings, threads=threads,
                     progress=progress, batch_rays=batch_rays)
    return world_result(band, settings, camera, fields, store, start, scene)


def world_result(band: "Band", settings: AOSettings, camera: Camera, fields: dict,
                 store: ArrayCache | None, start: float, scene: Scene) -> BakeResult:
    """The :class:`BakeResult` of a finished bake (``band``: the whole image,
    baked here or assembled from tiles), stored in ``store``."""
    seconds = time.perf_counter() - start
    info = {"scene": scene.name, "source": scene.source, "seconds": seconds,
            "pixels": band.pixels, "rays_cast": band.pixels * settings.rays,
            "triangles": scene.triangle_count, "offset": band.offset}
    path, error = "", ""
    if store is not None:
        written = store.store(fields, band.ao, {"info": info})
        path, error = (str(written), "") if written else ("", store.last_error or "")
    return BakeResult(band.ao, settings, camera, fields_key(fields), False, seconds,
                      band.pixels * settings.rays, path, error, info)


@dataclass
class Band:
    """A tile of a reference image: rows ``y0 .. y1 - 1``, every column."""

    rows: tuple[int, int]
    ao: np.ndarray               # (y1 - y0, W) float32, NaN where no geometry
    pixels: int                  # pixels with geometry
    offset: float                # the origin lift used, world units
    #: (min, max) of the per-pixel radii (a screen-space radius), None without.
    radius_range: tuple[float, float] | None = None


def bake_band(rs: RayScene, camera: Camera, size: tuple[int, int], settings: AOSettings,
              rows: tuple[int, int] | None = None, *,
              radius_of: Callable[[np.ndarray], np.ndarray] | None = None,
              threads: int | None = None, progress: bool | None = False,
              batch_rays: int = DEFAULT_BATCH_RAYS, desc: str = "reference AO") -> Band:
    """Reference AO of rows ``rows`` (default: all) of the ``size`` image.

    Every pixel's value depends only on the scene, camera, size, settings and
    the pixel itself (its primary hit and its randomisation, indexed by the
    pixel), so tiles baked anywhere, in any order, assemble into the
    whole-image bake bit for bit. ``radius_of`` maps the pixels' view depths
    to a radius each (a screen-space radius); ``settings.radius`` is then
    unused.
    """
    width, height = int(size[0]), int(size[1])
    y0, y1 = (0, height) if rows is None else (int(rows[0]), int(rows[1]))
    prim = primary_hits(rs, camera, width, height, (y0, y1))
    integrator = AOIntegrator(rs, settings, batch_rays)
    job = integrator.prepare(prim.position, prim.normal, prim.geometric_normal, prim.view_dir,
                             indices=prim.pixel)
    radius_range = None
    if radius_of is not None:
        radii = np.asarray(radius_of(prim.depth), dtype=np.float64)
        job.radii = np.minimum(radii, float(np.finfo(np.float32).max)).astype(np.float32)
        if prim.count:
            radius_range = (float(radii.min()), float(radii.max()))
    values = integrator.integrate(job, threads=threads, progress=progress, desc=desc)
    ao = np.full((y1 - y0) * width, np.nan, dtype=np.float32)
    ao[prim.pixel - y0 * width] = values
    return Band((y0, y1), ao.reshape(y1 - y0, width), int(prim.count), job.offset,
                radius_range)
