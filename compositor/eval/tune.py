"""``--tune``: a small search over a technique's parameters, minimising MSE against the reference.

As XeGTAO's auto-tune does, the objective is the mean squared error of the
chain's output against the ray-traced reference over the pixels with
geometry (:func:`compositor.eval.evaluate.tune_objective`), and the search
moves the technique's *shape* parameters only: sample counts would trade time
for error (the search would always take the most), and the radius must stay
the reference's for the comparison to mean anything (it is tuned only when a
technique has nothing else, e.g. Volumetric, and then said to be a
calibration of the radius, not the same ``r``).

Search: a bounded compass (coordinate pattern) search in parameter space
normalised to [0, 1] by the OGRE sample's slider ranges as the materials
declare them (:func:`compositor.ssao.choices.sample_specs`): from the script's defaults, try
each coordinate a step up and down, move to any improvement, halve the step
when no move improves, stop at ``min_step`` or after ``budget`` renders.
Deterministic (the renders are: fixed noise textures), derivative free, and
it copes with the piecewise-flat objectives that sample counts and clamps
give, where Nelder-Mead's simplex tends to collapse. Every render is cached
by its parameter values, so revisits cost nothing.
"""
from __future__ import annotations

import math
import statistics
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, Callable, Sequence

import numpy as np

from compositor.errors import UsageError
from compositor.eval.radius import RADIUS_PARAMS, WORLD_LENGTH

if TYPE_CHECKING:
    from compositor.api import Resources
    from compositor.eval.radius import RadiusSpec
    from compositor.scene.model import Scene

DEFAULT_BUDGET = 60
DEFAULT_STEP = 0.25
MIN_STEP = 1.0 / 64.0
#: Parameters never tuned by default: the radius (the reference's) and counts (time).
NOT_TUNED = frozenset(RADIUS_PARAMS) | {"cSampleCount", "cNumDirections", "cNumSteps",
                                        "cSliceCount", "cStepsPerSide",
                                        "cIterativeScaling"}


@dataclass(frozen=True)
class Axis:
    """One tuned parameter: the uniform, its slider range, and how slider units map."""

    uniform: str
    lo: float
    hi: float
    scale: float = 1.0          # uniform value = slider value * scale
    label: str = ""

    def to_uniform(self, u: float) -> float:
        """Normalised coordinate in [0, 1] -> uniform value."""
        return (self.lo + (self.hi - self.lo) * min(max(u, 0.0), 1.0)) * self.scale

    def from_uniform(self, value: float) -> float:
        """Uniform value -> normalised coordinate (clipped to [0, 1])."""
        if self.hi == self.lo:
            return 0.0
        return min(max((value / self.scale - self.lo) / (self.hi - self.lo), 0.0), 1.0)


def tuning_axes(technique: str, defaults: dict[str, Any],
                names: Sequence[str] | None = None,
                specs: "dict[str, Any] | None" = None) -> tuple[list[Axis], list[str]]:
    """(axes, notes) for ``technique`` with the chain's parameter ``defaults``.

    ``names`` None: the OGRE sample's sliders of ``technique`` less
    :data:`NOT_TUNED` (the sample length when that leaves nothing). Otherwise
    the uniforms named, each with the range its script declares if it has one
    (``specs``: :func:`compositor.ssao.choices.sample_specs`), else a range
    guessed from its default (:func:`compositor.defs.slider.spec_for`).
    """
    from compositor.defs.slider import spec_for
    from compositor.ssao.choices import PARAMS

    specs = specs or {}
    notes: list[str] = []
    if names is None:
        chosen = [p.uniform for p in PARAMS
                  if technique in p.used_by and p.uniform not in NOT_TUNED
                  and p.uniform in defaults
                  and (p.uniform not in specs or specs[p.uniform].kind == "float")]
        if not chosen and WORLD_LENGTH in defaults:
            chosen = [WORLD_LENGTH]
            notes.append(f"{technique} has no parameter but its sample length: tuning "
                         f"{WORLD_LENGTH}, a calibration of its radius against the "
                         f"reference's (the tuned r differs from the reference's r)")
        if not chosen:
            raise UsageError(f"technique '{technique}' has no tunable parameter; name some "
                             f"with --tune-params (it has: "
                             f"{', '.join(sorted(defaults)) or 'none'})")
    else:
        chosen = list(dict.fromkeys(names))
        for n in chosen:
            if n not in defaults:
                from compositor.graph.lookup import suggest
                raise UsageError(f"--tune-params {n}: the chain has no such parameter"
                                 f"{suggest(n, defaults)}; it has: {', '.join(sorted(defaults))}")
    axes = []
    for n in chosen:
        value = defaults[n]
        if isinstance(value, tuple):
            raise UsageError(f"parameter '{n}' has {len(value)} components; only scalars "
                             f"are tuned")
        declared = specs.get(n)
        spec = spec_for(n, value) if declared is None else declared
        if declared is not None and not declared.lo <= declared.from_uniform(value) <= declared.hi:
            spec = replace(declared, lo=min(declared.lo, declared.from_uniform(value)),
                           hi=max(declared.hi, declared.from_uniform(value)))
        if spec.kind == "bool":
            raise UsageError(f"parameter '{n}' is a switch, not tuned")
        axes.append(Axis(n, float(spec.lo), float(spec.hi), float(spec.scale), spec.label))
    return axes, notes


