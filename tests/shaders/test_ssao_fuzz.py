"""Arbitrary G-buffers and parameters never give NaN, Inf or values outside [0, 1].

Hypothesis draws whole G-buffer images of raw float32 values -- NaN, +-Inf,
denormals, huge and negative numbers mixed with plausible ones -- and slider
values far outside their ranges; every technique and filter must still write
accessibility in [0, 1].
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ssao_scenes import CORNELL_CAMERA, GBuffer, render, room
from ssao_techniques import FILTERS, TECHNIQUES, run_filter, run_technique

SIZE = (16, 12)

# Every special value is exactly a float32 (hypothesis rejects array elements that
# change when stored, since 6.1xx); the subnormals +-1e-40 are kept on purpose, as
# the float32 subnormals nearest to them.
_SPECIAL = [np.nan, np.inf, -np.inf, 0.0, -0.0, 1e-40, -1e-40, 1e38, -1e38, 1.0, -1.0, 0.05, 1e-7]
_special = st.sampled_from([float(np.float32(v)) for v in _SPECIAL])
_values = st.one_of(_special, st.floats(width=32, allow_nan=True, allow_infinity=True))


def _gbuffer_arrays():
    return arrays(np.float32, (SIZE[1], SIZE[0], 4), elements=_values)


def _slider():
    return st.one_of(_special, st.floats(-1e6, 1e6, width=32))


FUZZ = settings(max_examples=25, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])


def _check(a: np.ndarray) -> None:
    assert np.all(np.isfinite(a)), "NaN or Inf out"
    assert a.min() >= 0.0 and a.max() <= 1.0


@pytest.mark.parametrize("name", list(TECHNIQUES))
@FUZZ
@given(data=_gbuffer_arrays())
def test_technique_on_arbitrary_gbuffer(runner, name, data):
    gbuf = GBuffer(data, np.zeros_like(data), CORNELL_CAMERA)
    _check(run_technique(runner, name, gbuf))


@pytest.mark.parametrize("name", list(TECHNIQUES))
@FUZZ
@given(values=st.lists(_slider(), min_size=8, max_size=8))
def test_technique_with_arbitrary_parameters(runner, name, values):
    gbuf = render(CORNELL_CAMERA, *SIZE, room())
    params = dict(zip(TECHNIQUES[name].params, values))
    _check(run_technique(runner, name, gbuf, **params))


@pytest.mark.parametrize("name", FILTERS)
@FUZZ
@given(data=_gbuffer_arrays(), occ=arrays(np.float32, (SIZE[1], SIZE[0]), elements=_values))
def test_filter_on_arbitrary_inputs(runner, name, data, occ):
    gbuf = GBuffer(data, np.zeros_like(data), CORNELL_CAMERA)
    _check(run_filter(runner, name, occ, gbuf))
