"""The report's pictures: the Pareto plot of error against time, and the contact sheet.

Pure functions of records and arrays that write a PNG with matplotlib's Agg
backend (no display needed) and return its path.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Sequence

import numpy as np

from compositor.cachedir import atomic_write
from compositor.eval.metrics import error_map
from compositor.eval.pareto import error_axis, record_front
from compositor.eval.records import EvalRecord

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Colour of pixels with no geometry, distinct from any grey level.
BACKGROUND_COLOUR = "#23395d"
#: Colour of result pixels that are NaN/Inf where the reference has geometry.
NONFINITE_COLOUR = "#00e5ff"
_MARKERS = "osD^vP*Xph<>"


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _axis_label(metric: str) -> str:
    return {"rmse": "RMSE", "mae": "MAE", "psnr": "PSNR (dB)", "ssim": "1 - SSIM",
            "flip": "FLIP"}.get(metric, metric)


def pareto_figure(records: Sequence[EvalRecord], metric: str = "rmse",
                  title: str | None = None, no_occlusion: float | None = None
                  ) -> "Figure":
    """The figure of :func:`pareto_plot` (matplotlib ``Figure``, not saved).

    Colour = technique, marker = filter, both in legends outside the axes;
    only the points of the Pareto front carry a text label, placed where it
    overlaps no other label (a grid of 24 labelled points is unreadable).
    ``no_occlusion``: the metric of "no occlusion found" (AO = 1 everywhere),
    drawn as a dashed line: what a technique has to beat at all.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9.5, 5.5), dpi=120)
    techniques = list(dict.fromkeys(r.technique for r in records))
    filters = list(dict.fromkeys(r.filter for r in records))
    cmap = plt.get_cmap("tab10" if len(techniques) <= 10 else "tab20")
    xs = np.array([r.gpu_ms for r in records], dtype=float)
    ys = np.array([r.metric(metric) if metric in ("psnr",) else error_axis(r, metric)
                   for r in records], dtype=float)
    ok = np.isfinite(xs) & np.isfinite(ys)
    for i, r in enumerate(records):
        if not ok[i]:
            continue
        ax.scatter(xs[i], ys[i], s=42, zorder=3,
                   color=cmap(techniques.index(r.technique) % cmap.N),
                   marker=_MARKERS[filters.index(r.filter) % len(_MARKERS)],
                   edgecolors="black", linewidths=0.5)
    handles = []
    front = [i for i in record_front(records, metric) if ok[i]]
    if front:
        fx, fy = xs[front], ys[front]
        # The staircase: from each front point right to the next one's x, then down.
        sx = np.repeat(fx, 2)[1:]
        sy = np.repeat(fy, 2)[:-1]
        if len(front) == 1:
            sx, sy = fx, fy
        handles += ax.plot(sx, sy, color="crimson", lw=1.4, zorder=2, label="Pareto front")
        ax.scatter(fx, fy, s=140, facecolors="none", edgecolors="crimson", lw=1.4, zorder=2)
    if no_occlusion is not None and math.isfinite(no_occlusion):
        y0 = no_occlusion if metric == "psnr" else (
            1.0 - no_occlusion if metric == "ssim" else no_occlusion)
        handles.append(ax.axhline(y0, color="dimgray", ls="--", lw=1.0, zorder=1,
                                  label=f"no occlusion found (AO = 1): {no_occlusion:.4g}"))
    if ok.any() and xs[ok].min() > 0 and xs[ok].max() / xs[ok].min() > 20.0:
        ax.set_xscale("log")
    if metric == "psnr":
        ax.invert_yaxis()  # better (higher PSNR) is down, like the other metrics
    ax.set_xlabel("GPU time per frame (ms, median)")
    ax.set_ylabel(_axis_label(metric) + "  (lower is better)" if metric != "psnr"
                  else "PSNR (dB, higher is better: axis inverted)")
    if title is None and records:
        r0 = records[0]
        title = (f"{r0.scene} {r0.size[0]}x{r0.size[1]}: error against time "
                 f"(reference r={r0.radius:g}, {r0.rays} rays/px, {r0.space})")
    ax.set_title(title or "error against time", fontsize=10)
    ax.grid(True, alpha=0.3)
    if not ok.any():
        ax.text(0.5, 0.5, "no record with a finite time and error", transform=ax.transAxes,
                ha="center", va="center")
    # Legends outside the axes, on the right: they never cover a point or a label.
    from matplotlib.lines import Line2D

    tech_handles = [Line2D([], [], ls="", marker="o", markersize=7, markeredgecolor="black",
                           markeredgewidth=0.5, color=cmap(i % cmap.N), label=t)
                    for i, t in enumerate(techniques)]
    filter_handles = [Line2D([], [], ls="", marker=_MARKERS[i % len(_MARKERS)], markersize=7,
                             color="lightgray", markeredgecolor="black", markeredgewidth=0.5,
                             label=f) for i, f in enumerate(filters)]
    legends = []
    for hs, name, anchor in ((tech_handles, "technique", 1.0), (filter_handles, "filter", 0.55),
                             (handles, None, 0.12)):
        if hs:
            legends.append(ax.legend(handles=hs, title=name, fontsize=7, title_fontsize=7,
                                     loc="upper left", bbox_to_anchor=(1.02, anchor),
                                     borderaxespad=0.0))
            ax.add_artist(legends[-1])
    # the right quarter of the figure holds the legends
    fig.tight_layout(rect=(0.0, 0.0, 0.74, 1.0))
    _place_labels(fig, ax, [(xs[i], ys[i], records[i].label) for i in front],
                  np.column_stack([xs[ok], ys[ok]]))
    return fig


