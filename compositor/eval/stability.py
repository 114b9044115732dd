"""The numerical-stability sweep: every technique x filter on every extreme case.

For each :class:`~compositor.eval.stability_cases.Case` and each SSAO chain
it applies to, one frame is rendered through the real render graph and the
output (RGB of the output texture, every pixel, background included) is
checked:

* ``nan``, ``inf``: non-finite values -- must be 0;
* ``out_of_range``: values outside [0, 1] -- must be 0;
* ``error``: where a reference is defined, the RMSE (linear, pixels with
  geometry) against the ray-traced reference baked for the same scene,
  camera, size and radius (:mod:`compositor.eval.radius`); for a comparison
  case, the largest absolute difference from the case it compares with.

**Bounded error.** A case passes when its error is at most its ``bound``::

    bound = max(trivial, baseline, noise) + ERROR_MARGIN

* ``trivial``: the RMSE of the constant image 1 (no occlusion found at all)
  against the same reference. At an extreme a technique may lose what it
  can resolve -- a radius below a pixel finds nothing, a radius of 1e4
  units sees only what is on screen -- and degrade towards "no occlusion":
  the graceful failure.
* ``baseline``: the same chain's error on the case's baseline, the moderate
  member of its group (``nominal``, the Cornell box with the sample's
  defaults, for most; a plane seen face on for the grazing planes; a depth
  step of 1:10 for the larger steps; the sample's screen-space radius 0.06
  for the other screen-space radii): a technique's own bias (Crytek's halo,
  UnsharpMask's drop shadow behind silhouettes) is not instability; only
  error *growth* beyond it at the extreme is.
* ``noise``: for a case that asks for ``n`` samples, ``1 / (2 sqrt n)``, the
  standard deviation of a binary estimator of ``n`` samples at ``p = 1/2``:
  the Monte Carlo noise an unfiltered estimator is allowed (1 sample: 0.5).

What fails is an error beyond all three: occlusion invented where there is
none (self-occlusion on a grazing plane, a float16 G-buffer's depth noise
read as creases, a black frame from an overflow). Where the reference is all
open (planes, tiny radii) the trivial error is 0. The moderate cases have
``nominal`` as their baseline, ``nominal`` itself none (``trivial +
ERROR_MARGIN``), as have the sphere in the void and the empty scene. Comparison cases
(Crytek's iterative against closed-form lengths) have their own tolerance;
viewports smaller than the 4x4 tile report their error unbounded (no
screen-space kernel has anything to resolve there: they test addressing).

**Chains with a history.** A chain that keeps a surface from frame to frame
(one it reads before writing it: SSAO/Post/Temporal's accumulation) runs
:data:`TEMPORAL_FRAMES` frames on each case, its graph compiled afresh per
case so that no case inherits another's history: the case's camera (no
history), the same camera again (a still frame 2), the camera moved
sideways by a tenth of the view (:func:`moved_camera`: reprojection,
disocclusion) and back to the case's camera (the history reprojected
twice). NaN, Inf and out-of-range values are counted over every frame's
output, and non-finite values in the history surfaces after every frame
(``history``, which must be 0 too: a NaN written into a history stays there
for every later frame, even where this frame's output hides it); the error is
the last frame's, against the case's reference.

The table of errors across a group (radius 1e-4 .. 1e4, say) is what makes
error growth at the extremes visible; :func:`format_table` prints it.
"""
from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field, replace
from typing import TYPE_CHECKING, Any, Callable, Sequence

import numpy as np

from compositor.errors import CompositorError, UsageError
from compositor.eval.radius import bake_matching_reference
from compositor.eval.stability_cases import Case, SweptChain, scene_builders
from compositor.eval.stability_scenes import wide_camera
from compositor.scene.camera import Camera
from compositor.scene.model import Scene

if TYPE_CHECKING:
    from compositor.api import Resources
    from compositor.eval.cluster import Runner
    from compositor.eval.evaluate import Target
    from compositor.eval.worker import ResourceSpec
    from compositor.frontend.chain import ChainLike
    from compositor.graph.model import RenderGraph

