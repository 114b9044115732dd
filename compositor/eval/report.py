"""The evaluation report: records -> report.json, report.md, pareto.png, sheet.png.

The ``evaluate`` command renders each technique x filter, measures it
(:func:`compositor.eval.metrics.compare`), makes an
:class:`~compositor.eval.records.EvalRecord` of each and calls
:func:`write_report`; everything here is a pure function of those records
and arrays, so it is tested without a renderer.

``report.md`` has one table per (scene, size, reference radius, rays):
every metric, the best value of each column in bold, and the Pareto-optimal
rows (time against ``metric``, RMSE by default) marked.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from compositor.cachedir import atomic_write
from compositor.errors import UsageError
from compositor.eval.metrics import HIGHER_IS_BETTER, METRIC_NAMES
from compositor.eval.pareto import record_front
from compositor.eval.records import EvalRecord, write_report_json

#: Column formats of the Markdown table.
_FORMATS = {"gpu_ms": "{:.2f}", "rmse": "{:.4f}", "mae": "{:.4f}", "psnr": "{:.2f}",
            "ssim": "{:.4f}", "flip": "{:.4f}"}
_HEADERS = {"gpu_ms": "GPU ms", "rmse": "RMSE", "mae": "MAE", "psnr": "PSNR dB",
            "ssim": "SSIM", "flip": "FLIP"}


@dataclass
class ReportFiles:
    json: Path
    markdown: Path
    pareto: Path
    sheet: Path | None


def _fmt(name: str, v: float) -> str:
    if isinstance(v, float) and math.isnan(v):
        return "n/a"
    if isinstance(v, float) and math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return _FORMATS[name].format(v)


def _group(records: Sequence[EvalRecord]) -> dict[tuple, list[int]]:
    groups: dict[tuple, list[int]] = {}
    for i, r in enumerate(records):
        groups.setdefault((r.scene, tuple(r.size), r.radius, r.rays, r.space), []).append(i)
    return groups


def markdown_table(records: Sequence[EvalRecord], metric: str = "rmse") -> str:
    """The records as Markdown: one table per scene/size/reference, best values in bold."""
    if metric not in METRIC_NAMES:
        raise UsageError(f"unknown error metric '{metric}'; expected one of "
                         f"{', '.join(METRIC_NAMES)}")
    out: list[str] = []
    for (scene, size, radius, rays, space), idx in _group(records).items():
        rs = [records[i] for i in idx]
        front = set(record_front(rs, metric))
        timing = sorted({r.timing for r in rs if r.timing})
        out.append(f"## {scene}, {size[0]}x{size[1]}")
        out.append("")
        out.append(f"Reference: radius {radius:g}, {rays} rays per pixel. Metrics in {space} "
                   f"space over the pixels with geometry. Time: median GPU ms per frame"
                   + (f" ({', '.join(timing)})" if timing else "") + ". Pareto: on the "
                   f"front of time against {metric.upper()}.")
        out.append("")
        cols = ["gpu_ms", *METRIC_NAMES]
        best = {}
        for c in cols:
            vals = [r.metric(c) for r in rs if math.isfinite(r.metric(c))]
            if vals:
                best[c] = max(vals) if c in HIGHER_IS_BETTER else min(vals)
        out.append("| technique | filter | " + " | ".join(_HEADERS[c] for c in cols)
                   + " | Pareto |")
        out.append("|---|---|" + "---:|" * len(cols) + ":---:|")
        for k, r in enumerate(rs):
            cells = []
            for c in cols:
                v = r.metric(c)
                text = _fmt(c, v)
                if c in best and v == best[c]:
                    text = f"**{text}**"
                cells.append(text)
            note = " (NaN/Inf: %d px)" % r.nonfinite if r.nonfinite else ""
            out.append(f"| {r.technique}{note} | {r.filter} | " + " | ".join(cells)
                       + f" | {'yes' if k in front else ''} |")
        out.append("")
        out += _distribution_lines(rs)
    return "\n".join(out)


def _distribution_lines(records: Sequence[EvalRecord]) -> list[str]:
    """Where each technique's sample directions came from (records that say)."""
    from compositor.eval.distributions import technique_base

    by: dict[str, list[str]] = {}
    for r in records:
        if r.distribution:
            names = by.setdefault(r.distribution, [])
            base = technique_base(r.technique)
            if base not in names:
                names.append(base)
    if not by:
        return []
    return (["Sample directions:", ""]
            + [f"- {', '.join(names)}: {dist}" for dist, names in by.items()] + [""])


def markdown_report(records: Sequence[EvalRecord], metric: str = "rmse",
                    title: str = "SSAO evaluation: error against run time",
                    images: Sequence[str] = ()) -> str:
    parts = [f"# {title}", ""]
    if not records:
        parts += ["No records.", ""]
    parts.append(markdown_table(records, metric))
    for img in images:
        parts += [f"![{Path(img).stem}]({Path(img).name})", ""]
    return "\n".join(parts)


def _sheet_label(label: str, record: EvalRecord | None) -> str:
    if record is None:
        return label
    return f"{label}\nRMSE {_fmt('rmse', record.rmse)}, {_fmt('gpu_ms', record.gpu_ms)} ms"


def _no_occlusion(records: Sequence[EvalRecord], reference: np.ndarray | None,
                  metric: str) -> float | None:
    """The metric of "no occlusion found" (AO = 1 wherever the reference has
    geometry), in the records' comparison space; None without a reference."""
    if reference is None or not records:
        return None
    from compositor.eval.metrics import compare

    m = compare(np.ones_like(reference, dtype=np.float32), reference, space=records[0].space)
    return float(getattr(m, metric))


def write_report(records: Sequence[EvalRecord], out_dir: str | Path, *,
                 reference: np.ndarray | None = None,
                 results: Sequence[tuple[str, np.ndarray]] | None = None,
                 metric: str = "rmse", title: str | None = None) -> ReportFiles:
    """Write report.json, report.md, pareto.png and (given the images) sheet.png.

    ``results`` are (label, image) pairs, in the order of the contact sheet.
    """
    from compositor.eval.plots import contact_sheet, pareto_plot

    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot create report folder '{out}': {exc.strerror or exc}") from None
    j = write_report_json(out / "report.json", records)
    p = pareto_plot(records, out / "pareto.png", metric=metric,
                    no_occlusion=_no_occlusion(records, reference, metric))
    sheet = None
    if reference is not None and results is not None:
        by_label = {r.label: r for r in records}
        labelled = [(_sheet_label(label, by_label.get(label)), img) for label, img in results]
        sheet = contact_sheet(reference, labelled, out / "sheet.png", title=title or "")
    images = [p.name] + ([sheet.name] if sheet else [])
    md = out / "report.md"
    text = markdown_report(records, metric, images=images,
                           **({"title": title} if title else {})) + "\n"
    atomic_write(md, lambda f: f.write(text.encode("utf-8")), output=True)
    return ReportFiles(j, md, p, sheet)