#: Where a label may sit relative to its point, in points, tried in order.
_LABEL_OFFSETS = [(5, 5), (5, -12), (-5, 5), (-5, -12), (8, 14), (8, -22), (-8, 14),
                  (-8, -22), (12, -2), (-12, -2), (5, 24), (5, -32)]


def _place_labels(fig, ax, points: Sequence[tuple[float, float, str]],
                  markers: np.ndarray) -> list:
    """Text labels at the first offset where the label overlaps no label placed
    before it and no marker, and stays inside the axes (else the offset that
    covers the fewest markers)."""
    from matplotlib.transforms import Bbox

    renderer = fig.canvas.get_renderer()
    inside = ax.get_window_extent(renderer)
    pad = 6.0 * fig.dpi / 72.0          # a marker's half-size, in pixels
    dots = ax.transData.transform(markers) if len(markers) else np.zeros((0, 2))

    def covered(box: Bbox) -> int:
        return int(np.sum((dots[:, 0] > box.x0 - pad) & (dots[:, 0] < box.x1 + pad)
                          & (dots[:, 1] > box.y0 - pad) & (dots[:, 1] < box.y1 + pad)))
    placed: list = []
    boxes: list = []
    for x, y, text in points:
        best: tuple | None = None
        for dx, dy in _LABEL_OFFSETS:
            label = ax.annotate(text, (x, y), xytext=(dx, dy), textcoords="offset points",
                                fontsize=7, zorder=4, ha="left" if dx >= 0 else "right",
                                bbox={"boxstyle": "round,pad=0.15", "fc": "white",
                                      "ec": "none", "alpha": 0.8})
            box = label.get_window_extent(renderer)
            label.remove()
            if any(box.overlaps(b) for b in boxes) or not (
                    inside.contains(box.x0, box.y0) and inside.contains(box.x1, box.y1)):
                continue
            score = covered(box)
            if best is None or score < best[0]:
                best = (score, dx, dy)
            if score == 0:
                break
        dx, dy = (best[1], best[2]) if best is not None else _LABEL_OFFSETS[0]
        label = ax.annotate(text, (x, y), xytext=(dx, dy), textcoords="offset points",
                            fontsize=7, zorder=4, ha="left" if dx >= 0 else "right",
                            bbox={"boxstyle": "round,pad=0.15", "fc": "white",
                                  "ec": "none", "alpha": 0.8})
        placed.append(label)
        boxes.append(label.get_window_extent(renderer))
    return placed


def pareto_plot(records: Sequence[EvalRecord], path: str | Path, metric: str = "rmse",
                title: str | None = None, no_occlusion: float | None = None) -> Path:
    """Error against GPU time, the Pareto front drawn and labelled, written as PNG
    (see :func:`pareto_figure`). The y axis is the error to minimise (``-PSNR``
    is plotted as PSNR with the axis inverted)."""
    plt = _pyplot()
    path = Path(path)
    fig = pareto_figure(records, metric, title, no_occlusion)
    try:
        atomic_write(path, lambda f: fig.savefig(f, format="png"), output=True)
    finally:
        plt.close(fig)
    return path