@dataclass
class Trial:
    values: dict[str, float]
    mse: float


@dataclass
class SearchResult:
    best: dict[str, float]
    best_mse: float
    start: dict[str, float]
    start_mse: float
    trials: list[Trial] = field(default_factory=list)

    @property
    def renders(self) -> int:
        return len(self.trials)


def compass_search(objective: Callable[[dict[str, float]], float], axes: Sequence[Axis],
                   start: dict[str, float], *, budget: int = DEFAULT_BUDGET,
                   step: float = DEFAULT_STEP, min_step: float = MIN_STEP) -> SearchResult:
    """Minimise ``objective(values)`` over the box of ``axes`` from ``start`` (uniform values).

    At most ``budget`` distinct evaluations (``start`` included). A NaN
    objective counts as +inf.
    """
    if budget < 1:
        raise UsageError(f"the tuning budget must be at least 1 render, got {budget}")
    if not axes:
        raise UsageError("nothing to tune")
    cache: dict[tuple, float] = {}
    trials: list[Trial] = []

    def values_of(u: Sequence[float]) -> dict[str, float]:
        return {a.uniform: a.to_uniform(x) for a, x in zip(axes, u)}

    exact: dict[tuple, dict[str, float]] = {}

    def f(u: tuple[float, ...]) -> float | None:
        key = tuple(round(x, 9) for x in u)
        if key in cache:
            return cache[key]
        if len(cache) >= budget:
            return None
        v = exact.get(key) or values_of(u)
        y = float(objective(v))
        y = math.inf if math.isnan(y) else y
        cache[key] = y
        trials.append(Trial(v, y))
        return y

    u = tuple(a.from_uniform(float(start[a.uniform])) for a in axes)
    # The start as given, clipped into the slider range (not its round trip
    # through the normalised coordinate, which would turn 0.2 into 0.19999...).
    start_values = {a.uniform: min(max(float(start[a.uniform]), a.lo * a.scale), a.hi * a.scale)
                    for a in axes}
    exact[tuple(round(x, 9) for x in u)] = start_values
    fu = f(u)
    assert fu is not None
    start_mse = fu
    h = step
    while h >= min_step - 1e-12:
        moved = False
        for i in range(len(axes)):
            for sign in (1.0, -1.0):
                cand = list(u)
                cand[i] = min(max(u[i] + sign * h, 0.0), 1.0)
                cand_t = tuple(cand)
                if cand_t == u:
                    continue
                fc = f(cand_t)
                if fc is None:
                    break
                if fc < fu:
                    u, fu, moved = cand_t, fc, True
                    break
        if len(cache) >= budget:
            break
        if not moved:
            h *= 0.5
    best = exact.get(tuple(round(x, 9) for x in u)) or values_of(u)
    return SearchResult(best, fu, start_values, start_mse, trials)


@dataclass
class TuneResult:
    """The tuning of one technique with one filter, for the report."""

    technique: str
    filter: str
    axes: list[Axis]
    search: SearchResult
    default_ms: float
    best_ms: float
    default_rmse: float
    best_rmse: float
    timing: str = ""
    notes: list[str] = field(default_factory=list)
    best_image: np.ndarray | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "technique": self.technique, "filter": self.filter,
            "parameters": [{"uniform": a.uniform, "range": [a.lo * a.scale, a.hi * a.scale]}
                           for a in self.axes],
            "renders": self.search.renders,
            "default": {"params": self.search.start, "mse": self.search.start_mse,
                        "rmse": self.default_rmse, "gpu_ms": self.default_ms},
            "best": {"params": self.search.best, "mse": self.search.best_mse,
                     "rmse": self.best_rmse, "gpu_ms": self.best_ms},
            "timing": self.timing, "notes": list(self.notes),
            "trials": [{"params": t.values, "mse": t.mse} for t in self.search.trials],
        }

    def summary(self) -> str:
        """Lines for people: the default's and the best settings' time and error."""
        def fmt(values: dict[str, float]) -> str:
            return ", ".join(f"{k}={v:.4g}" for k, v in values.items())
        lines = [f"tuned {self.technique} / {self.filter}: {self.search.renders} renders, "
                 f"minimising MSE against the reference"]
        lines.append(f"  default: {fmt(self.search.start)}: RMSE {self.default_rmse:.4f} "
                     f"(MSE {self.search.start_mse:.5f}), {self.default_ms:.2f} ms")
        lines.append(f"  best:    {fmt(self.search.best)}: RMSE {self.best_rmse:.4f} "
                     f"(MSE {self.search.best_mse:.5f}), {self.best_ms:.2f} ms")
        lines.extend(f"  note: {n}" for n in self.notes)
        return "\n".join(lines)

    def markdown(self) -> str:
        names = [a.uniform for a in self.axes]
        out = [f"## Tuning {self.technique} / {self.filter}", "",
               f"Compass search over {', '.join(names)} within the OGRE sample's ranges, "
               f"{self.search.renders} renders, minimising the MSE against the reference "
               f"(linear, pixels with geometry).", "",
               "| settings | " + " | ".join(names) + " | RMSE | MSE | GPU ms |",
               "|---|" + "---:|" * (len(names) + 3)]
        for label, vals, mse, e, ms in (
                ("default", self.search.start, self.search.start_mse, self.default_rmse,
                 self.default_ms),
                ("best", self.search.best, self.search.best_mse, self.best_rmse,
                 self.best_ms)):
            out.append(f"| {label} | " + " | ".join(f"{vals[n]:.4g}" for n in names)
                       + f" | {e:.4f} | {mse:.5f} | {ms:.2f} |")
        out.append("")
        out.extend(f"Note: {n}" for n in self.notes)
        if self.notes:
            out.append("")
        return "\n".join(out)


