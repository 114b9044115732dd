"""Evaluation records: one technique x filter on one scene, its time and its errors.

``report.json`` holds them as::

    {"format": "ogre-compositor/eval-report", "version": 1,
     "records": [{"technique": "HemisphereMC", "filter": "CrossBilateral",
                  "gpu_ms": 4.1, "rmse": 0.041, "mae": 0.03, "psnr": 27.7,
                  "ssim": 0.91, "flip": 0.05, "scene": "cornell",
                  "size": [800, 600], "radius": 2.0, "rays": 256, ...}, ...]}

Strict JSON: a non-finite number is written as ``null``. Reading it back,
a null PSNR with an RMSE of 0 is ``inf`` (a perfect match); every other null
is NaN (undefined, e.g. SSIM of an image smaller than its window).
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any, Iterable

from compositor.errors import UsageError
from compositor.eval.metrics import Metrics

REPORT_FORMAT = "ogre-compositor/eval-report"
REPORT_VERSION = 1


@dataclass
class EvalRecord:
    technique: str
    filter: str
    gpu_ms: float          # median time per frame, milliseconds (see ``timing``)
    rmse: float
    mae: float
    psnr: float
    ssim: float
    flip: float
    scene: str
    size: tuple[int, int]  # (width, height)
    radius: float          # the reference's radius of influence
    rays: int              # the reference's rays per pixel
    space: str = "linear"  # the metrics' space (compositor.eval.metrics)
    timing: str = ""       # how gpu_ms was measured: "gl-timer", "wall-clock", ...
    nonfinite: int = 0     # NaN/Inf pixels of the result inside the mask
    chain: str = ""        # the compositor chain evaluated, if not technique + filter
    params: dict[str, Any] = field(default_factory=dict)  # technique settings used
    distribution: str = ""  # where its sample directions came from (eval.distributions)

    @classmethod
    def from_metrics(cls, technique: str, filter: str, gpu_ms: float, metrics: Metrics, *,
                     scene: str, size: tuple[int, int], radius: float, rays: int,
                     **extra: Any) -> "EvalRecord":
        return cls(technique=technique, filter=filter, gpu_ms=float(gpu_ms),
                   rmse=metrics.rmse, mae=metrics.mae, psnr=metrics.psnr, ssim=metrics.ssim,
                   flip=metrics.flip, scene=scene, size=(int(size[0]), int(size[1])),
                   radius=float(radius), rays=int(rays), space=metrics.space,
                   nonfinite=metrics.nonfinite, **extra)

    @property
    def label(self) -> str:
        return f"{self.technique} / {self.filter}" if self.filter else self.technique

    def metric(self, name: str) -> float:
        if name not in ("gpu_ms", "rmse", "mae", "psnr", "ssim", "flip"):
            raise UsageError(f"unknown metric '{name}'")
        return float(getattr(self, name))

    def to_json(self) -> dict[str, Any]:
        d = asdict(self)
        d["size"] = list(self.size)
        return {k: _finite_or_none(v) for k, v in d.items()}

    @classmethod
    def from_json(cls, d: dict[str, Any], where: str = "report") -> "EvalRecord":
        known = {f.name for f in fields(cls)}
        missing = [n for n in ("technique", "filter", "gpu_ms", "rmse", "mae", "psnr", "ssim",
                               "flip", "scene", "size", "radius", "rays") if n not in d]
        if missing:
            raise UsageError(f"{where}: missing {', '.join(missing)}")
        kw = {k: v for k, v in d.items() if k in known}
        try:
            for k in ("gpu_ms", "rmse", "mae", "psnr", "ssim", "flip", "radius"):
                kw[k] = math.nan if kw[k] is None else float(kw[k])
            if d["psnr"] is None and kw["rmse"] == 0.0:
                kw["psnr"] = math.inf
            kw["size"] = (int(kw["size"][0]), int(kw["size"][1]))
            kw["rays"] = int(kw["rays"])
        except (TypeError, ValueError, IndexError, KeyError) as exc:
            raise UsageError(f"{where}: bad value ({exc})") from None
        return cls(**kw)


def _finite_or_none(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _finite_or_none(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_finite_or_none(x) for x in v]
    return v


def report_json(records: Iterable[EvalRecord]) -> dict[str, Any]:
    return {"format": REPORT_FORMAT, "version": REPORT_VERSION,
            "records": [r.to_json() for r in records]}


def write_report_json(path: str | Path, records: Iterable[EvalRecord]) -> Path:
    path = Path(path)
    text = json.dumps(report_json(records), indent=2, allow_nan=False)
    from compositor.cachedir import atomic_write
    data = (text + "\n").encode("utf-8")
    return atomic_write(path, lambda f: f.write(data), output=True)


def read_report_json(path: str | Path) -> list[EvalRecord]:
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise UsageError(f"cannot read '{path}': {exc.strerror or exc}") from None
    except json.JSONDecodeError as exc:
        raise UsageError(f"{path}:{exc.lineno}:{exc.colno}: not JSON: {exc.msg}") from None
    if not isinstance(data, dict) or data.get("format") != REPORT_FORMAT:
        raise UsageError(f"{path}: not an evaluation report (format '{REPORT_FORMAT}')")
    if data.get("version") != REPORT_VERSION:
        raise UsageError(f"{path}: report version {data.get('version')} is not "
                         f"{REPORT_VERSION}")
    return [EvalRecord.from_json(r, f"{path}: record {i}")
            for i, r in enumerate(data.get("records", []))]
