"""Error against run time as curves: each technique over its cost settings.

``compositor evaluate --sweep`` renders every technique at each of its cost
settings (:data:`SWEEPS`: sample counts, directions x steps, slices x
steps) with one filter, times them in the evaluation's round-robin and
scores them like any other record; :func:`sweep_plot` draws each
technique's points joined in order of cost, and the screen-space limit
(:mod:`compositor.eval.limit`) as a horizontal line, so that a technique's
curve shows both what more samples buy and how far it stays from what its
input allows::

    targets = sweep_targets(catalog, ["GTAO", "HemisphereMC"], "EdgeAwareFilter")
    ev = evaluate_targets(res, scene, targets, ref.ao, ...)
    sweep_plot(ev.records, "sweep.png", limits=limit_records)

Settings are labelled in the record's ``technique`` as ``GTAO 4x16`` (and
``HemisphereMC 32 march 4`` for its marching option);
``params`` keeps the values. A technique without cost settings (the
regular kernels of CreaseShading and UnsharpMask) is one point.

Sample directions: each technique draws its own (HemisphereMC, Crytek and
Volumetric their kernels' 4x4 interleaved rotations, HorizonBased a 4x4
rotation texture, GTAO and the bitmask a 4x4 Hammersley set of slice
rotations and jitters); :data:`DISTRIBUTIONS` says which, and the report
prints it beside the curves.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

from compositor.errors import UsageError
from compositor.eval.records import EvalRecord

if TYPE_CHECKING:
    from compositor.eval.evaluate import Target
    from compositor.graph.catalog import Catalog

#: Cost settings per technique: (label, ((uniform, value), ...)), cheapest first.
_SLICES = tuple((f"{s}x{t}", (("cSliceCount", float(s)), ("cStepsPerSide", float(t))))
                for s, t in ((1, 4), (2, 4), (2, 8), (4, 8), (4, 16), (8, 16)))
_COUNTS = tuple((f"{n}", (("cSampleCount", float(n)),)) for n in (8, 16, 32, 64, 128))
SWEEPS: dict[str, tuple[tuple[str, tuple[tuple[str, float], ...]], ...]] = {
    # and its marching option: 32 directions, M points each
    "HemisphereMC": _COUNTS + tuple((f"32 march {m}", (("cSampleCount", 32.0),
                                                        ("cMarchSteps", float(m))))
                                    for m in (2, 4, 8)),
    "Crytek": _COUNTS,
    "Volumetric": _COUNTS,
    "HorizonBased": tuple((f"{d}x{s}", (("cNumDirections", float(d)), ("cNumSteps", float(s))))
                          for d, s in ((2, 4), (4, 4), (4, 7), (8, 8), (8, 16), (16, 16))),
    "GTAO": _SLICES,
    "VisibilityBitmask": _SLICES,
    "VisibilityBitmaskBackFaces": _SLICES,
}

#: Where each technique's sample directions come from.
DISTRIBUTIONS = {
    "HemisphereMC": "cosine-weighted hemisphere kernel, 16 rotations over the 4x4 tile",
    "Crytek": "sphere kernel reflected per pixel of the 4x4 tile",
    "Volumetric": "k-means disk samples, 16 rotations over the 4x4 tile",
    "HorizonBased": "4x4 rotation and jitter texture",
    "GTAO": "slice rotation and step jitter: a 4x4 Hammersley set",
    "VisibilityBitmask": "slice rotation and step jitter: a 4x4 Hammersley set",
    "VisibilityBitmaskBackFaces": "slice rotation and step jitter: a 4x4 Hammersley set",
    "CreaseShading": "regular stippled diamond (no random directions)",
    "UnsharpMask": "separable Gaussian (no random directions)",
}


def sweep_targets(catalog: "Catalog", techniques: Sequence[str], filter: str
                  ) -> list["Target"]:
    """One :class:`~compositor.eval.evaluate.Target` per technique x cost setting."""
    from compositor.eval.evaluate import Target, sample_targets

    out: list[Target] = []
    for t in sample_targets(catalog, list(techniques), [filter]):
        settings = SWEEPS.get(t.technique)
        if not settings:
            out.append(t)
            continue
        for label, values in settings:
            out.append(Target(f"{t.technique} {label}", t.filter, t.chain, settings=values))
    if not out:
        raise UsageError("--sweep: no technique to sweep")
    return out


def base_technique(record: EvalRecord) -> str:
    """``GTAO`` of ``GTAO 4x16``."""
    name = record.technique
    for t in SWEEPS:
        if name.startswith(t + " "):
            rest = name[len(t) + 1:]
            if rest in {label for label, _ in SWEEPS[t]}:
                return t
    return name


def sweep_plot(records: Sequence[EvalRecord], path: str | Path, metric: str = "psnr",
               limits: Sequence[EvalRecord] = (), title: str | None = None) -> Path:
    """Each technique's error against time, its settings joined in order of
    cost (log time axis), with the screen-space limits as horizontal lines."""
    from compositor.eval.plots import _axis_label, _pyplot

    plt = _pyplot()
    path = Path(path)
    fig, ax = plt.subplots(figsize=(8.5, 5.5), dpi=120)
    groups: dict[str, list[EvalRecord]] = {}
    for r in records:
        groups.setdefault(base_technique(r), []).append(r)
    cmap = plt.get_cmap("tab10")

    def y_of(r: EvalRecord) -> float:
        v = r.metric(metric)
        return 1.0 - v if metric == "ssim" else v

    for i, (name, rs) in enumerate(groups.items()):
        pts = [(r.gpu_ms, y_of(r), r.technique[len(name):].strip()) for r in rs
               if math.isfinite(r.gpu_ms) and math.isfinite(y_of(r))]
        if not pts:
            continue
        colour = cmap(i % 10)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "-o", color=colour, label=name,
                markersize=4, zorder=3)
        for x, y, label in pts:
            if label:
                ax.annotate(label, (x, y), fontsize=6, xytext=(3, 3),
                            textcoords="offset points", color=colour)
    styles = ["--", ":", "-.", (0, (5, 1))]
    for k, r in enumerate(limits):
        y = y_of(r)
        if math.isfinite(y):
            ax.axhline(y, color="black", linestyle=styles[k % len(styles)], linewidth=1.0,
                       label=f"screen-space limit, {r.filter}")
    ax.set_xscale("log")
    ax.set_xlabel("GPU ms per frame (chain)")
    ax.set_ylabel(_axis_label(metric))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def sweep_markdown(records: Sequence[EvalRecord], limits: Sequence[EvalRecord] = ()) -> str:
    """The sweep's section of report.md: per technique its settings, time and PSNR."""
    lines = ["## Error against time: the sweep", "",
             "Each technique over its cost settings (one filter), timed in the same "
             "round-robin; `sweep.png` draws the curves with the screen-space limit.", "",
             "| technique | setting | GPU ms | PSNR dB | RMSE | directions from |",
             "|---|---|---:|---:|---:|---|"]
    for r in records:
        base = base_technique(r)
        setting = r.technique[len(base):].strip() or "default"
        lines.append(f"| {base} | {setting} | {r.gpu_ms:.2f} | {r.psnr:.2f} | {r.rmse:.4f} | "
                     f"{DISTRIBUTIONS.get(base, 'its own')} |")
    for r in limits:
        lines.append(f"| screen-space limit | {r.filter} | - | {r.psnr:.2f} | {r.rmse:.4f} | "
                     f"R2 sequence, per-pixel offset |")
    return "\n".join(lines) + "\n"
