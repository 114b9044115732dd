"""Stencil passes: ``pass stencil`` marks pixels through a draw and limits a
later draw of its target to them, on a depth-stencil buffer the target gets
for it; the images against masks computed in numpy."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from compositor.api import Resources

CFG = Path(__file__).resolve().parents[1] / "data" / "passes" / "resources.cfg"
SIZE = (32, 16)
FILL = np.array([1.0, 0.5, 0.25, 1.0], np.float32)
CLEAR = np.array([0.0, 0.0, 0.0, 1.0], np.float32)


@pytest.fixture(scope="module")
def res(glctx):
    r = Resources.from_cfg(CFG, context=glctx)
    assert not [d for d in r.diagnostics() if d.severity == "error"]
    yield r
    r.release()


def disc(w: int, h: int) -> np.ndarray:
    """Pixels whose centre lies within 6.5 of (20, 10) (disc_fp.glsl with the
    material's parameters), row 0 the bottom one as GL counts."""
    x, y = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
    return np.hypot(x - 20.0, y - 10.0) <= 6.5


def expected(inside: np.ndarray) -> np.ndarray:
    return np.where(inside[..., None], FILL, CLEAR)


@pytest.mark.parametrize("chain, where", [("Test/Stencil/Disc", "in"),
                                          ("Test/Stencil/Outside", "out")])
def test_a_stencil_pass_limits_a_later_quad_to_the_marked_pixels(res, chain, where):
    mask = disc(*SIZE)
    assert 0 < mask.sum() < mask.size
    want = expected(mask if where == "in" else ~mask)
    with res.compile(chain, SIZE) as g:
        for _ in range(3):              # the state must not leak from one frame to the next
            image = g.render().image[::-1]          # row 0 at the bottom, as the mask
            np.testing.assert_array_equal(image, want)


def test_the_frame_graph_keeps_and_orders_the_marking_passes(res):
    plan = res.plan("Test/Stencil/Disc", SIZE)
    assert not plan.culled_passes
    rt = plan.texture("Test/Stencil/Disc:rt")
    assert rt.depth is not None and rt.depth.desc.storage == "depth24s8"
    by = {p.name.split(":", 1)[1]: p for p in plan.passes}
    mark, fill = by["rt#2:render_quad"], by["rt#4:render_quad"]
    second = by["rt#3:stencil"]
    # the marking quad writes stencil values; the second stencil pass reads
    # them and the fill reads that pass's version: nothing in between culls
    (marked,) = [v for v in mark.writes if v.surface is rt.depth]
    assert second in marked.readers
    (limited,) = [v for v in second.writes if v.surface is rt.depth]
    assert fill in limited.readers
    # the fill writes only where the test passes: a partial write
    (colour,) = [v for v in fill.writes if v.surface is rt.surfaces[0]]
    assert colour.base is not None
    assert fill.payload.stencil.comp_func == "equal"
    assert mark.payload.stencil.pass_op == "replace"


def test_a_target_without_stencil_passes_keeps_its_depth_format(res):
    plan = res.plan("Test/Compute/Ramp", SIZE)
    assert all(s.desc.storage != "depth24s8" for s in plan.surfaces)
