"""From rendered AO images to evaluation records: ``compositor evaluate`` without the renderer.

The evaluate command renders each technique x filter chain, reads back its
occlusion, times it, and hands the results here::

    ref = bake_reference(scene, size, radius, rays)            # cached
    records = evaluate_images(ref.ao, [Rendered("HemisphereMC", "CrossBilateral",
                                                image, gpu_ms, timing="wall-clock")],
                              scene=scene.name, radius=radius, rays=rays)
    write_report(records, out_dir, reference=ref.ao,
                 results=[(r.label, img) for r, img in zip(records, images)])

Images are H x W with row 0 at the top, as the reference (and
:meth:`Camera.world_rays`) has it: a GL read-back has row 0 at the bottom and
must be flipped (``image[::-1]``) first. ``--tune`` minimises
:func:`tune_objective`, the masked MSE in linear space (XeGTAO's auto-tune
criterion).

The renderer side (:func:`render_ao`, :func:`render_target`, :func:`render_targets`,
:func:`evaluate_targets`) compiles each :class:`Target` (a technique x filter
of the SSAO sample, or any chain whose output's red channel is taken as AO),
gives it the reference's radius of influence
(:mod:`compositor.eval.radius`), renders a warm-up frame and then
``frames`` timed ones (round-robin over the chains, so that every chain is
timed over the same stretch of a shared machine's load), and reads back the
last. :attr:`Frame.image` is
already top row first (the executor flips GL's bottom-up read-back), so it is
used as it comes. Time is the median over the timed frames of the graph's
per-frame GPU time (the sum of its passes in the graph's timing mode: fenced
wall clock on llvmpipe, GL timer queries on real GPUs).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Sequence, cast

import numpy as np

from compositor.bench.clock import TimedFrame, frame_time
from compositor.bench.runs import interleave, median
from compositor.errors import UsageError
from compositor.eval.metrics import compare, prepare, rmse
from compositor.eval.distributions import distribution_of
from compositor.eval.records import EvalRecord

if TYPE_CHECKING:
    from compositor.api import Graph, Resources
    from compositor.eval.radius import RadiusSpec
    from compositor.frontend.catalog import Catalog
    from compositor.frontend.chain import ChainLike
    from compositor.graph.model import RenderGraph
    from compositor.scene.model import Scene

#: A ``--set`` or tuned value: a number, a vector, a flag (what ``set_param`` takes).
ParamValue = Any
#: ``--set`` overrides: (``uniform`` or ``material:uniform``, value) pairs.
Sets = Sequence[tuple[str, ParamValue]]


@dataclass
class Rendered:
    """One technique x filter's output and its time."""

    technique: str
    filter: str
    image: np.ndarray      # (H, W) AO, row 0 = top
    gpu_ms: float          # median milliseconds per frame
    timing: str = ""       # how gpu_ms was measured ("gl-timer", "wall-clock")
    params: dict[str, ParamValue] = field(default_factory=dict)
    chain: str = ""


def evaluate_images(reference: np.ndarray, rendered: Sequence[Rendered], *, scene: str,
                    radius: float, rays: int, space: str = "linear",
                    mask: np.ndarray | None = None) -> list[EvalRecord]:
    """One :class:`EvalRecord` per rendered image, every metric on the reference's mask."""
    ref = np.asarray(reference)
    size = (int(ref.shape[1]), int(ref.shape[0]))
    records = []
    for r in rendered:
        m = compare(r.image, ref, mask, space=space)
        records.append(EvalRecord.from_metrics(
            r.technique, r.filter, r.gpu_ms, m, scene=scene, size=size, radius=radius,
            rays=rays, timing=r.timing, params=dict(r.params), chain=r.chain,
            distribution=distribution_of(r.technique, r.params)))
    return records


