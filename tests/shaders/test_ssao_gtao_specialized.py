"""GTAO and the visibility bitmask with their counts compiled in (``#pragma
compositor specialize cSliceCount cStepsPerSide``) are the pictures of their
run-time loops.

The executor compiles the material's counts in (compositor/gl/specialize.py);
GTAOFP.glsl then writes its slices out (up to GTAO_MAX_WRITTEN_SLICES) and
runs the steps as loops of constant count (written out up to
GTAO_MAX_WRITTEN_STEPS: measured slower, so 0 by default; the tests below
also hold the written-out steps to the loop's picture, as the knob exists).
Without the defines (OGRE, a count no literal holds) the run-time loops run.

Tolerance, and why not bit for bit: where the slices are written out, a
slice index is a constant, and the compiler folds what depends on it
(the slice angle's and the shared sequence's products) where the loop
multiplies and adds at run time, which llvmpipe may contract into a fused
multiply-add: a different rounding of the same sum. Measured here: 1.8e-7
at 2 x 8 (the written-out slices), 0 where both run loops (3 x 5, 16 x 32)
and at one slice. So every pixel within 1e-6, the same pixels NaN (none).
"""
from __future__ import annotations

import numpy as np
import pytest

from ssao_harness import shader_source, spec_defines
from ssao_scenes import CORNELL_CAMERA, Plane, Sphere, render, room
from ssao_techniques import run_technique
from test_ssao_gtao import CAMERA, R, SIZE

#: (slices, steps): the default, one slice, an odd pair, the clamped maxima,
#: past them (clamped), unset (0: the defaults).
COUNTS = [(1, 8), (2, 8), (3, 5), (16, 32), (20, 40), (0, 0)]


@pytest.fixture(scope="module")
def scenes():
    w, h = SIZE
    return {"corner": render(CAMERA, w, h, [Plane((0, 0, 0), (0, 1, 0)),
                                            Plane((0, 0, 0), (0, 0, 1)),
                                            Plane((0, 0, 0), (1, 0, 0))]),
            "spheres": render(CORNELL_CAMERA, w, h,
                              room() + [Sphere((2.0, 1.5, 1.0), 1.5),
                                        Sphere((-2.5, 1.0, -1.0), 1.0)])}


def _pair(runner, gbuf, slices, steps, extra=None, **settings):
    counts = dict(cSliceCount=float(slices), cStepsPerSide=float(steps))
    loop = run_technique(runner, "GTAO", gbuf, cSampleLengthWorldSpace=R, **counts, **settings)
    fixed = run_technique(runner, "GTAO", gbuf, cSampleLengthWorldSpace=R,
                          defines={**spec_defines(cSliceCount=slices, cStepsPerSide=steps),
                                   **(extra or {})}, **counts, **settings)
    return loop, fixed


def _agree(loop, fixed):
    assert np.array_equal(np.isnan(loop), np.isnan(fixed))
    assert loop.min() < 0.9                     # the scene occludes: not a blank pass
    np.testing.assert_allclose(fixed, loop, rtol=0.0, atol=1e-6)


def test_the_defines_take_the_written_out_form():
    fixed = shader_source("GTAOFP.glsl", spec_defines(cSliceCount=2, cStepsPerSide=8))
    assert "#define COMPOSITOR_SPEC_cSliceCount_INT 2" in fixed
    # the source declares the pragma where the executor finds it
    assert "#pragma compositor specialize cSliceCount cStepsPerSide" in shader_source("GTAOFP.glsl")


@pytest.mark.parametrize("sequence", [0.0, 1.0])
@pytest.mark.parametrize("slices, steps", COUNTS)
@pytest.mark.parametrize("scene", ["corner", "spheres"])
def test_compiled_counts_are_the_loops_picture(runner, scenes, scene, slices, steps, sequence):
    loop, fixed = _pair(runner, scenes[scene], slices, steps, cSequence=sequence)
    _agree(loop, fixed)


@pytest.mark.parametrize("slices, steps", [(1, 4), (2, 8), (3, 5)])
def test_written_out_steps_and_slices_are_the_loops_picture(runner, scenes, slices, steps):
    """The knobs' other forms (every step and slice written out) hold too."""
    loop, fixed = _pair(runner, scenes["spheres"], slices, steps,
                        extra={"GTAO_MAX_WRITTEN_STEPS": 32, "GTAO_MAX_WRITTEN_SLICES": 16})
    _agree(loop, fixed)


def test_other_counts_are_other_pictures(runner, scenes):
    """The compiled counts are used: 1 x 8 compiled in is not 2 x 8's picture."""
    _, two = _pair(runner, scenes["spheres"], 2, 8)
    _, one = _pair(runner, scenes["spheres"], 1, 8)
    assert np.abs(one - two).max() > 1e-2


@pytest.mark.parametrize("sequence", [0.0, 1.0])
@pytest.mark.parametrize("slices, steps", COUNTS)
@pytest.mark.parametrize("name", ["VisibilityBitmask", "VisibilityBitmaskBackFaces"])
def test_the_bitmask_with_compiled_counts_is_the_loops_picture(runner, scenes, name, slices,
                                                               steps, sequence):
    """VisibilityBitmask.glsl (both variants) compiles its counts in the same
    way: one or two slices written out, the steps a loop of constant count.
    Bit for bit: a sector count changes only when a sample's sector does,
    and the folded slice angle rounds alike here (measured: 0 everywhere)."""
    counts = dict(cSliceCount=float(slices), cStepsPerSide=float(steps), cSequence=sequence)
    gbuf = scenes["spheres"]
    loop = run_technique(runner, name, gbuf, **counts)
    fixed = run_technique(runner, name, gbuf, **counts,
                          defines=spec_defines(cSliceCount=slices, cStepsPerSide=steps))
    assert loop.min() < 0.9
    np.testing.assert_array_equal(fixed, loop)
    if (slices, steps) == (2, 8):
        assert "#pragma compositor specialize cSliceCount cStepsPerSide" in shader_source(
            f"{name}FP.glsl")
