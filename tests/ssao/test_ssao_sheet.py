"""``compositor sheet``: every technique x filter in one labelled image."""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from compositor.cli import main
from compositor.errors import UsageError
from compositor.eval.reference import bake_reference
from compositor.ssao.chains import grid
from compositor.ssao.sheet import REFERENCE, make_sheet
from ssao_run import chain_of, render


@pytest.fixture(scope="module")
def sheet(res, cornell):
    cells = grid(res.catalog, "HemisphereMC,Volumetric", "NoFilter,BoxFilter")
    return make_sheet(res, cornell, cells, (64, 48), title="test")


def test_layout(sheet):
    assert sheet.techniques == ["HemisphereMC", "Volumetric"]
    assert sheet.columns == ["NoFilter", "BoxFilter"]
    h, w = sheet.image.shape[:2]
    right, bottom = sheet.cell_box("Volumetric", "BoxFilter")[2:]
    assert right < w and bottom < h
    assert sheet.image.dtype == np.uint8 and sheet.image.shape[2] == 3


def test_cells_are_the_chains_outputs(res, cornell, sheet):
    for t in sheet.techniques:
        for f in sheet.columns:
            left, top, right, bottom = sheet.cell_box(t, f)
            cell = sheet.image[top:bottom, left:right].astype(np.float64) / 255.0
            img, _ = render(res, chain_of(t, f), (64, 48), cornell)
            np.testing.assert_allclose(cell, np.clip(img[..., :3], 0, 1), atol=0.5 / 255 + 1e-9)


def test_labels_are_drawn(sheet):
    # ink in the row-label column next to each row, and above each column
    for t in sheet.techniques:
        left, top, _, bottom = sheet.cell_box(t, sheet.columns[0])
        assert (sheet.image[top:bottom, :left] < 128).any(), t
    top = sheet.cell_box(sheet.techniques[0], sheet.columns[0])[1]
    assert (sheet.image[:top] < 128).any()


def test_reference_column(res, cornell, tmp_path, monkeypatch):
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path))
    cells = grid(res.catalog, "HemisphereMC", "NoFilter")
    ao = bake_reference(cornell, (32, 24), 2.0, 16).ao
    s = make_sheet(res, cornell, cells, (32, 24), reference=ao)
    assert s.columns == ["NoFilter", REFERENCE]
    left, top, right, bottom = s.cell_box("HemisphereMC", REFERENCE)
    ref = s.image[top:bottom, left:right]
    # the reference is grey AO with white background: darker inside the room
    assert ref.min() < 230 and ref.max() == 255
    with pytest.raises(UsageError, match="the reference is 16x12, the cells 32x24"):
        make_sheet(res, cornell, cells, (32, 24), reference=ao[::2, ::2])


def test_modulate_shows_colour(res, cornell):
    cells = grid(res.catalog, "HemisphereMC", "BoxFilter", modulate=True)
    s = make_sheet(res, cornell, cells, (32, 24))
    left, top, right, bottom = s.cell_box("HemisphereMC", "BoxFilter")
    cell = s.cells[("HemisphereMC", "BoxFilter")]
    lit, _ = render(res, chain_of("HemisphereMC", "BoxFilter", modulate=True), (32, 24), cornell)
    np.testing.assert_allclose(cell, np.clip(lit[..., :3], 0, 1), atol=1e-6)


def test_cli_writes_the_sheet(tmp_path, capsys):
    out = tmp_path / "sheet.png"
    rc = main(["sheet", "--sample", "cornell", "--size", "40x30", "--techniques",
               "Crytek,CreaseShading", "--filters", "NoFilter,SmartBoxFilter,BoxFilter",
               "--set", "cSampleCount=8", "-o", str(out)])
    assert rc == 0
    with Image.open(out) as im:
        w, h = im.size
    assert "2 techniques x 3 columns" in capsys.readouterr().out
    assert w > 3 * 40 and h > 2 * 30


@pytest.mark.parametrize("argv,message", [
    (["-o", "sheet.jpg"], "must end in .png"),
    (["--techniques", "Nope", "-o", "x.png"], "unknown technique Nope"),
    (["--modulate", "--rays", "0", "-o", "x.png"], "--rays must be at least 1"),
])
def test_cli_usage_errors(tmp_path, capsys, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    rc = main(["sheet", "--size", "16x12"] + argv)
    assert rc == 2 and message in capsys.readouterr().err