def tune_objective(result: np.ndarray, reference: np.ndarray,
                   mask: np.ndarray | None = None) -> float:
    """Masked mean squared error in linear space (NaN/Inf results scored as worst)."""
    e = rmse(prepare(result, reference, mask, "linear"))
    return e * e


# --------------------------------------------------------------------------
# rendering: chains -> Rendered
# --------------------------------------------------------------------------

#: Timed frames per measurement, after one warm-up frame (first-use costs:
#: uploads, program binding, the driver's shader variants). The median of 9
#: is steady to a few per cent on this shared machine, where 5 still let a
#: filtered chain time below its unfiltered one.
DEFAULT_FRAMES = 9


@dataclass(frozen=True)
class Target:
    """One thing to evaluate: a technique x filter of the SSAO sample, or a chain.

    ``chain`` is anything :meth:`compositor.api.Resources.compile` takes; for
    a user's chain ``technique`` is its name and ``filter`` is empty.
    """

    technique: str
    filter: str
    chain: "ChainLike"
    #: Parameters of this target alone, set after the evaluation's own
    #: (a tuned technique's best settings).
    settings: tuple[tuple[str, ParamValue], ...] = ()

    @property
    def label(self) -> str:
        return f"{self.technique} / {self.filter}" if self.filter else self.technique

    @property
    def chain_name(self) -> str:
        name = getattr(self.chain, "name", None)
        if name:
            return str(name)
        if isinstance(self.chain, str):
            return self.chain
        return ",".join(str(c) for c in cast("Sequence[str]", self.chain))


def sample_targets(catalog: "Catalog", techniques: Sequence[str], filters: Sequence[str]
                   ) -> list[Target]:
    """Every technique x filter of the SSAO sample (the declared chains where the
    scripts have them), checking the names against the compiled scripts."""
    from compositor.ssao.choices import SampleChoices, sample_chain

    choices = SampleChoices.from_catalog(catalog)
    for what, names, known in (("technique", techniques,
                                choices.techniques + choices.variants),
                               ("filter", filters, choices.filters)):
        for n in names:
            if n not in known:
                from compositor.graph.lookup import suggest
                raise UsageError(f"unknown SSAO {what} '{n}'{suggest(n, known)}; the scripts "
                                 f"have: {', '.join(known) or 'none'}")
    if not choices.has_gbuffer and techniques:
        raise UsageError("the scripts have no SSAO/GBuffer compositor: give --chain")
    return [Target(t, f, sample_chain(catalog, t, f)) for t in techniques for f in filters]


def chain_targets(chains: Sequence[str]) -> list[Target]:
    """User chains (names or ``A,B,C`` lists) whose output is taken as AO."""
    return [Target(c, "", c) for c in chains]


def ao_channel(image: np.ndarray) -> np.ndarray:
    """The AO of an output image: its first (red) channel, float32 (H, W)."""
    a = np.asarray(image)
    if a.ndim == 3:
        a = a[..., 0]
    if a.ndim != 2:
        raise UsageError(f"cannot take AO from an image of shape {a.shape}")
    return np.ascontiguousarray(a, dtype=np.float32)


def frame_ms(frame: TimedFrame) -> tuple[float, str]:
    """(GPU ms of one frame, timing mode): the graph's per-pass sum, or the
    frame's wall clock when timing is off (:func:`compositor.bench.clock.frame_time`)."""
    return frame_time(frame)


def render_ao(graph: "Graph", scene: "Scene | None", frames: int = DEFAULT_FRAMES,
              warmup: int = 1) -> tuple[np.ndarray, float, str]:
    """(AO image, median ms per frame, timing mode) of ``frames`` frames of ``graph``."""
    if frames < 1:
        raise UsageError(f"frames must be at least 1, got {frames}")
    times: list[float] = []
    timing = ""
    frame = None
    for i in range(warmup + frames):
        frame = graph.render(scene)
        if i >= warmup:
            ms, timing = frame_ms(frame)
            times.append(ms)
    assert frame is not None
    return ao_channel(frame.image), median(times), timing


