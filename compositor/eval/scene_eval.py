"""Evaluate every case of a scene set, in this process or on a Dask cluster.

    results = evaluate_cases(runner, spec, cases, targets, EvalOptions(size=(400, 300)))

Per :class:`~compositor.eval.scene_set.SceneCase` three steps, each a task
of its own kind on a cluster, each calling the very function the in-process
run calls (so the records are the same, bit for bit, wherever they ran):

1. the reference, :func:`compositor.eval.tiles.bake_tiled` on a cluster (all
   cases' tiles in one batch) or :func:`~compositor.eval.radius.bake_matching_reference`
   here;
2. with ``tune``, :func:`compositor.eval.tune.tune_technique` (one task per
   case: the compass search is sequential, so a set tunes its scenes in
   parallel);
3. :func:`compositor.eval.evaluate.evaluate_targets`: every chain of the case
   rendered, timed and scored against the reference, given by value.

Timing. A render task times **all** the chains of its case on one worker, in
turns frame by frame, as the in-process run does: times within a case
compare as they always did. Times of different cases may come from different
workers (each case's :attr:`CaseResult.timed_on` says which); the aggregate
over a set averages each technique over the same cases, so its means compare
techniques, each case's machine weighing on all of them alike. Renders start
after every reference tile is done, so a chain's time is not taken beside a
bake on the same machine, only beside other renders.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Sequence

import numpy as np

from compositor.eval.evaluate import DEFAULT_FRAMES, Evaluation, Target
from compositor.eval.scene_set import SceneCase
from compositor.eval.radius import RadiusSpec
from compositor.eval.reference import BakeResult
from compositor.eval.worker import ResourceSpec
from compositor.scene.model import Scene

if TYPE_CHECKING:
    from compositor.api import Resources
    from compositor.eval.cluster import Runner
    from compositor.eval.tune import TuneResult


@dataclass(frozen=True)
class TuneRequest:
    technique: str
    filter: str
    names: tuple[str, ...] | None = None
    budget: int = 60


@dataclass(frozen=True)
class EvalOptions:
    """Everything about an evaluation but its scenes and chains."""

    size: tuple[int, int]
    rays: int = 256
    falloff: str = "none"
    sets: tuple[tuple[str, Any], ...] = ()
    frames: int = DEFAULT_FRAMES
    timing: str = "auto"
    space: str = "linear"
    cache: bool = True
    tile_rows: int | None = None
    tune: TuneRequest | None = None


@dataclass
class CaseResult:
    case: SceneCase
    reference: BakeResult
    evaluation: Evaluation
    tuned: "TuneResult | None" = None
    timed_on: str = "in-process"   # the worker that timed every chain of the case
    targets: list[Target] = field(default_factory=list)


def _tuned_target(targets: Sequence[Target], tuned: "TuneResult", tune_target: Target
                  ) -> list[Target]:
    # The best settings are one more chain of the evaluation, timed in the
    # same round-robin as the others, so its time compares.
    return list(targets) + [Target(f"{tuned.technique} (tuned)", tuned.filter, tune_target.chain,
                                   settings=tuple(tuned.search.best.items()))]


def tune_case(res: "Resources", scene: Scene, reference: np.ndarray, radius: RadiusSpec,
              opts: EvalOptions, log: Callable[[str], None] | None = None) -> "TuneResult":
    from compositor.eval.tune import tune_technique

    t = opts.tune
    assert t is not None
    return tune_technique(res, scene, reference, t.technique, t.filter, opts.size,
                          radius=radius, sets=opts.sets, names=t.names, budget=t.budget,
                          frames=opts.frames, timing=opts.timing, log=log)


def evaluate_case(res: "Resources", scene: Scene, name: str, targets: Sequence[Target],
                  reference: np.ndarray, radius: RadiusSpec, opts: EvalOptions) -> Evaluation:
    from compositor.eval.evaluate import Measurement, Scoring, evaluate_targets

    return evaluate_targets(res, scene, targets, reference,
                            Measurement(opts.size, radius, opts.sets, opts.frames, opts.timing),
                            Scoring(opts.rays, name, opts.space))


# -- the tasks a worker runs (module functions: they travel by name) ----------------------
def tune_task(spec: ResourceSpec, scene: Scene, reference: np.ndarray, radius: RadiusSpec,
              opts: EvalOptions) -> "TuneResult":
    from compositor.eval import worker

    return tune_case(worker.resources(spec), scene, reference, radius, opts)


def evaluate_task(spec: ResourceSpec, scene: Scene, name: str, targets: Sequence[Target],
                  reference: np.ndarray, radius: RadiusSpec, opts: EvalOptions
                  ) -> tuple[Evaluation, str]:
    from compositor.eval import worker

    return evaluate_case(worker.resources(spec), scene, name, targets, reference, radius,
                         opts), worker.where()


def evaluate_cases(runner: "Runner", spec: ResourceSpec, res: "Resources",
                   cases: Sequence[SceneCase], targets: Sequence[Target], opts: EvalOptions, *,
                   tune_target: Target | None = None, progress: bool | None = False,
                   log: Callable[[str], None] | None = None) -> list[CaseResult]:
    """Every case of the set: references, tuning, renders and records.

    ``res`` is this process's resources (used when ``runner`` is in-process);
    ``spec`` says how a worker opens the same scripts.
    """
    from compositor.eval.radius import bake_matching_reference

    say = log or (lambda text: None)
    if not runner.distributed:
        out = []
        for case in cases:
            say(f"{case.label}: baking the reference ({opts.size[0]}x{opts.size[1]}, "
                f"{opts.rays} rays/px, {case.radius.describe()})")
            ref = bake_matching_reference(case.scene, opts.size, case.radius, opts.rays,
                                          falloff=opts.falloff, progress=progress,
                                          cache=opts.cache)
            chains = list(targets)
            tuned = None
            if opts.tune is not None:
                say(f"{case.label}: tuning {opts.tune.technique} / {opts.tune.filter}")
                tuned = tune_case(res, case.scene, ref.ao, case.radius, opts,
                                  log=say if log else None)
                assert tune_target is not None
                chains = _tuned_target(chains, tuned, tune_target)
            ev = evaluate_case(res, case.scene, case.name, chains, ref.ao, case.radius, opts)
            out.append(CaseResult(case, ref, ev, tuned, "in-process", chains))
        return out

    from compositor.eval.tiles import TiledBake, bake_many

    shipped: dict[int, Any] = {}
    for case in cases:
        if id(case.scene) not in shipped:
            shipped[id(case.scene)] = runner.scatter(case.scene)
    ship = [shipped[id(c.scene)] for c in cases]
    say(f"{runner.describe()}: {len(cases)} cases")
    bakes = [TiledBake(c.scene, opts.size, c.radius, opts.rays, falloff=opts.falloff,
                       cache=opts.cache, rows=opts.tile_rows) for c in cases]
    refs = bake_many(runner, bakes, ship, progress=progress)
    case_chains = [list(targets) for _ in cases]
    case_tuned: list["TuneResult | None"] = [None] * len(cases)
    if opts.tune is not None:
        assert tune_target is not None
        tunes: list[TuneResult] = runner.map(
            tune_task, [(spec, ship[i], refs[i].ao, c.radius, opts)
                        for i, c in enumerate(cases)], desc="tuning", progress=progress)
        case_tuned = list(tunes)
        case_chains = [_tuned_target(case_chains[i], tunes[i], tune_target)
                       for i in range(len(cases))]
    done = runner.map(evaluate_task, [(spec, ship[i], c.name, case_chains[i], refs[i].ao,
                                       c.radius, opts) for i, c in enumerate(cases)],
                      desc="renders", progress=progress)
    return [CaseResult(c, refs[i], done[i][0], case_tuned[i], done[i][1], case_chains[i])
            for i, c in enumerate(cases)]
