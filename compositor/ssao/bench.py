"""The SSAO benchmark behind ``compositor bench``: each technique x filter
timed per pass and per whole frame, next to the fetch floor of its passes.

For every chain two graphs are compiled: one timed with the render graph's
timing mode (``fenced`` on llvmpipe, GL queries elsewhere) for the per-pass
times, one with timing off for the whole frame (wall clock from the first
command to ``finish``, scene included, as OGRE's frame time is). Each frame
round renders both and then runs each technique pass's fetch floor once, so
that a change in machine load hits all of them alike; the figures are
medians over the rounds. The plain scene (no compositor) is measured the
same way: the figure a plain renderer quotes.

A comparison with other figures (OGRE's, another machine's, an earlier run's)
reads them from a baseline file in the shape ``--json`` prints
(:func:`compositor.bench.baseline.load_baseline`): each record then carries
the baseline's frame time and the ratio, matched by technique and filter.
Without one, nothing is compared: no figure measured elsewhere is printed as
this run's.

The floor of a pass (:mod:`compositor.ssao.floor`) makes the pass's declared
fetches (:mod:`compositor.ssao.fetches`) from this frame's own G-buffer and
occlusion, in the same formats, over a footprint of the projected sample
radius at the scene's median view depth; it is always fenced and wall-clock
timed, so ``ratio`` compares like with like only where the pass times are
fenced too (llvmpipe); with GL queries the ratio compares a query with a
wall clock and is marked so (``ratio_timing``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np

from compositor.bench.baseline import Baseline, check_baseline
from compositor.bench.output import round_all, round_ms
from compositor.bench.runs import median, ratio
from compositor.scene.model import Scene
from compositor.ssao.chains import Cell
from compositor.ssao.fetches import View, filter_fetches, technique_fetches

#: A technique pass should be within this factor of its fetch floor (our own
#: target, not a measurement). Comparisons with another renderer's figures
#: come from a baseline file (``compositor bench --baseline FILE``), never
#: from constants here: a figure measured elsewhere is not this run's.
FLOOR_RATIO_TARGET = 1.3

GBUFFER_TEXTURE = "SSAO/GBuffer:mrt"
OCCLUSION_TEXTURE = "SSAO/GBuffer:occlusion"


@dataclass
class BenchRecord:
    """One technique x filter: medians in milliseconds."""

    technique: str
    filter: str
    chain: str
    chain_ms: float                     # sum of the pass medians (timed graph)
    frame_ms: float                     # whole finished frame, wall clock (timing off)
    passes: dict[str, float]            # pass name -> median ms
    technique_ms: float                 # the technique's own passes
    fetch_floor_ms: float               # the floors of the technique's passes
    ratio: float | None                 # technique_ms / fetch_floor_ms
    filter_ms: float = 0.0              # the filter's passes
    filter_floor_ms: float = 0.0
    filter_ratio: float | None = None
    floors: dict[str, float] = field(default_factory=dict)    # pass name -> floor ms
    fetches: dict[str, int] = field(default_factory=dict)     # pass name -> fetches per pixel
    baseline_frame_ms: float | None = None     # the baseline file's frame, if any

    def as_json(self) -> dict[str, Any]:
        d = {"technique": self.technique, "filter": self.filter, "chain": self.chain,
             "chain_ms": round_ms(self.chain_ms), "frame_ms": round_ms(self.frame_ms),
             "passes": round_all(self.passes),
             "technique_ms": round_ms(self.technique_ms),
             "fetch_floor_ms": round_ms(self.fetch_floor_ms),
             "ratio": round_ms(self.ratio),
             "filter_ms": round_ms(self.filter_ms),
             "filter_floor_ms": round_ms(self.filter_floor_ms),
             "filter_ratio": round_ms(self.filter_ratio),
             "floors": round_all(self.floors),
             "fetches": dict(self.fetches)}
        if self.baseline_frame_ms is not None:
            d["baseline_frame_ms"] = self.baseline_frame_ms
            d["vs_baseline"] = round_ms(ratio(self.frame_ms, self.baseline_frame_ms))
        return d


@dataclass
class BenchReport:
    records: list[BenchRecord]
    baseline_frame_ms: float            # the plain scene, no compositor
    timing: str
    renderer: str
    size: tuple[int, int]
    frames: int
    scene: str
    output_format: str
    view_depth: float                   # median view depth of the geometry (footprints)
    compared: "Baseline | None" = None  # set by compare()

    def as_json(self) -> dict[str, Any]:
        base: dict[str, Any] = {"frame_ms": round_ms(self.baseline_frame_ms)}
        if self.compared is not None:
            base["file"] = str(self.compared.path)
            base["label"] = self.compared.label
            if self.compared.scene_only_ms is not None:
                base["file_frame_ms"] = self.compared.scene_only_ms
        return {"scene": self.scene, "size": list(self.size), "frames": self.frames,
                "timing": self.timing, "renderer": self.renderer,
                "output_format": self.output_format,
                "floor_timing": "fenced wall clock",
                "ratio_timing": "like for like" if self.timing == "fenced"
                                else f"{self.timing} pass times over fenced floors",
                "baseline": base,
                "median_view_depth": round(self.view_depth, 4),
                "floor_ratio_target": FLOOR_RATIO_TARGET,
                "records": [r.as_json() for r in self.records]}


def compare(report: BenchReport, baseline: Baseline) -> BenchReport:
    """``report`` with each record's baseline frame (where the file has that
    technique x filter) and the baseline attached (see :func:`check_baseline`)."""
    check_baseline(baseline, report.scene, report.size)
    for r in report.records:
        r.baseline_frame_ms = baseline.frames.get((r.technique, r.filter))
    report.compared = baseline
    return report


def _declared(declare, name: str, *args) -> list:
    """The fetch declarations of a technique or filter; none for a user's own
    compositor, which then gets no floor (and no ratio)."""
    from compositor.errors import UsageError

    try:
        return declare(name, *args)
    except UsageError:
        return []


def _frame_ms(res, scene: Scene, chain, size, frames: int, output_format: str) -> float:
    with res.compile(chain, size, timing="off", output_format=output_format) as g:
        for _ in range(2):
            g.render(scene)
        return median([g.render(scene).frame_ms for _ in range(frames)])


def run_bench(res, scene: Scene, cells: Sequence[Cell], size: tuple[int, int], *,
              frames: int = 5, sets: Sequence[tuple[str, Any]] = (), timing: str = "auto",
              output_format: str = "PF_BYTE_RGBA",
              progress: Callable[[str], None] | None = None) -> BenchReport:
    """Benchmark every cell on ``scene`` at ``size``; ``sets`` are ``--set``
    overrides applied to every graph (and to the fetch declarations)."""
    from compositor.ssao.chains import apply_sets, check_sets, parameter_values
    from compositor.ssao.floor import FloorBench

    size = (int(size[0]), int(size[1]))
    params = parameter_values(sets)
    names = check_sets(res, cells, sets)
    baseline = _frame_ms(res, scene, "", size, frames, output_format)
    records: list[BenchRecord] = []
    renderer = res.context.renderer
    mode = "off"
    depth_median = float("nan")
    for cell, cell_names in zip(cells, names):
        if progress:
            progress(cell.label)
        timed = res.compile(cell.chain, size, timing=timing, output_format=output_format,
                            keep=[GBUFFER_TEXTURE, OCCLUSION_TEXTURE])
        plain = res.compile(cell.chain, size, timing="off", output_format=output_format)
        floors = None
        try:
            for g in (timed, plain):
                apply_sets(g, sets, cell_names)
            mode = timed.timing
            for _ in range(2):                    # warm-up: first draws compile variants
                frame = timed.render(scene)
                plain.render(scene)
            images = {"normal": frame.texture(GBUFFER_TEXTURE, 0),
                      "depth": frame.texture(GBUFFER_TEXTURE, 2)[..., 0],
                      "occlusion": frame.texture(OCCLUSION_TEXTURE)[..., 0]}
            z = images["depth"]
            geo = z[(z > 0) & np.isfinite(z)]
            depth_median = float(np.median(geo)) if geo.size else 1.0
            view = View(size[1], scene.camera.fovy, depth_median)
            own = {pf.key: pf for pf in _declared(technique_fetches, cell.technique,
                                                  res.catalog, params, view)}
            post = {pf.key: pf for pf in _declared(filter_fetches, cell.filter, res.catalog,
                                                   params)}
            declared = {**own, **post}
            floors = FloorBench(res.context, size, images)
            floor_passes = {k: floors.floor(pf, pf.target_format or output_format)
                            for k, pf in declared.items()}
            for fp in floor_passes.values():
                fp.time_ms()                      # warm-up
            pass_ms: dict[str, list[float]] = {}
            frame_ms: list[float] = []
            floor_ms: dict[str, list[float]] = {m: [] for m in floor_passes}
            key_of: dict[str, tuple[str, str]] = {}
            for _ in range(frames):
                stats = timed.render(scene).stats
                for name, p in stats["passes"].items():
                    pass_ms.setdefault(name, []).append(p["gpu_ms"] or 0.0)
                    if p.get("material"):
                        key_of[name] = (p["compositor"], p["material"])
                frame_ms.append(plain.render(scene).frame_ms)
                for m, fp in floor_passes.items():
                    floor_ms[m].append(fp.time_ms())
            passes = {n: median(v) for n, v in pass_ms.items()}
            floor_by_pass: dict[str, float] = {}
            fetch_by_pass: dict[str, int] = {}
            sums = {"own": [0.0, 0.0], "post": [0.0, 0.0]}     # [pass ms, floor ms]
            for name, ms in passes.items():
                key = key_of.get(name)
                if key not in declared:
                    # a technique's variant (SSAO/HalfRes/<T>) or a filter's
                    # (the compute forms: their dispatches are no quad
                    # passes) declares no fetches: its passes still count as
                    # the technique's or the filter's time
                    if key is not None and key[0] == f"SSAO/{cell.technique}":
                        sums["own"][0] += ms
                    elif key is not None and key[0] == f"SSAO/Post/{cell.filter}":
                        sums["post"][0] += ms
                    continue
                fetch_by_pass[name] = declared[key].total
                floor_by_pass[name] = median(floor_ms[key])
                part = sums["own" if key in own else "post"]
                part[0] += ms
                part[1] += floor_by_pass[name]
            technique_ms, floor_total = sums["own"]
            filter_ms, filter_floor = sums["post"]
            frame = median(frame_ms)
            records.append(BenchRecord(
                cell.technique, cell.filter, cell.chain.name, sum(passes.values()), frame,
                passes, technique_ms, floor_total,
                ratio(technique_ms, floor_total),
                filter_ms, filter_floor, ratio(filter_ms, filter_floor),
                floor_by_pass, fetch_by_pass))
        finally:
            if floors is not None:
                floors.release()
            timed.release()
            plain.release()
    return BenchReport(records, baseline, mode, renderer, size, frames, scene.name,
                       output_format, depth_median)


def format_report(report: BenchReport) -> str:
    """The report as a table for people."""
    w, h = report.size
    base = report.compared
    plain = (f" (baseline: {base.scene_only_ms:.2f} ms)"
             if base is not None and base.scene_only_ms is not None else "")
    lines = [f"{report.renderer}, {report.scene} {w}x{h}, median of {report.frames} frames; "
             f"passes timed {report.timing}, frames wall clock (finished), output "
             f"{report.output_format}",
             f"scene only (no compositor): {report.baseline_frame_ms:.2f} ms{plain}"]
    if base is not None:
        lines.append(f"baseline: {base.label} ({base.path})")
    head = f"{'technique':14s} {'filter':22s} {'frame':>7s} "
    if base is not None:
        head += f"{'base':>7s} {'x base':>6s} "
    lines.append(head + f"{'chain':>7s} {'tech':>7s} {'floor':>7s} {'ratio':>6s} "
                        f"{'filter':>7s} {'floor':>7s} {'ratio':>6s}")

    def ratio(v: float | None) -> str:
        return f"{v:6.2f}" if v is not None else f"{'-':>6s}"
    for r in report.records:
        row = f"{r.technique:14s} {r.filter:22s} {r.frame_ms:7.2f} "
        if base is not None:
            b = r.baseline_frame_ms
            row += (f"{b:7.1f} {r.frame_ms / b:6.2f} " if b is not None
                    else f"{'-':>7s} {'-':>6s} ")
        lines.append(row + f"{r.chain_ms:7.2f} {r.technique_ms:7.2f} {r.fetch_floor_ms:7.2f} "
                           f"{ratio(r.ratio)} {r.filter_ms:7.2f} {r.filter_floor_ms:7.2f} "
                           f"{ratio(r.filter_ratio)}")
    lines.append("frame: whole frame, scene included"
                 + ("; base: the baseline file's frame, x base: ours / base" if base else "")
                 + "; tech / filter: their passes; floor: the same fetches with no "
                   f"arithmetic (technique target ratio <= {FLOOR_RATIO_TARGET})")
    return "\n".join(lines)
