"""Rendered images to records, and the tuning objective."""
from __future__ import annotations

import math

import numpy as np
import pytest

from compositor.eval.evaluate import Rendered, evaluate_images, tune_objective


def _ref():
    ref = np.linspace(0.2, 1.0, 12 * 16).reshape(12, 16)
    ref[:2] = np.nan
    return ref


def test_records_carry_metrics_time_and_the_reference_settings():
    ref = _ref()
    good = Rendered("HemisphereMC", "CrossBilateral", np.nan_to_num(ref, nan=0.0), 4.5,
                    timing="wall-clock", params={"samples": 32})
    off = Rendered("Crytek", "NoFilter", np.nan_to_num(ref, nan=0.0) - 0.1, 2.0)
    a, b = evaluate_images(ref, [good, off], scene="cornell", radius=2.0, rays=256)
    assert (a.technique, a.filter, a.gpu_ms, a.timing) == ("HemisphereMC", "CrossBilateral",
                                                           4.5, "wall-clock")
    assert a.rmse == 0.0 and a.psnr == math.inf and a.params == {"samples": 32}
    assert b.rmse == pytest.approx(0.1) and b.mae == pytest.approx(0.1)
    assert a.size == (16, 12) and a.scene == "cornell" and a.radius == 2.0 and a.rays == 256
    assert a.space == "linear"


def test_tune_objective_is_masked_mse():
    ref = _ref()
    res = np.nan_to_num(ref, nan=5.0) + 0.2            # background junk is ignored
    assert tune_objective(res, ref) == pytest.approx(0.04)
    res[5, 5] = np.nan                                  # a NaN is the worst answer
    assert tune_objective(res, ref) > 0.04
