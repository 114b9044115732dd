"""The screen-space limit: the best any depth-buffer-only estimator can do.

For the evaluation's scene, camera, size and radius, the chain
``SSAO/Limit/DepthMarch/NoFilter`` (shaders/SSAO/ScreenSpaceLimitFP.glsl)
marches many cosine-weighted rays per pixel against the G-buffer up to r
and counts a ray blocked where it passes behind the visible surface by less
than a constant thickness t. It sees exactly what every technique sees, so
the error it leaves is the error of screen space itself; a technique's gap
to it is what better sampling could still win. Each thickness in
:data:`DEFAULT_THICKNESSES` (fractions of r; 0 = infinite, the height-field
assumption of horizon methods) is scored like a technique::

    limits = render_limits(res, scene, size, radius=spec, rays=128)
    records = evaluate_images(ref.ao, limits, scene=..., radius=..., rays=...)
    text = gap_markdown(technique_records, records)

Its time is that of an instrument (1 frame, thousands of fetches per
pixel), not of a technique, and is reported as such.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Sequence

from compositor.errors import UsageError
from compositor.eval.records import EvalRecord

if TYPE_CHECKING:
    from compositor.api import Resources
    from compositor.eval.evaluate import Rendered
    from compositor.eval.radius import RadiusSpec
    from compositor.scene.model import Scene

LIMIT_CHAIN = "SSAO/Limit/DepthMarch/NoFilter"
LIMIT_TECHNIQUE = "Screen-space limit"
#: Thicknesses as fractions of r; 0 is infinite.
DEFAULT_THICKNESSES = (1.0, 0.5, 0.25, 0.0)
DEFAULT_LIMIT_RAYS = 128
DEFAULT_LIMIT_STEPS = 32


def thickness_label(fraction: float) -> str:
    """``t = 0.5r``, or ``t = inf`` for 0."""
    return "t = inf" if fraction <= 0.0 else f"t = {fraction:g}r"


def parse_thicknesses(text: str | None) -> tuple[float, ...]:
    """``--limit-thickness 1,0.5,0.25,inf``: fractions of r (``inf`` or 0 = infinite)."""
    if not text:
        return DEFAULT_THICKNESSES
    out: list[float] = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        if part.lower() in ("inf", "infinite"):
            out.append(0.0)
            continue
        try:
            v = float(part)
        except ValueError:
            raise UsageError(f"--limit-thickness: '{part}' is not a number (a fraction of r, "
                             f"or inf)") from None
        if not math.isfinite(v) or v < 0.0:
            raise UsageError(f"--limit-thickness: {part} must be a finite fraction of r >= 0 "
                             f"(or inf)")
        out.append(0.0 if v == 0.0 else v)
    if not out:
        raise UsageError("--limit-thickness names no thickness")
    return tuple(out)


def render_limits(res: "Resources", scene: "Scene", size: tuple[int, int], *,
                  radius: "RadiusSpec", rays: int = DEFAULT_LIMIT_RAYS,
                  steps: int = DEFAULT_LIMIT_STEPS,
                  thicknesses: Sequence[float] = DEFAULT_THICKNESSES,
                  timing: str = "auto") -> list["Rendered"]:
    """One :class:`~compositor.eval.evaluate.Rendered` per thickness (one frame each)."""
    from compositor.eval.evaluate import Rendered, Target, render_target

    if rays < 1 or steps < 1:
        raise UsageError("the screen-space limit needs at least 1 ray and 1 step")
    out: list[Rendered] = []
    for t in thicknesses:
        target = Target(LIMIT_TECHNIQUE, thickness_label(t), LIMIT_CHAIN,
                        settings=(("cMarchThickness", float(t)), ("cRayCount", float(rays)),
                                  ("cRaySteps", float(steps))))
        out.append(render_target(res, target, scene, size, radius=radius, frames=1,
                                 timing=timing))
    return out


def best_limit(limits: Sequence[EvalRecord]) -> EvalRecord | None:
    """The limit record with the highest PSNR (the tightest bound)."""
    finite = [r for r in limits if math.isfinite(r.psnr)]
    return max(finite, key=lambda r: r.psnr) if finite else None


def gap_markdown(records: Sequence[EvalRecord], limits: Sequence[EvalRecord]) -> str:
    """The report's section: each limit's scores, and each technique's PSNR gap
    to the best constant-thickness limit (and to the infinite one)."""
    lines = ["## The screen-space limit", "",
             "Depth buffer only: cosine-weighted rays marched against the G-buffer up to r, "
             "blocked behind the visible surface within a thickness t "
             f"({limits[0].params.get('cRayCount', DEFAULT_LIMIT_RAYS):g} rays per pixel). "
             "No screen-space technique can do better than the best of these on average; the "
             "gap is what sampling and estimators could still win.", "",
             "| limit | PSNR dB | RMSE | SSIM |", "|---|---:|---:|---:|"]
    for r in limits:
        lines.append(f"| {r.filter} | {r.psnr:.2f} | {r.rmse:.4f} | {r.ssim:.4f} |")
    best = best_limit([r for r in limits if r.filter != thickness_label(0.0)]) \
        or best_limit(limits)
    if best is None or not records:
        return "\n".join(lines) + "\n"
    lines += ["", f"Gap to the best constant-thickness limit ({best.filter}, "
              f"{best.psnr:.2f} dB): technique PSNR minus the limit's.", "",
              "| technique | filter | PSNR dB | gap dB |", "|---|---|---:|---:|"]
    for r in sorted(records, key=lambda r: -r.psnr if math.isfinite(r.psnr) else math.inf):
        lines.append(f"| {r.technique} | {r.filter} | {r.psnr:.2f} | {r.psnr - best.psnr:+.2f} |")
    return "\n".join(lines) + "\n"