def settable_names(plan: "RenderGraph") -> set[str]:
    """The names ``set_param`` takes for a planned chain: ``uniform`` and ``material:uniform``."""
    from compositor.eval.params import material_params

    names: set[str] = set()
    for material, values in material_params(plan).items():
        for k in values:
            names.add(k)
            names.add(f"{material}:{k}")
    return names


def check_sets(sets: Sets, known: Sequence[set[str]]) -> None:
    """A ``--set`` name no chain has is a typo: say so (a name some chains lack,
    e.g. ``cSampleCount`` for UnsharpMask, is set only where it exists)."""
    for name, _ in sets:
        if not any(name in k for k in known):
            from compositor.graph.lookup import suggest
            every = sorted(set().union(*known)) if known else []
            raise UsageError(f"--set {name}: no evaluated chain has a parameter of that name"
                             f"{suggest(name, every)}")


def prepare_graph(res: "Resources", target: Target, size: tuple[int, int], *,
                  radius: "RadiusSpec | None" = None, sets: Sets = (), timing: str = "auto"
                  ) -> tuple["Graph", dict[str, ParamValue]]:
    """(compiled graph, the settings it renders with): ``target`` given
    ``radius`` (a :class:`~compositor.eval.radius.RadiusSpec`) and the
    ``sets`` it has. The caller releases the graph."""
    from compositor.eval.params import chain_params
    from compositor.eval.radius import apply_radius

    graph = res.compile(target.chain, size, timing=timing)
    try:
        params = chain_params(graph.plan)
        known = set(graph.params)
        applied = apply_radius(graph, radius) if radius is not None else {}
        for name, value in list(sets) + list(target.settings):
            if name in known:
                graph.set_param(name, value)
                applied[name.rpartition(":")[2]] = value
            elif (name, value) in target.settings:
                raise UsageError(f"{target.label}: the chain has no parameter '{name}'")
        params.update(applied)
    except BaseException:
        graph.release()
        raise
    return graph, {k: params[k] for k in sorted(params)}


def render_target(res: "Resources", target: Target, scene: "Scene | None",
                  size: tuple[int, int], *, radius: "RadiusSpec | None" = None,
                  sets: Sets = (), frames: int = DEFAULT_FRAMES, timing: str = "auto"
                  ) -> Rendered:
    """Compile ``target``, give it ``radius`` and the ``sets`` it has, and measure it."""
    graph, params = prepare_graph(res, target, size, radius=radius, sets=sets, timing=timing)
    with graph:
        image, ms, mode = render_ao(graph, scene, frames)
    return Rendered(target.technique, target.filter, image, ms, timing=mode, params=params,
                    chain=target.chain_name)


#: Texture memory up to which :func:`render_targets` keeps every graph
#: compiled at once and times them round-robin.
INTERLEAVE_BYTES = 1 << 30


