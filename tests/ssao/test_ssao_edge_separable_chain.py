"""SSAO/Post/EdgeAwareFilter/Separable through the executor: its two passes
run as the compositor declares them and give EdgeAwareFilter's picture
(both with the radius edge, the materials' default) to within what two edge
tests in place of one change (measured at 160x120 on the Cornell box, GTAO:
mean difference 0.0009, 99th percentile 0.026; against the 2D filter with
its radius edge off 0.0031 and 0.060: the edge is there), and
the scripts do not count it as one of the sample's filters."""
from __future__ import annotations

import numpy as np

from ssao_run import render

SIZE = (160, 120)
SEPARABLE = "SSAO/GBuffer,SSAO/GTAO,SSAO/Post/EdgeAwareFilter/Separable"


def test_the_separable_chain_renders_the_edge_aware_picture(res, cornell):
    sep, _ = render(res, SEPARABLE, SIZE, cornell)
    full, _ = render(res, "SSAO/GTAO/EdgeAwareFilter", SIZE, cornell)
    off, _ = render(res, "SSAO/GTAO/EdgeAwareFilter", SIZE, cornell,
                    params={"cRadiusTolerance": 0.0})
    raw, _ = render(res, "SSAO/GTAO/NoFilter", SIZE, cornell)
    sep, full, off, raw = sep[..., 0], full[..., 0], off[..., 0], raw[..., 0]
    assert np.all(np.isfinite(sep)) and sep.min() >= 0.0 and sep.max() <= 1.0
    diff = np.abs(sep - full)
    assert float(diff.mean()) < 0.003 and float(np.percentile(diff, 99)) < 0.05
    # the chain's passes get the radius edge (the materials' q and r)
    assert float(np.abs(sep - off).mean()) > 2 * float(diff.mean())
    # and it filters: the tile pattern the raw GTAO leaves is gone
    assert float(np.abs(sep - raw).mean()) > 5 * float(diff.mean())


def test_it_is_not_one_of_the_samples_filters(res):
    from compositor.ssao.choices import SampleChoices

    catalog = res.catalog
    assert "SSAO/Post/EdgeAwareFilter/Separable" in catalog.compositors
    assert "EdgeAwareFilter/Separable" not in SampleChoices.from_catalog(catalog).filters
