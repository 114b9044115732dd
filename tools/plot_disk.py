"""The disk-sample figure (after the seed's Figure 1).

Left: one 32-sample Volumetric kernel (black) with its Voronoi regions in the
unit disk, over the uniform samples it was clustered from (green). Right: the
512 samples of the whole 4x4 tile, one colour per kernel, as the 4x4 box
filter sees them together.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from tools.cvt import voronoi_cells


def plot_disk_samples(points: np.ndarray, uniform: np.ndarray, union: np.ndarray,
                      path: str | Path, kernel_label: str = "tile pixel (0, 0)") -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 2, figsize=(10, 5), dpi=100)
    ax = axes[0]
    ax.scatter(uniform[:, 0], uniform[:, 1], s=0.6, c="#2ca02c", linewidths=0)
    for cell in voronoi_cells(points, segments=512):
        if len(cell) >= 3:
            closed = np.vstack([cell, cell[:1]])
            ax.plot(closed[:, 0], closed[:, 1], color="0.25", linewidth=0.6)
    ax.scatter(points[:, 0], points[:, 1], s=14, c="black", zorder=3)
    ax.set_title(f"one kernel ({kernel_label}): {len(points)} k-means samples (black)\n"
                 f"of {len(uniform)} uniform samples (green), Voronoi regions", fontsize=9)
    ax = axes[1]
    kernels = union.shape[0]
    cmap = plt.get_cmap("tab20")
    for k in range(kernels):
        ax.scatter(union[k, :, 0], union[k, :, 1], s=6, color=cmap(k % 20), linewidths=0)
    ax.set_title(f"the whole 4x4 tile: {kernels} kernels, {kernels * union.shape[1]} samples\n"
                 "(one colour per kernel)", fontsize=9)
    for ax in axes:
        ax.add_patch(Circle((0, 0), 1.0, fill=False, color="black", linewidth=0.8))
        ax.set_xlim(-1.05, 1.05)
        ax.set_ylim(-1.05, 1.05)
        ax.set_aspect("equal")
        ax.set_xticks([-1, 0, 1])
        ax.set_yticks([-1, 0, 1])
    fig.tight_layout()
    # no software/version metadata, so a rerun with the same matplotlib is byte-identical
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)
    return path
