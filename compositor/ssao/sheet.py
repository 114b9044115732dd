"""Contact sheets of the SSAO sample: every technique x filter in one image.

As the seed's Figures 3 and 4: one row per technique, one column per
filter, each cell the chain's output at the same size, labelled; optionally
the ray-traced reference as an extra column, shown as the techniques show
accessibility (background white, as they write 1 there).

The sheet takes the reference as an image its caller baked
(``compositor sheet --reference`` bakes it with
:func:`compositor.eval.reference.bake_reference`): ``eval`` scores the SSAO
sample, so ``ssao`` imports nothing of ``eval``.

:func:`render_cells` renders the cells (float32 images); :func:`compose`
lays them out with labels (Pillow); :func:`make_sheet` does both.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np

from compositor.errors import UsageError
from compositor.frontend.catalog import Catalog
from compositor.scene.model import Scene
from compositor.ssao.chains import Cell

LABEL_HEIGHT = 18       # pixels of a column header line
ROW_LABEL_WIDTH = 118   # pixels of the row-label column
MARGIN = 4
BACKGROUND = (255, 255, 255)
INK = (0, 0, 0)
REFERENCE = "reference"


@dataclass
class SheetImage:
    """The composed sheet and what went into it."""

    image: np.ndarray                     # (H, W, 3) uint8
    techniques: list[str]
    columns: list[str]                    # filters, then "reference" if shown
    cell_size: tuple[int, int]
    cells: dict[tuple[str, str], np.ndarray]   # (technique, column) -> float32 (h, w, 3)

    def cell_box(self, technique: str, column: str) -> tuple[int, int, int, int]:
        """(left, top, right, bottom) of a cell in the sheet, for checks and crops."""
        r = self.techniques.index(technique)
        c = self.columns.index(column)
        w, h = self.cell_size
        left = ROW_LABEL_WIDTH + MARGIN + c * (w + MARGIN)
        top = 2 * LABEL_HEIGHT + MARGIN + r * (h + MARGIN)
        return left, top, left + w, top + h


def reference_radius(catalog: Catalog, sets: Sequence[tuple[str, Any]] = ()) -> float:
    """The radius the reference column is baked with when none is given: a
    ``--set cSampleLengthWorldSpace``, else the materials' world-space sample
    length (their one default, the OGRE sample's slider)."""
    from compositor.ssao.chains import parameter_values
    from compositor.ssao.choices import sample_default

    given = parameter_values(sets).get("cSampleLengthWorldSpace")
    return given if given is not None else sample_default(catalog, "cSampleLengthWorldSpace")


def _to_rgb(image: np.ndarray) -> np.ndarray:
    """A float image (H, W, C) as float RGB in [0, 1]; one channel is grey."""
    a = np.asarray(image, dtype=np.float32)
    if a.ndim == 2:
        a = a[..., None]
    if a.shape[2] == 1:
        a = np.repeat(a, 3, axis=2)
    a = a[..., :3]
    return np.clip(np.nan_to_num(a, nan=1.0), 0.0, 1.0)


def render_cells(res, scene: Scene, cells: Sequence[Cell], size: tuple[int, int], *,
                 sets: Sequence[tuple[str, Any]] = (),
                 progress: Callable[[str], None] | None = None
                 ) -> dict[tuple[str, str], np.ndarray]:
    """The output of every cell's chain, float RGB (H, W, 3) in [0, 1]; a
    ``--set`` applies to the chains that have the parameter."""
    from compositor.ssao.chains import apply_sets, check_sets

    names = check_sets(res, cells, sets)
    out: dict[tuple[str, str], np.ndarray] = {}
    for cell, cell_names in zip(cells, names):
        if progress:
            progress(cell.label)
        with res.compile(cell.chain, size, timing="off") as g:
            apply_sets(g, sets, cell_names)
            out[(cell.technique, cell.filter)] = _to_rgb(g.render(scene).image)
    return out


def reference_cell(ao: np.ndarray) -> np.ndarray:
    """A baked reference (H, W), NaN = background, as a cell: AO grey,
    background white (1)."""
    a = np.asarray(ao, dtype=np.float32)
    return _to_rgb(np.where(np.isfinite(a), a, 1.0))


def _font():
    from PIL import ImageFont

    return ImageFont.load_default()


def compose(cells: dict[tuple[str, str], np.ndarray], techniques: Sequence[str],
            columns: Sequence[str], size: tuple[int, int], title: str = "") -> SheetImage:
    """Lay out the cells: a title line, column headers, a label per row."""
    from PIL import Image, ImageDraw

    w, h = size
    width = ROW_LABEL_WIDTH + MARGIN + len(columns) * (w + MARGIN)
    height = 2 * LABEL_HEIGHT + MARGIN + len(techniques) * (h + MARGIN)
    sheet = Image.new("RGB", (width, height), BACKGROUND)
    draw = ImageDraw.Draw(sheet)
    font = _font()
    if title:
        draw.text((MARGIN, 2), title, fill=INK, font=font)
    layout = SheetImage(np.zeros((1, 1, 3), np.uint8), list(techniques), list(columns),
                        (w, h), {})
    for c, col in enumerate(columns):
        left = ROW_LABEL_WIDTH + MARGIN + c * (w + MARGIN)
        draw.text((left + 2, LABEL_HEIGHT + 2), col, fill=INK, font=font)
    for t in techniques:
        top = layout.cell_box(t, columns[0])[1]
        draw.text((MARGIN, top + h // 2 - 6), t, fill=INK, font=font)
        for col in columns:
            img = cells.get((t, col))
            if img is None and col == REFERENCE:
                img = cells.get(("", REFERENCE))
            if img is None:
                continue
            left, top_, _, _ = layout.cell_box(t, col)
            tile = Image.fromarray((np.clip(img, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8))
            sheet.paste(tile, (left, top_))
    layout.image = np.asarray(sheet, dtype=np.uint8).copy()
    layout.cells = dict(cells)
    return layout


def make_sheet(res, scene: Scene, cells: Sequence[Cell], size: tuple[int, int],
               *, sets: Sequence[tuple[str, Any]] = (), reference: np.ndarray | None = None,
               title: str = "", progress: Callable[[str], None] | None = None) -> SheetImage:
    """Render every cell and compose the sheet; ``reference`` (a baked (H, W)
    AO at ``size``, NaN = background) adds the reference column."""
    images = render_cells(res, scene, cells, size, sets=sets, progress=progress)
    techniques = list(dict.fromkeys(c.technique for c in cells))
    columns = list(dict.fromkeys(c.filter for c in cells))
    if reference is not None:
        if tuple(reference.shape[:2]) != (size[1], size[0]):
            raise UsageError(f"the reference is {reference.shape[1]}x{reference.shape[0]}, "
                             f"the cells {size[0]}x{size[1]}")
        images[("", REFERENCE)] = reference_cell(reference)
        columns.append(REFERENCE)
    return compose(images, techniques, columns, size, title)
