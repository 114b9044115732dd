"""The report of a scene set: per scene, and aggregated over the scenes.

Same files as a one-scene report (:mod:`compositor.eval.report`):
``report.json`` (every record, plus ``aggregate``), ``report.md`` (the
aggregate table, then one table per scene and radius), ``pareto.png`` (the
aggregate: mean error against mean time per technique x filter) and
``sheet.png`` (the first case's contact sheet; every case's as
``sheet-N-NAME.png`` beside it).

The aggregate of a technique x filter is over the cases that evaluated it:
mean time, mean of each metric, and the worst PSNR with the case it came
from (the mean hides a scene where a technique breaks; the worst shows it).
"""
from __future__ import annotations

import math
import re
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from compositor.errors import UsageError
from compositor.eval.records import EvalRecord, _finite_or_none, report_json

if TYPE_CHECKING:
    from compositor.eval.scene_eval import CaseResult


@dataclass
class Aggregate:
    technique: str
    filter: str
    cases: int
    gpu_ms: float         # mean of the cases' median times
    rmse: float
    mae: float
    psnr: float           # mean PSNR, dB
    ssim: float
    flip: float
    worst_psnr: float
    worst_case: str       # "scene (radius)" of the worst PSNR

    @property
    def label(self) -> str:
        return f"{self.technique} / {self.filter}" if self.filter else self.technique

    def as_record(self, size: tuple[int, int], rays: int) -> EvalRecord:
        """A record of the means (for the Pareto plot and front)."""
        return EvalRecord(self.technique, self.filter, self.gpu_ms, self.rmse, self.mae,
                          self.psnr, self.ssim, self.flip, scene=f"mean of {self.cases} cases",
                          size=size, radius=math.nan, rays=rays)


def _case_name(r: EvalRecord) -> str:
    return f"{r.scene} (r={r.radius:g})"


def aggregate(records: Sequence[EvalRecord]) -> list[Aggregate]:
    """One :class:`Aggregate` per technique x filter, in first-seen order."""
    groups: dict[tuple[str, str], list[EvalRecord]] = {}
    for r in records:
        groups.setdefault((r.technique, r.filter), []).append(r)
    out = []
    for (technique, filt), rs in groups.items():
        def mean(name: str) -> float:
            return float(np.mean([r.metric(name) for r in rs]))

        worst = min(rs, key=lambda r: (r.psnr if not math.isnan(r.psnr) else -math.inf))
        out.append(Aggregate(technique, filt, len(rs), mean("gpu_ms"), mean("rmse"),
                             mean("mae"), mean("psnr"), mean("ssim"), mean("flip"),
                             worst.psnr, _case_name(worst)))
    return out


def _f(v: float, digits: int) -> str:
    return "n/a" if math.isnan(v) else ("inf" if math.isinf(v) else f"{v:.{digits}f}")


def aggregate_markdown(aggs: Sequence[Aggregate], metric: str = "rmse") -> str:
    from compositor.eval.pareto import record_front

    front = set(record_front([a.as_record((0, 0), 0) for a in aggs], metric))
    lines = ["| technique | filter | cases | mean GPU ms | mean RMSE | mean MAE | mean PSNR dB "
             "| worst PSNR dB | worst case | mean SSIM | mean FLIP | Pareto |",
             "|---|---|---:|---:|---:|---:|---:|---:|---|---:|---:|:---:|"]
    for i, a in enumerate(aggs):
        lines.append(f"| {a.technique} | {a.filter} | {a.cases} | {_f(a.gpu_ms, 2)} | "
                     f"{_f(a.rmse, 4)} | {_f(a.mae, 4)} | {_f(a.psnr, 2)} | "
                     f"{_f(a.worst_psnr, 2)} | {a.worst_case} | {_f(a.ssim, 4)} | "
                     f"{_f(a.flip, 4)} | {'yes' if i in front else ''} |")
    return "\n".join(lines)


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "-", text).strip("-") or "scene"


def write_set_report(results: Sequence["CaseResult"], out_dir: str | Path, *, metric: str = "rmse",
                     title: str, settings: dict[str, Any], how: str = "") -> dict[str, Path]:
    """Write the set's report files; ``results`` are
    :class:`~compositor.eval.scene_eval.CaseResult`; returns the paths by kind."""
    from compositor.eval.plots import contact_sheet, pareto_plot
    from compositor.eval.report import _sheet_label, markdown_table

    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot create report folder '{out}': {exc.strerror or exc}") from None
    records = [r for cr in results for r in cr.evaluation.records]
    aggs = aggregate(records)
    size = tuple(settings.get("size", (0, 0)))
    rays = int(settings.get("rays", 0))
    data = report_json(records)
    data["aggregate"] = [asdict(a) for a in aggs]
    data["settings"] = settings
    tuned = [cr.tuned.to_json() for cr in results if cr.tuned is not None]
    if tuned:
        data["tune"] = tuned
    files: dict[str, Path] = {}
    import json

    files["json"] = out / "report.json"
    files["json"].write_text(json.dumps(_finite_or_none(data), indent=2, allow_nan=False) + "\n",
                             encoding="utf-8")
    files["pareto"] = pareto_plot([a.as_record(size, rays) for a in aggs], out / "pareto.png",
                                  metric=metric, title=f"{title}: mean over the scenes")
    sheets = []
    for i, cr in enumerate(results):
        by_label = {r.label: r for r in cr.evaluation.records}
        labelled = [(_sheet_label(label, by_label.get(label)), img)
                    for label, img in cr.evaluation.results()]
        name = f"sheet-{i + 1}-{_slug(cr.case.name)}.png"
        sheets.append(contact_sheet(cr.reference.ao, labelled, out / name,
                                    title=f"{cr.case.label}"))
    if sheets:
        import shutil

        files["sheet"] = out / "sheet.png"
        shutil.copyfile(sheets[0], files["sheet"])
    md = [f"# {title}", "", f"{len(results)} cases: "
          + ", ".join(cr.case.label for cr in results) + ".", "",
          "## Aggregate over the scenes", "", aggregate_markdown(aggs, metric), "",
          f"![pareto]({files['pareto'].name})", "", markdown_table(records, metric)]
    md += [f"![{p.stem}]({p.name})" for p in sheets]
    if how:
        md += ["", how]
    for cr in results:
        if cr.tuned is not None:
            md += ["", f"### Tuning on {cr.case.label}", "", cr.tuned.markdown()]
    files["markdown"] = out / "report.md"
    files["markdown"].write_text("\n".join(md).rstrip("\n") + "\n", encoding="utf-8")
    return files