def downsample(image: np.ndarray, max_side: int) -> np.ndarray:
    """Block-average (ignoring NaN) by the smallest integer factor that fits ``max_side``."""
    h, w = image.shape
    f = max(1, math.ceil(max(h, w) / max_side))
    if f == 1:
        return image
    hh, ww = (h // f) * f, (w // f) * f
    blocks = image[:hh, :ww].reshape(hh // f, f, ww // f, f)
    finite = np.isfinite(blocks)
    count = finite.sum(axis=(1, 3))
    total = np.where(finite, blocks, 0.0).sum(axis=(1, 3))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, total / np.maximum(count, 1), np.nan)


def nice_ceiling(x: float) -> float:
    """The smallest of 1, 2, 5 x 10^k that is >= x (x > 0)."""
    if not (x > 0.0 and math.isfinite(x)):
        return 1.0
    k = math.floor(math.log10(x))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10.0 ** k >= x * (1 - 1e-12):
            return m * 10.0 ** k
    return 10.0 ** (k + 1)


def error_scale(reference: np.ndarray, results: Sequence[np.ndarray],
                percentile: float = 99.0) -> float:
    """A shared heat-map scale: the nice ceiling of the worst results' error percentile."""
    mask = np.isfinite(reference)
    worst = 0.0
    for res in results:
        e = error_map(res, reference)[mask]
        e = e[np.isfinite(e)]
        if e.size:
            worst = max(worst, float(np.percentile(e, percentile)))
    return max(0.01, nice_ceiling(worst)) if worst > 0 else 0.01


def contact_sheet(reference: np.ndarray, results: Sequence[tuple[str, np.ndarray]],
                  path: str | Path, *, scale: float | None = None, pairs_per_row: int = 3,
                  max_panel: int = 400, title: str = "") -> Path:
    """The reference, then each result beside its error heat map ``|result - reference|``.

    Grey panels show AO in [0, 1] (written as is, like the SSAO sample);
    heat maps share one scale (``scale``, default :func:`error_scale`), so
    they compare across results. Background is drawn in a dark blue, and
    result pixels that are NaN/Inf where the reference has geometry in cyan.
    """
    plt = _pyplot()
    path = Path(path)
    ref = np.asarray(reference, dtype=np.float64)
    scale = scale if scale is not None else error_scale(ref, [r for _, r in results])
    cells = 1 + len(results)
    cols = 2 * max(1, pairs_per_row)
    rows = math.ceil(cells / max(1, pairs_per_row))
    h, w = ref.shape
    panel_w = 3.0
    panel_h = panel_w * h / w + 0.45
    title_h = 0.45 if title else 0.0      # inches kept free above the panels
    fig_h = panel_h * rows + 0.4 + title_h
    fig, axes = plt.subplots(rows, cols, figsize=(panel_w * cols, fig_h), dpi=100,
                             squeeze=False)
    for ax in axes.flat:
        ax.axis("off")
    grey = plt.get_cmap("gray").with_extremes(bad=BACKGROUND_COLOUR)
    heat = plt.get_cmap("inferno").with_extremes(bad=BACKGROUND_COLOUR, over=NONFINITE_COLOUR)
    mask = np.isfinite(ref)

    def show_ao(ax, img, label):
        ax.imshow(np.ma.masked_invalid(downsample(img, max_panel)), cmap=grey, vmin=0.0,
                  vmax=1.0, interpolation="nearest")
        ax.set_title(label, fontsize=8)

    show_ao(axes[0, 0], ref, "reference")
    # The first pair's second cell: the heat-map scale, as a colour bar.
    cax = axes[0, 1]
    cax.axis("on")
    cax.set_box_aspect(0.12)  # a strip, not a square
    grad = np.linspace(0.0, scale, 256)[None, :]
    cax.imshow(grad, cmap=heat, vmin=0.0, vmax=scale, aspect="auto",
               extent=(0.0, scale, 0.0, 1.0))
    cax.set_yticks([])
    cax.set_title(f"|error| scale (0 to {scale:g}); cyan = NaN/Inf", fontsize=8)
    cax.tick_params(labelsize=7)
    for k, (label, res) in enumerate(results, start=1):
        r, c = divmod(k, max(1, pairs_per_row))
        res = np.asarray(res, dtype=np.float64)
        show_ao(axes[r, 2 * c], np.where(mask, res, np.nan), label)
        err = error_map(res, ref)
        inside = err[mask]
        inside = inside[np.isfinite(inside)]
        mean = float(np.mean(inside)) if inside.size else math.nan
        # Clip to the scale; NaN/Inf results become "over" (cyan), background stays NaN.
        shown = np.where(mask & ~np.isfinite(res), 2.0 * scale, np.minimum(err, scale))
        axes[r, 2 * c + 1].imshow(np.ma.masked_invalid(downsample(shown, max_panel)),
                                  cmap=heat, vmin=0.0, vmax=scale, interpolation="nearest")
        axes[r, 2 * c + 1].set_title(f"|error|, mean {mean:.4f}", fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10, y=1.0 - 0.1 / fig_h, va="top")
    # tight_layout ignores the suptitle: keep its strip out of the panels' area.
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 1.0 - title_h / fig_h))
    try:
        atomic_write(Path(path), lambda f: fig.savefig(f, format="png"), output=True)
    finally:
        plt.close(fig)
    return Path(path)
