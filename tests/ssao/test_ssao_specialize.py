"""The sample's GTAO through the executor: its script's counts are compiled
in (GTAOFP.glsl's ``#pragma compositor specialize``), a slider's new count
swaps the pass's program for that variant, and each is the picture of the
run-time loops at the same count (tests/shaders/test_ssao_gtao_specialized.py
holds the shader's forms to 1e-6; here the executor's path to them)."""
from __future__ import annotations

import numpy as np

from ssao_run import chain_of

SIZE = (160, 120)
#: A count just off a whole number: no whole-number define (#if cannot test
#: a float), so the run-time loops run, at the count it rounds to.
OFF_WHOLE = 2.0e-7


def _gtao_pass(g):
    return next(pp for pp in g.executor._all_prepared() if pp.material == "SSAO/GTAO")


def test_the_script_counts_are_compiled_in_and_a_slider_swaps_them(res, cornell):
    cache = res.caches.programs
    with res.compile(chain_of("GTAO"), SIZE) as g:
        pp = _gtao_pass(g)
        text = pp.cp.stages["fragment"].text
        assert "#define COMPOSITOR_SPEC_cSliceCount_INT 2\n" in text
        assert "#define COMPOSITOR_SPEC_cStepsPerSide_INT 8\n" in text
        default = g.render(cornell, time=0.0).image[..., 0].copy()
        g.set_param("cSliceCount", 3.0)
        three = g.render(cornell, time=0.0).image[..., 0].copy()
        assert "#define COMPOSITOR_SPEC_cSliceCount_INT 3\n" in pp.cp.stages["fragment"].text
        g.set_param("cSliceCount", 3.0 + OFF_WHOLE)
        assert "#define COMPOSITOR_SPEC_cSliceCount_INT " not in pp.cp.stages["fragment"].text
        loop = g.render(cornell, time=0.0).image[..., 0].copy()
        compiled = cache.compiled
        g.set_param("cSliceCount", 2.0)                 # back: the cached variant
        again = g.render(cornell, time=0.0).image[..., 0]
        assert cache.compiled == compiled
    assert np.abs(three - default).max() > 1e-2
    np.testing.assert_allclose(three, loop, rtol=0.0, atol=1e-6)
    np.testing.assert_array_equal(again, default)