#: How far above "no occlusion at all" a case's RMSE may go (see the module docstring).
ERROR_MARGIN = 0.1
QUICK_SIZE = (64, 48)
FULL_SIZE = (160, 120)
QUICK_RAYS = 64
FULL_RAYS = 256
#: The reference of the GL-maximum viewports is noisier (fewer rays): it has
#: up to 2^28 pixels.
MAX_VIEWPORT_RAYS = 16
#: Texture memory the GL-maximum viewport cases may use (bytes): quick sweep
#: and full sweep. The full sweep's can be raised (``--max-bytes``) up to
#: what the machine holds; :func:`max_viewport` says what 2^14 x 2^14 needs.
QUICK_MAX_BYTES = 48 << 20
FULL_MAX_BYTES = 2 << 30
#: Host memory per pixel besides the textures. Measured at 16384x256 (peak
#: RSS): rendering and reading back the heaviest chain 136 B/px in all (its
#: textures 72, the float32 read-back 16, the rest copies); baking its
#: reference 240 B/px (primary hits in float64, lifted origins, frames,
#: the bake's batch buffers). So 64 for the host side of rendering and
#: metrics and 256 for the reference.
HOST_BYTES_PER_PIXEL = 64 + 256
#: Frames a chain with a history runs per case (the module docstring says which).
TEMPORAL_FRAMES = 4
#: How far the moved frame's camera goes sideways: this fraction of the
#: view's height at the target (at most this fraction of the distance to it,
#: for the widest fields of view).
MOVE_FRACTION = 0.1


@dataclass
class StabilityRecord:
    technique: str
    filter: str
    case: str
    group: str
    nan: int
    inf: int
    out_of_range: int
    error: float | None          # RMSE against the reference, or the comparison's max |diff|
    bound: float | None          # the error's limit
    passed: bool
    size: tuple[int, int]
    reference: str = ""          # "ray-traced", "compare: CASE", "" (none)
    note: str = ""
    trivial: float | None = None  # RMSE of the constant 1 (no occlusion) image
    frames: int = 1              # frames rendered (a chain with a history: TEMPORAL_FRAMES)
    history: int = 0             # non-finite values in its history surfaces, every frame

    def to_json(self) -> dict[str, Any]:
        d = asdict(self)
        d["size"] = list(self.size)
        for k in ("error", "bound", "trivial"):
            v = d[k]
            d[k] = None if v is None or not math.isfinite(v) else float(v)
        return d


@dataclass
class ViewportInfo:
    """How the GL-maximum viewport cases were sized."""

    max_texture_size: int
    bytes_per_pixel: float        # textures of the heaviest chain + host copies
    full_square_bytes: int        # what max x max would need
    budget_bytes: int
    available_bytes: int | None   # MemAvailable of the machine, if known
    wide: tuple[int, int]
    tall: tuple[int, int]

    def describe(self) -> str:
        gib = 1 << 30
        avail = (f", {self.available_bytes / gib:.1f} GiB available"
                 if self.available_bytes else "")
        return (f"GL_MAX_TEXTURE_SIZE {self.max_texture_size}: a {self.max_texture_size}^2 "
                f"viewport needs about {self.full_square_bytes / gib:.1f} GiB "
                f"({self.bytes_per_pixel:.0f} B/px for the heaviest chain{avail}); "
                f"budget {self.budget_bytes / (1 << 20):.0f} MiB: "
                f"{self.wide[0]}x{self.wide[1]} and {self.tall[0]}x{self.tall[1]}")


