"""The seed techniques' two forms of one estimator agree.

HemisphereMC, Volumetric, Crytek and CreaseShading read as the papers when
compiled as they are (the plain loop over the samples); their programs set
``SSAO_UNROLLED 1`` (materials/SSAO/*.material), the llvmpipe-fast
specialisation: the default sample set unrolled over constants, plus the
general loop for other settings. Both run here on the same G-buffers with
the materials' defaults and with settings off the fast path.

Tolerance, and why: the two forms compute the same sums in a different
order from the same inputs (constants vs the texture's decoded texels, which
the generator wrote from one table; lengths by pow/exp2 vs binary powers of
q or fastExp2), so they differ by float rounding, except where a sample sits
on the edge of a test (in front of / behind a surface, above the tangent
plane, which pixel a step lands in) and rounding flips it: one sample of n
changes that pixel by up to 1/n. So: the mean difference below 1e-4, at
most 0.5% of the pixels differing by more than 1e-3, none by more than four
samples' worth. Measured here (llvmpipe, 160x120): with the defaults every
pixel agrees to 2e-5 (HemisphereMC and Volumetric to 3e-7); off the fast path
HemisphereMC (fastExp2 against pow lengths) flips one sample in 0.06% of the
pixels, Volumetric and Crytek run the same loop in both forms and agree
exactly. HorizonBased has one form, the plain loops (its written-out form
measured slower on llvmpipe, docs/ssao.md), which its program compiles.
"""
from __future__ import annotations

import numpy as np
import pytest

from ssao_harness import shader_source
from ssao_scenes import CORNELL_CAMERA, Sphere, render, room
from ssao_techniques import TECHNIQUES, run_technique

SEEDS = ("HemisphereMC", "Volumetric", "Crytek", "CreaseShading")
SIZE = (160, 120)

#: Settings off each technique's fast path: the unrolled form runs its
#: general loop there (fastExp2 lengths for HemisphereMC, ...).
OFF_FAST_PATH = {
    "HemisphereMC": {"cSampleCount": 24.0, "cSampleLengthExponent": 2.0},
    "Volumetric": {"cSampleCount": 48.0},
    "Crytek": {"cSampleCount": 20.0, "cIterativeScaling": 1.0},
    # its ring count is compile-time: another spacing, still the written-out rings
    "CreaseShading": {"cKernelSize": 5.0},
}


@pytest.fixture(scope="module")
def gbuffers():
    w, h = SIZE
    return {"room": render(CORNELL_CAMERA, w, h, room()),
            "spheres": render(CORNELL_CAMERA, w, h,
                              room() + [Sphere((2.0, 1.5, 1.0), 1.5),
                                        Sphere((-2.5, 1.0, -1.0), 1.0)])}


def _both(runner, name, gbuf, **settings):
    fast = run_technique(runner, name, gbuf, **settings)
    plain = run_technique(runner, name, gbuf, defines={"SSAO_UNROLLED": 0}, **settings)
    return fast, plain


def _agree(fast: np.ndarray, plain: np.ndarray, samples: int) -> None:
    assert np.isfinite(fast).all() and np.isfinite(plain).all()
    diff = np.abs(fast.astype(np.float64) - plain)
    assert diff.mean() < 1e-4, diff.mean()
    assert (diff > 1e-3).mean() <= 0.005, (diff > 1e-3).mean()
    # a flip is a few samples, never a different estimate
    assert diff.max() <= 4.0 / samples + 1e-3, diff.max()


def _samples(name: str, settings: dict) -> int:
    params = {**TECHNIQUES[name].params, **settings}
    if name == "CreaseShading":
        return 24
    return int(params["cSampleCount"])


def test_the_scripts_compile_the_unrolled_form_and_the_shader_alone_the_plain_one():
    for name in SEEDS:
        fragment = TECHNIQUES[name].fragment
        assert "#define SSAO_UNROLLED 1" in shader_source(fragment), name
        plain = shader_source(fragment, {"SSAO_UNROLLED": 0})
        assert "#define SSAO_UNROLLED 0" in plain and "#define SSAO_UNROLLED 1" not in plain
    # HorizonBased's program compiles its one form, with no define left to set
    assert "#define SSAO_UNROLLED" not in shader_source(TECHNIQUES["HorizonBased"].fragment)


@pytest.mark.parametrize("scene", ["room", "spheres"])
@pytest.mark.parametrize("name", SEEDS)
def test_the_two_forms_agree_with_the_defaults(runner, gbuffers, name, scene):
    fast, plain = _both(runner, name, gbuffers[scene])
    # the scene is occluded somewhere: the comparison is not of two blank images
    assert fast.min() < 0.9
    _agree(fast, plain, _samples(name, {}))


@pytest.mark.parametrize("name", SEEDS)
def test_the_two_forms_agree_off_the_fast_path(runner, gbuffers, name):
    settings = OFF_FAST_PATH[name]
    fast, plain = _both(runner, name, gbuffers["spheres"], **settings)
    default = run_technique(runner, name, gbuffers["spheres"])
    # the settings change the picture (so the general loop really ran)
    assert np.abs(fast - default).max() > 1e-2
    _agree(fast, plain, _samples(name, settings))