def tune_technique(res: "Resources", scene: "Scene", reference: np.ndarray, technique: str,
                   filter: str, size: tuple[int, int], *, radius: "RadiusSpec | None",
                   sets: Sequence[tuple[str, Any]] = (), names: Sequence[str] | None = None,
                   budget: int = DEFAULT_BUDGET, frames: int = 5, timing: str = "auto",
                   log: Callable[[str], None] | None = None) -> TuneResult:
    """Tune ``technique`` (with ``filter``) on ``scene`` against ``reference``.

    One graph is compiled and re-parameterised between renders (no rebuild);
    the default and the best settings are then timed over ``frames`` frames
    each, in turns.
    """
    from compositor.eval.evaluate import (ao_channel, frame_ms, render_ao, sample_targets,
                                          tune_objective)
    from compositor.eval.params import chain_params
    from compositor.eval.radius import apply_radius

    if frames < 1:
        raise UsageError(f"frames must be at least 1, got {frames}")
    target = sample_targets(res.catalog, [technique], [filter])[0]
    ref = np.asarray(reference)
    with res.compile(target.chain, size, timing=timing) as graph:
        defaults = chain_params(graph.plan)
        known = set(graph.params)
        if radius is not None:
            defaults.update(apply_radius(graph, radius))
        for name, value in sets:
            if name in known:
                graph.set_param(name, value)
                defaults[name.rpartition(":")[2]] = value
        from compositor.ssao.choices import sample_specs
        axes, notes = tuning_axes(technique, defaults, names, sample_specs(res.catalog))
        for a in axes:
            if a.uniform not in known:
                raise UsageError(f"parameter '{a.uniform}' is not used by the compiled "
                                 f"shaders of {target.label}")

        def objective(values: dict[str, float]) -> float:
            for k, v in values.items():
                graph.set_param(k, v)
            image, _, _ = render_ao(graph, scene, frames=1, warmup=0)
            mse = tune_objective(image, ref)
            if log is not None:
                log("  " + ", ".join(f"{k}={v:.4g}" for k, v in values.items())
                    + f": MSE {mse:.5f}")
            return mse

        start = {a.uniform: float(defaults[a.uniform]) for a in axes}
        search = compass_search(objective, axes, start, budget=budget)
        for k, v in start.items():
            if not math.isclose(v, search.start[k], rel_tol=1e-6, abs_tol=1e-12):
                notes.append(f"the default {k}={v:g} lies outside the sample's range; the "
                             f"search started from {search.start[k]:g}")
        # The default and the best settings timed in turns, frame by frame, so
        # that both medians cover the same stretch of a shared machine's load.
        settings = {"default": search.start, "best": search.best}
        times: dict[str, list[float]] = {k: [] for k in settings}
        last: dict[str, Any] = {}
        for i in range(frames + 1):                      # frame 0: warm-up
            for label, values in settings.items():
                for name, v in values.items():
                    graph.set_param(name, v)
                frame = graph.render(scene)
                if i:
                    ms, mode = frame_ms(frame)
                    times[label].append(ms)
                if i == frames:
                    last[label] = ao_channel(frame.image)
    rmse = {label: math.sqrt(tune_objective(last[label], ref)) for label in settings}
    return TuneResult(technique, filter, axes, search,
                      default_ms=float(statistics.median(times["default"])),
                      best_ms=float(statistics.median(times["best"])),
                      default_rmse=rmse["default"], best_rmse=rmse["best"], timing=mode,
                      notes=notes, best_image=last["best"])