def render_targets(res: "Resources", targets: Sequence[Target], scene: "Scene | None",
                   size: tuple[int, int], *, radius: "RadiusSpec | None" = None,
                   sets: Sets = (), frames: int = DEFAULT_FRAMES, timing: str = "auto",
                   interleave_bytes: int = INTERLEAVE_BYTES) -> list[Rendered]:
    """:func:`render_target` for every target, timed round-robin.

    On a shared machine the load of other processes comes and goes; timing
    chain after chain would give one chain a quiet minute and the next a busy
    one. So every graph is compiled and warmed up first, and frame k of every
    chain is rendered before frame k + 1 of any: each chain's median is taken
    over the same stretch of time. Graphs whose textures together exceed
    ``interleave_bytes`` are measured one after another instead.
    """
    total = 0
    for t in targets:
        plan = res.plan(t.chain, size)
        total += plan.allocated_bytes() + plan.output.surfaces[0].desc.nbytes
    if total > interleave_bytes or len(targets) < 2:
        return [render_target(res, t, scene, size, radius=radius, sets=sets, frames=frames,
                              timing=timing) for t in targets]
    if frames < 1:
        raise UsageError(f"frames must be at least 1, got {frames}")
    graphs: list[tuple["Graph", dict[str, ParamValue]]] = []
    try:
        for t in targets:
            graphs.append(prepare_graph(res, t, size, radius=radius, sets=sets, timing=timing))
        for graph, _ in graphs:
            graph.render(scene)                      # warm-up
        modes = [""] * len(graphs)
        images: list[np.ndarray | None] = [None] * len(graphs)
        done = [0] * len(graphs)

        def timed(i: int, graph: "Graph") -> Callable[[], float]:
            def one_frame() -> float:
                frame = graph.render(scene)
                ms, modes[i] = frame_ms(frame)
                done[i] += 1
                if done[i] == frames:                # the last frame's image is the result
                    images[i] = ao_channel(frame.image)
                return ms
            return one_frame

        # frame k of every chain before frame k + 1 of any, in the targets' order
        times = interleave({i: timed(i, g) for i, (g, _) in enumerate(graphs)}, frames,
                           alternate=False)
    finally:
        for graph, _ in graphs:
            graph.release()
    return [Rendered(t.technique, t.filter, cast(np.ndarray, images[i]), median(times[i]),
                     timing=modes[i], params=graphs[i][1], chain=t.chain_name)
            for i, t in enumerate(targets)]


@dataclass
class Evaluation:
    """What :func:`evaluate_targets` measured."""

    records: list[EvalRecord]
    rendered: list[Rendered]
    reference: np.ndarray

    def results(self) -> list[tuple[str, np.ndarray]]:
        """(label, image) pairs for the contact sheet, in record order."""
        return [(r.label, x.image) for r, x in zip(self.records, self.rendered)]


@dataclass(frozen=True)
class Measurement:
    """How an evaluation renders and times every target: the same for all of
    them, so that their times and errors compare."""

    size: tuple[int, int]
    #: The reference's radius of influence, given to every chain.
    radius: "RadiusSpec | None" = None
    sets: tuple[tuple[str, ParamValue], ...] = ()
    frames: int = DEFAULT_FRAMES
    timing: str = "auto"


@dataclass(frozen=True)
class Scoring:
    """How rendered images are scored against the reference."""

    rays: int
    scene_name: str = ""
    space: str = "linear"


def evaluate_targets(res: "Resources", scene: "Scene", targets: Sequence[Target],
                     reference: np.ndarray, measure: Measurement, scoring: Scoring, *,
                     on_result: Callable[[Rendered, EvalRecord], None] | None = None
                     ) -> Evaluation:
    """Render and score every target against ``reference`` (an (H, W) array, NaN =
    background) baked for the same camera, ``measure.size`` and ``measure.radius``.

    The records' ``radius`` is the radius value (scene units, or the
    fraction of the screen height for a screen-space ``radius``).
    """
    size = measure.size
    ref = np.asarray(reference)
    if (ref.shape[1], ref.shape[0]) != tuple(size):
        raise UsageError(f"the reference is {ref.shape[1]}x{ref.shape[0]}, the evaluation "
                         f"{size[0]}x{size[1]}")
    if measure.sets:
        check_sets(measure.sets, [settable_names(res.plan(t.chain, size)) for t in targets])
    rendered = render_targets(res, targets, scene, size, radius=measure.radius,
                              sets=measure.sets, frames=measure.frames, timing=measure.timing)
    records: list[EvalRecord] = []
    for r in rendered:
        rec = evaluate_images(ref, [r], scene=scoring.scene_name or getattr(scene, "name", ""),
                              radius=getattr(measure.radius, "value", 0.0), rays=scoring.rays,
                              space=scoring.space)[0]
        records.append(rec)
        if on_result is not None:
            on_result(r, rec)
    return Evaluation(records, rendered, ref)