def available_memory() -> int | None:
    """MemAvailable from /proc/meminfo (bytes), None where unknown."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def bytes_per_pixel(res: "Resources", chains: Sequence["ChainLike"]) -> float:
    """GPU texture bytes per viewport pixel of the heaviest of ``chains`` (the
    graph's allocation after culling and sharing, output included) plus
    :data:`HOST_BYTES_PER_PIXEL`."""
    probe = (64, 64)
    worst = 0.0
    for chain in chains:
        plan = res.plan(chain, probe)
        out = plan.output.surfaces[0].desc.nbytes       # allocated_bytes() leaves it out
        worst = max(worst, (plan.allocated_bytes() + out) / (probe[0] * probe[1]))
    return worst + HOST_BYTES_PER_PIXEL


def max_viewport(res: "Resources", chains: Sequence["ChainLike"], budget_bytes: int
                 ) -> ViewportInfo:
    """The GL-maximum viewports that fit ``budget_bytes`` (and half the free memory)."""
    limit = int(res.context.limits.max_texture_size)
    bpp = bytes_per_pixel(res, chains)
    avail = available_memory()
    budget = int(budget_bytes)
    if avail is not None:
        budget = min(budget, avail // 2)
    other = int(max(1, min(limit, budget // (limit * bpp))))
    return ViewportInfo(limit, bpp, int(limit * limit * bpp), budget, avail,
                        (limit, other), (other, limit))


@dataclass
class SweepSettings:
    size: tuple[int, int] = QUICK_SIZE
    rays: int = QUICK_RAYS
    max_bytes: int = QUICK_MAX_BYTES
    margin: float = ERROR_MARGIN
    seed: int = 0
    cache: bool = True

    @classmethod
    def quick(cls) -> "SweepSettings":
        return cls()

    @classmethod
    def full(cls) -> "SweepSettings":
        return cls(size=FULL_SIZE, rays=FULL_RAYS, max_bytes=FULL_MAX_BYTES)


@dataclass
class SweepResult:
    records: list[StabilityRecord]
    viewport: ViewportInfo | None
    seconds: float
    skipped: list[str] = field(default_factory=list)

    @property
    def failed(self) -> list[StabilityRecord]:
        return [r for r in self.records if not r.passed]


def count_bad(image: np.ndarray) -> tuple[int, int, int]:
    """(NaN, Inf, finite values outside [0, 1]) of an H x W x C output's RGB."""
    a = np.asarray(image)
    rgb = a[..., :3] if a.ndim == 3 else a
    nan = int(np.isnan(rgb).sum())
    inf = int(np.isinf(rgb).sum())
    with np.errstate(invalid="ignore"):
        oor = int(((rgb < 0.0) | (rgb > 1.0)).sum()) - inf
    return nan, inf, oor


def masked_rmse(ao: np.ndarray, reference: np.ndarray) -> float | None:
    """RMSE over the reference's finite pixels (None when it has none); a
    non-finite result pixel scores as the worst value, as the metrics do."""
    from compositor.eval.metrics import prepare, rmse

    if not np.isfinite(reference).any():
        return None
    return rmse(prepare(ao, reference, None, "linear"))


def _variant_transform(key: str):
    from compositor.eval import variants

    if key == "float16":
        return variants.float16_gbuffer
    if key.startswith("crease-rings-"):
        return variants.crease_rings(int(key.rsplit("-", 1)[1]))
    raise UsageError(f"unknown script variant '{key}'")


@dataclass
class Measured:
    """One chain's output on one case, before it is judged (what a task returns)."""

    technique: str
    filter: str
    nan: int = 0
    inf: int = 0
    out_of_range: int = 0
    error: float | None = None       # RMSE against the case's reference
    ao: np.ndarray | None = None     # kept only for the cases others compare with
    failure: str = ""                # the chain did not build or render
    frames: int = 1
    history: int = 0


@dataclass
class CaseMeasure:
    """Every applicable chain of one case, and the case's trivial error."""

    case: str
    size: tuple[int, int]
    trivial: float | None
    chains: list[Measured]


#: This process's scenes (deterministic builds, kept across sweeps) and, on
#: a worker, the references of the cases it ran (several cases share one).
_SCENES: dict[str, Scene] = {}
_WORKER_REFERENCES: dict[tuple, np.ndarray] = {}
#: References above this size are not kept on a worker (the GL-maximum viewports').
_KEEP_REFERENCE_BYTES = 16 << 20


def case_scene(case: Case, size: tuple[int, int]) -> Scene:
    """The case's scene (built once per process) with the case's camera."""
    scene = _SCENES.get(case.scene)
    if scene is None:
        builders = scene_builders()
        if case.scene not in builders:
            raise UsageError(f"case '{case.name}': unknown scene '{case.scene}'")
        scene = _SCENES[case.scene] = builders[case.scene]()
    if isinstance(case.size, str) and size[0] > size[1]:
        scene = replace(scene, camera=wide_camera(scene.camera, size,
                                                  reference_aspect=4.0 / 3.0))
    return scene


def case_reference(case: Case, scene: Scene, size: tuple[int, int], settings: SweepSettings,
                   memo: dict[tuple, np.ndarray]) -> np.ndarray | None:
    """The case's reference, baked once per ``memo`` (cases share them)."""
    if not case.reference:
        return None
    rays = MAX_VIEWPORT_RAYS if isinstance(case.size, str) else settings.rays
    rkey = (case.scene, size, case.radius, rays, scene.camera, settings.seed)
    ref = memo.get(rkey)
    if ref is None:
        ref = bake_matching_reference(scene, size, case.radius, rays, seed=settings.seed,
                                      progress=False, cache=settings.cache).ao
        if memo is not _WORKER_REFERENCES or ref.nbytes <= _KEEP_REFERENCE_BYTES:
            if memo is _WORKER_REFERENCES and len(memo) >= 32:
                memo.clear()
            memo[rkey] = ref
    return ref


def measure_case(res: "Resources", case: Case, targets: Sequence["Target"], size: tuple[int, int],
                 settings: SweepSettings, keep_images: bool,
                 references: dict[tuple, np.ndarray]) -> CaseMeasure:
    """Render every chain ``case`` applies to on ``res`` (the case's variant of
    the scripts) and measure its output; ``keep_images`` for a case that
    others compare with; ``references`` the bakes kept between cases."""
    scene = case_scene(case, size)
    ref = case_reference(case, scene, size, settings, references)
    trivial = masked_rmse(np.ones(size[::-1], np.float32), ref) if ref is not None else None
    chains = []
    for t in targets:
        m = _measure_one(res, case, t, scene, size, ref, keep_images)
        if m is not None:
            chains.append(m)
    return CaseMeasure(case.name, size, trivial, chains)


def measure_task(spec: "ResourceSpec", case: Case, targets: Sequence["Target"],
                 size: tuple[int, int], settings: SweepSettings, keep_images: bool
                 ) -> CaseMeasure:
    """:func:`measure_case` on a worker (its scripts and variants opened once)."""
    from compositor.eval import worker
    from compositor.eval.variants import variant_resources

    res = worker.variant(spec, case.variant,
                         lambda base: variant_resources(base, _variant_transform(case.variant)))
    return measure_case(res, case, targets, size, settings, keep_images, _WORKER_REFERENCES)


def run_sweep(res: "Resources", cases: Sequence[Case], techniques: Sequence[str],
              filters: Sequence[str], settings: SweepSettings | None = None,
              log: Callable[[str], None] | None = None, runner: "Runner | None" = None,
              spec: "ResourceSpec | None" = None, progress: bool | None = False,
              chains: Sequence[SweptChain] = ()) -> SweepResult:
    """Render every applicable (case, technique, filter) and each of ``chains``
    on every case it applies to, and check it.

    ``runner`` (:mod:`compositor.eval.cluster`, default in-process) runs one
    task per case (:func:`measure_task`, opening the scripts of ``spec``, a
    :class:`~compositor.eval.worker.ResourceSpec`); the records are then
    judged here, in case order, so they are the same wherever cases ran.
    """
    from compositor.eval.evaluate import Target, sample_targets
    from compositor.eval.variants import variant_resources

    settings = settings or SweepSettings.quick()
    start = time.perf_counter()
    targets = sample_targets(res.catalog, list(techniques), list(filters))
    targets += [Target(c.label, "", c.chain, settings=c.params) for c in chains]
    compared = {c.compare_to for c in cases if c.compare_to}
    missing = [c.name for c in cases if c.baseline and c.baseline not in
               [d.name for d in cases[:list(cases).index(c)]]]
    if missing:
        raise UsageError(f"case '{missing[0]}' needs its baseline case to run before it "
                         f"(use compositor.eval.stability_cases.select)")
    for case in cases:
        if case.scene not in scene_builders():
            raise UsageError(f"case '{case.name}': unknown scene '{case.scene}'")
    viewport: ViewportInfo | None = None
    if any(isinstance(c.size, str) for c in cases):
        viewport = max_viewport(res, [t.chain for t in targets], settings.max_bytes)
        if log:
            log(viewport.describe())
    sizes = [_size_of(case, settings, viewport) for case in cases]
    judge = _Judge(cases, settings, compared, log)
    if runner is None or not runner.distributed:
        variants: dict[str, "Resources"] = {"": res}
        references: dict[tuple, np.ndarray] = {}
        try:
            for case, size in zip(cases, sizes):
                vres = variants.get(case.variant)
                if vres is None:
                    vres = variants[case.variant] = variant_resources(
                        res, _variant_transform(case.variant))
                judge.add(case, measure_case(vres, case, targets, size, settings,
                                             _keeps(case, compared), references))
        finally:
            for key, v in variants.items():
                if key:
                    v.release()
    else:
        measured = runner.map(measure_task, [(spec, case, targets, size, settings,
                                              _keeps(case, compared))
                                             for case, size in zip(cases, sizes)],
                              desc="stability cases", progress=progress)
        for case, m in zip(cases, measured):
            judge.add(case, m)
    return SweepResult(judge.records, viewport, time.perf_counter() - start)


def _keeps(case: Case, compared: set[str]) -> bool:
    """Whether a case's images are needed: others compare with it, or it compares."""
    return case.name in compared or bool(case.compare_to)


class _Judge:
    """Turns each case's measurements into records, in case order: a case's
    bound needs its baseline case's errors, a comparison case the images of
    the case it compares with."""

    def __init__(self, cases: Sequence[Case], settings: SweepSettings, compared: set[str],
                 log: Callable[[str], None] | None) -> None:
        self.settings = settings
        self.compared = compared
        self.baseline_cases = {c.baseline for c in cases if c.baseline}
        self.baselines: dict[tuple[str, str, str], float] = {}
        self.kept: dict[tuple[str, str, str], np.ndarray] = {}
        self.records: list[StabilityRecord] = []
        self.log = log

    def add(self, case: Case, m: CaseMeasure) -> None:
        n_before = len(self.records)
        for ch in m.chains:
            allowance = _allowance(case, m.trivial, self.baselines.get(
                (case.baseline, ch.technique, ch.filter)))
            rec = _judge_one(case, ch, m.size, allowance, self.settings, self.kept,
                             self.compared)
            rec.trivial = m.trivial if rec.reference == "ray-traced" else None
            self.records.append(rec)
            if rec.error is not None and case.name in self.baseline_cases:
                self.baselines[(case.name, ch.technique, ch.filter)] = rec.error
        if self.log:
            done = self.records[n_before:]
            bad = sum(1 for r in done if not r.passed)
            worst = max((r.error for r in done if r.error is not None), default=None)
            self.log(f"{case.name}: {len(done)} chains at {m.size[0]}x{m.size[1]}"
                     + (f", worst error {worst:.4f}" if worst is not None else "")
                     + (f", {bad} FAILED" if bad else ""))


def _allowance(case: Case, trivial: float | None, baseline: float | None) -> float | None:
    """max(trivial, baseline, noise): what a case's error may reach before the margin."""
    if trivial is None:
        return None
    parts = [trivial]
    if case.baseline and baseline is not None:
        parts.append(baseline)
    if case.samples:
        parts.append(0.5 / math.sqrt(case.samples))
    return max(parts)


def _size_of(case: Case, settings: SweepSettings, viewport: ViewportInfo | None
             ) -> tuple[int, int]:
    if case.size is None:
        return settings.size
    if isinstance(case.size, str):
        assert viewport is not None
        return viewport.wide if case.size == "max-wide" else viewport.tall
    return case.size


def _measure_one(res: "Resources", case: Case, target: "Target", scene: Scene,
                 size: tuple[int, int], ref: np.ndarray | None, keep_image: bool
                 ) -> Measured | None:
    import moderngl

    if case.only and target.technique not in case.only:
        return None
    nan = inf = oor = history_bad = 0
    try:
        with res.compile(target.chain, size, timing="off") as graph:
            known = set(graph.params)
            if not case.applies(target.technique, known):
                return None
            for name, value in target.settings:
                graph.set_param(name, value)
            for name, value in case.radius.technique_params().items():
                if name in known:
                    graph.set_param(name, value)
            for name, value in case.params:
                if name in known:
                    graph.set_param(name, float(value))
            history = history_textures(graph.plan)
            cameras = frame_cameras(scene.camera) if history else [scene.camera]
            for camera in cameras:
                frame = graph.render(scene, camera)
                image = np.array(frame.image, dtype=np.float32)
                bad = count_bad(image)
                nan, inf, oor = nan + bad[0], inf + bad[1], oor + bad[2]
                history_bad += history_nonfinite(frame, history)
    except (CompositorError, moderngl.Error) as exc:
        return Measured(target.technique, target.filter, failure=f"{type(exc).__name__}: {exc}")
    ao = image[..., 0] if image.ndim == 3 else image
    error = masked_rmse(ao, ref) if ref is not None and not case.compare_to else None
    return Measured(target.technique, target.filter, nan, inf, oor, error,
                    np.ascontiguousarray(ao) if keep_image else None,
                    frames=len(cameras), history=history_bad)


def history_textures(plan: "RenderGraph") -> list[str]:
    """The textures of ``plan`` whose content one frame leaves to the next
    (read before they are written): a chain's history."""
    from compositor.graph.model import Persistence

    keys = [s.texture.key for s in plan.surfaces
            if s.persistence is Persistence.READ_BEFORE_WRITE and not s.is_depth]
    return list(dict.fromkeys(keys))


def history_nonfinite(frame: Any, keys: Sequence[str]) -> int:
    """NaN and Inf values in the textures ``keys`` of ``frame`` (every channel)."""
    return sum(int((~np.isfinite(frame.texture(k))).sum()) for k in keys)


def moved_camera(camera: Camera, fraction: float = MOVE_FRACTION) -> Camera:
    """``camera`` moved sideways, same orientation, by ``fraction`` of the
    view's height at its target (at most ``fraction`` of the distance to it)."""
    right, _, _ = camera.basis()
    dist = float(np.linalg.norm(np.subtract(camera.target, camera.position)))
    height = 2.0 * dist * math.tan(math.radians(camera.fovy) / 2.0)
    shift = np.asarray(right, dtype=np.float64) * fraction * min(height, dist)
    return camera.with_(position=tuple(np.add(camera.position, shift)),
                        target=tuple(np.add(camera.target, shift)))


def frame_cameras(camera: Camera) -> list[Camera]:
    """The cameras of a chain with a history, frame by frame (TEMPORAL_FRAMES)."""
    moved = moved_camera(camera)
    return [camera, camera, moved, camera]


def _judge_one(case: Case, m: Measured, size: tuple[int, int], allowance: float | None,
               settings: SweepSettings, kept: dict, compared: set[str]) -> StabilityRecord:
    key = (case.name, m.technique, m.filter)

    def record(nan=0, inf=0, oor=0, error=None, bound=None, passed=True, note="",
               reference="") -> StabilityRecord:
        return StabilityRecord(m.technique, m.filter, case.name, case.group,
                               nan, inf, oor, error, bound, passed and m.history == 0, size,
                               reference, note, frames=m.frames, history=m.history)

    if m.failure:
        return record(passed=False, note=m.failure)
    nan, inf, oor = m.nan, m.inf, m.out_of_range
    if case.name in compared and m.ao is not None:
        kept[key] = m.ao
    error = bound = None
    reference = ""
    passed = nan == 0 and inf == 0 and oor == 0
    note = ""
    if case.compare_to:
        other = kept.get((case.compare_to, m.technique, m.filter))
        reference = f"compare: {case.compare_to}"
        if other is None:
            return record(nan, inf, oor, passed=False, reference=reference,
                          note=f"no image of '{case.compare_to}' to compare with")
        with np.errstate(invalid="ignore"):
            d = np.abs(m.ao.astype(np.float64) - other)
        finite = np.isfinite(d)
        error = float(d[finite].max()) if finite.all() else math.inf
        mean = float(d[finite].mean()) if finite.any() else math.inf
        bound = case.tolerance
        note = f"mean |diff| {mean:.2e}"
        if case.mean_tolerance is not None:
            passed = passed and mean <= case.mean_tolerance
            note += f" (limit {case.mean_tolerance:g})"
    elif case.reference:
        reference = "ray-traced"
        error = m.error
        if error is not None and allowance is not None and case.bounded:
            bound = allowance + settings.margin
        elif not case.bounded:
            note = "error not bounded (viewport smaller than a tile)"
    if error is not None and bound is not None:
        passed = passed and error <= bound
    return record(nan, inf, oor, error, bound, passed, note, reference)


# --------------------------------------------------------------------------
# output
# --------------------------------------------------------------------------

def _num(v: float | None, digits: int = 4) -> str:
    if v is None:
        return "-"
    if not math.isfinite(v):
        return str(v)
    return f"{v:.{digits}f}" if abs(v) >= 10 ** -digits or v == 0 else f"{v:.1e}"


def format_table(records: Sequence[StabilityRecord]) -> str:
    """One line per record, grouped by case, for people."""
    # a chain's records name the chain in the technique column, and no filter
    tw = max([14] + [len(r.technique) for r in records if not r.filter])
    head = (f"{'case':<36} {'technique':<{tw}} {'filter':<21} {'nan':>4} {'inf':>4} "
            f"{'oor':>4} {'error':>8} {'bound':>7}  ok")
    lines = [head, "-" * len(head)]
    for r in records:
        extra = [r.note] if r.note else []
        if r.frames > 1:
            extra.append(f"{r.frames} frames, {r.history} non-finite in history")
        lines.append(f"{r.case:<36} {r.technique:<{tw}} {r.filter:<21} {r.nan:>4} {r.inf:>4} "
                     f"{r.out_of_range:>4} {_num(r.error):>8} {_num(r.bound, 3):>7}  "
                     f"{'ok' if r.passed else 'FAIL'}" + "".join(f"  {e}" for e in extra))
    return "\n".join(lines)


def markdown_summary(result: SweepResult, cases: Sequence[Case]) -> str:
    """Per case: chains, NaN/Inf/out-of-range totals, error range, bound, failures."""
    by_case: dict[str, list[StabilityRecord]] = {}
    for r in result.records:
        by_case.setdefault(r.case, []).append(r)
    lines = ["| case | what | chains | NaN | Inf | out of [0,1] | error (min..max) | bound "
             "| failed |", "|---|---|---:|---:|---:|---:|---|---:|---:|"]
    for c in cases:
        rs = by_case.get(c.name, [])
        if not rs:
            continue
        errs = [r.error for r in rs if r.error is not None]
        bounds = [r.bound for r in rs if r.bound is not None]
        err = f"{_num(min(errs))}..{_num(max(errs))}" if errs else "-"
        lines.append(f"| {c.name} | {c.what} | {len(rs)} | {sum(r.nan for r in rs)} | "
                     f"{sum(r.inf for r in rs)} | {sum(r.out_of_range for r in rs)} | {err} | "
                     f"{_num(min(bounds), 3) if bounds else '-'} | "
                     f"{sum(1 for r in rs if not r.passed)} |")
    return "\n".join(lines)
