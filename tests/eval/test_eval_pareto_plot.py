"""pareto.png is readable (issue 9): no label overlaps another or a legend, the
legends cover no point, and the "no occlusion" baseline is drawn."""
from __future__ import annotations

import itertools
import json

import numpy as np
import pytest

from compositor.eval.metrics import compare
from compositor.eval.plots import pareto_figure
from compositor.eval.records import EvalRecord
from compositor.eval.report import write_report


def _records(n_techniques=6, n_filters=4, seed=1):
    """A full grid whose points crowd together, as evaluate's 24 do."""
    rng = np.random.default_rng(seed)
    ref = np.full((30, 40), 0.6)
    out = []
    for t, f in itertools.product(range(n_techniques), range(n_filters)):
        img = np.clip(ref + rng.normal(0, 0.05 + 0.01 * t + 0.002 * f, ref.shape), 0, 1)
        out.append(EvalRecord.from_metrics(f"Technique{t}", f"Filter{f}",
                                           10.0 + t + 0.3 * f, compare(img, ref),
                                           scene="s", size=(40, 30), radius=2.0, rays=16,
                                           timing="wall-clock"))
    return ref, out


def _extents(fig):
    renderer = fig.canvas.get_renderer()
    ax = fig.axes[0]
    labels = [t.get_window_extent(renderer) for t in ax.texts]
    from matplotlib.legend import Legend

    legends = [a.get_window_extent(renderer) for a in ax.artists if isinstance(a, Legend)]
    return ax.get_window_extent(renderer), labels, legends


def test_labels_overlap_nothing_and_legends_sit_outside():
    import matplotlib.pyplot as plt

    _, records = _records()
    fig = pareto_figure(records, no_occlusion=0.4)
    try:
        axes, labels, legends = _extents(fig)
        assert labels, "the Pareto front is labelled"
        for a, b in itertools.combinations(labels, 2):
            assert not a.overlaps(b)
        ax = fig.axes[0]
        dots = ax.transData.transform(np.concatenate([c.get_offsets() for c in ax.collections]))
        for box in labels:
            assert axes.contains(box.x0, box.y0) and axes.contains(box.x1, box.y1)
            assert not any(box.contains(x, y) for x, y in dots)     # hides no marker
            assert not any(box.overlaps(g) for g in legends)
        assert len(legends) == 3                # technique, filter, front + baseline
        width, height = fig.canvas.get_width_height()
        for g in legends:
            assert g.x0 >= axes.x1              # right of the axes: covers no point
            assert g.x1 <= width and g.y0 >= 0  # and inside the picture
    finally:
        plt.close(fig)


def test_the_no_occlusion_baseline_is_drawn():
    import matplotlib.pyplot as plt

    _, records = _records(2, 2)
    fig = pareto_figure(records, no_occlusion=0.4)
    try:
        lines = [ln for ln in fig.axes[0].lines if ln.get_linestyle() == "--"]
        assert len(lines) == 1 and np.allclose(lines[0].get_ydata(), 0.4)
        assert "no occlusion" in lines[0].get_label()
    finally:
        plt.close(fig)
    fig = pareto_figure(records)
    try:
        assert not [ln for ln in fig.axes[0].lines if ln.get_linestyle() == "--"]
    finally:
        plt.close(fig)


def test_write_report_draws_the_baseline_of_its_reference(tmp_path, monkeypatch):
    import compositor.eval.plots as plots

    ref, records = _records(2, 2)
    seen = {}
    real = plots.pareto_plot

    def spy(records, path, metric="rmse", title=None, no_occlusion=None):
        seen["no_occlusion"] = no_occlusion
        return real(records, path, metric, title, no_occlusion)

    monkeypatch.setattr(plots, "pareto_plot", spy)
    write_report(records, tmp_path, reference=ref)
    expected = compare(np.ones_like(ref), ref).rmse
    assert seen["no_occlusion"] == pytest.approx(expected)
    assert (tmp_path / "pareto.png").is_file()
    json.loads((tmp_path / "report.json").read_text())
