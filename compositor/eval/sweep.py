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
prints it beside the curves. The slice techniques are swept a second time
at the same budgets with the shared sequence (``GTAO 2x8 R2``: ``cSequence``
1, shaders/SSAO/SSAOSequence.glsl), so the report compares the two
distributions at equal cost.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

from compositor.errors import UsageError
from compositor.eval.distributions import DISTRIBUTIONS, distribution_of
from compositor.eval.records import EvalRecord

if TYPE_CHECKING:
    from compositor.eval.evaluate import Target
    from compositor.frontend.catalog import Catalog

__all__ = ["DISTRIBUTIONS", "SWEEPS", "base_technique", "curve_of", "sweep_markdown",
           "sweep_plot", "sweep_targets"]

#: Cost settings per technique: (label, ((uniform, value), ...)), cheapest first.
_SLICES = tuple((f"{s}x{t}", (("cSliceCount", float(s)), ("cStepsPerSide", float(t))))
                for s, t in ((1, 4), (2, 4), (2, 8), (2, 16), (4, 8), (4, 16), (8, 16)))
#: The slice techniques' settings again with the shared sequence (equal budgets).
_SHARED = tuple((f"{label} R2", values + (("cSequence", 1.0),)) for label, values in _SLICES)
_COUNTS = tuple((f"{n}", (("cSampleCount", float(n)),)) for n in (8, 16, 32, 64, 128))
SWEEPS: dict[str, tuple[tuple[str, tuple[tuple[str, float], ...]], ...]] = {
    # and its marching option: 32 directions, M points each
    "HemisphereMC": _COUNTS + tuple((f"32 march {m}", (("cSampleCount", 32.0),
                                                        ("cMarchSteps", float(m))))
                                    for m in (2, 4, 8))
                    # the default's 32 points as 8 or 16 directions marched 4 deep
                    + tuple((f"{n} march 4", (("cSampleCount", float(n)), ("cMarchSteps", 4.0)))
                            for n in (8, 16)),
    "Crytek": _COUNTS,
    "Volumetric": _COUNTS,
    "HorizonBased": tuple((f"{d}x{s}", (("cNumDirections", float(d)), ("cNumSteps", float(s))))
                          for d, s in ((2, 4), (4, 4), (4, 7), (8, 8), (8, 16), (16, 16))),
    "GTAO": _SLICES + _SHARED,
    "VisibilityBitmask": _SLICES + _SHARED,
    "VisibilityBitmaskBackFaces": _SLICES + _SHARED,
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


def curve_of(record: EvalRecord) -> str:
    """The curve a record's point is drawn on: its technique's, or for the
    shared sequence (``GTAO 2x8 R2``) and HemisphereMC's marching settings a
    curve of their own, so that each line is one family of settings."""
    base = base_technique(record)
    setting = record.technique[len(base):].strip()
    if setting.endswith(" R2"):
        return f"{base} (shared R2)"
    if "march" in setting:
        return f"{base} (march)"
    return base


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
        groups.setdefault(curve_of(r), []).append(r)
    # more curves than tab10 has colours would repeat one
    cmap = plt.get_cmap("tab10" if len(groups) <= 10 else "tab20")

    def y_of(r: EvalRecord) -> float:
        v = r.metric(metric)
        return 1.0 - v if metric == "ssim" else v

    for i, (name, rs) in enumerate(groups.items()):
        base = base_technique(rs[0])
        pts = [(r.gpu_ms, y_of(r), r.technique[len(base):].strip()) for r in rs
               if math.isfinite(r.gpu_ms) and math.isfinite(y_of(r))]
        if not pts:
            continue
        colour = cmap(i % cmap.N)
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


def _setting_params(base: str, setting: str) -> dict[str, float]:
    """The uniforms of a sweep setting (a set report's means keep no params)."""
    for label, values in SWEEPS.get(base, ()):
        if label == setting:
            return dict(values)
    return {}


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
                     f"{r.distribution or distribution_of(base, _setting_params(base, setting))} |")
    for r in limits:
        lines.append(f"| screen-space limit | {r.filter} | - | {r.psnr:.2f} | {r.rmse:.4f} | "
                     f"{distribution_of(r.technique, r.params)} |")
    return "\n".join(lines) + "\n"
