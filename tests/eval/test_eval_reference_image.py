"""Reference images: per-pixel analytic AO, background, grazing views, determinism."""
from __future__ import annotations

import math

import numpy as np
import pytest

from eval_analytic import segment_area

from compositor.eval.reference import bake_reference
from compositor.eval.shapes import box, cornell_standin, quad
from compositor.scene.camera import Camera
from compositor.scene.model import Scene

#: The crease sits at x = 3, y = 7: away from the origin, so float32 rounding
#: of positions near it is coarse (the case that once put origins on the
#: neighbouring plane and read AO 0 along the crease).
X0, Y0 = 3.0, 7.0


def _crease_scene() -> Scene:
    floor = quad("floor", (X0 + 20, Y0, 0), (0, 0, 20), (20, 0, 0))    # y = Y0, normal +y
    wall = quad("wall", (X0, Y0 + 20, 0), (0, 20, 0), (0, 0, 20))      # x = X0, normal +x
    return Scene("crease", [floor, wall],
                 Camera(position=(X0 + 4.0, Y0 + 3.0, 5.0), target=(X0 + 0.5, Y0 + 0.3, 0.0)))


def _expected_crease_ao(position: np.ndarray, radius: float) -> np.ndarray:
    """Floor pixels: AO of the floor at distance x - X0 from the wall; wall pixels:
    by the same argument, AO of the wall at distance y - Y0 from the floor
    (test_eval_reference_analytic derives 1 - A(s)/pi, A the disk segment)."""
    on_floor = position[:, 1] == Y0
    dist = np.where(on_floor, position[:, 0] - X0, position[:, 1] - Y0)
    return np.array([1.0 - segment_area(d / radius) / math.pi for d in dist])


def test_crease_image_matches_analytic_ao_per_pixel():
    """Every pixel of a floor-wall crease against its analytic AO.

    Two bakes with different seeds measure the estimator's variance: for
    independent errors e1, e2 of equal variance, (e1 - e2)^2 / 2 estimates it
    per pixel. The mean error over the pixels must be within 3 standard
    errors; no single pixel may be off by more than 5 binomial sigmas
    sqrt(AO (1 - AO) / N) (the variance of independent sampling, which the
    stratified estimator stays well below), plus one quantum 1/N.
    """
    from compositor.eval.primary import primary_hits
    from compositor.eval.raycast import RayScene

    scene = _crease_scene()
    size, r, n = (64, 48), 1.0, 256
    a = bake_reference(scene, size, r, n, seed=1, cache=False)
    b = bake_reference(scene, size, r, n, seed=2, cache=False)
    prim = primary_hits(RayScene(scene), scene.camera, *size)
    expected = _expected_crease_ao(prim.position, r)
    e1 = a.ao.reshape(-1)[prim.pixel].astype(np.float64)
    e2 = b.ao.reshape(-1)[prim.pixel].astype(np.float64)
    assert prim.count > 2000 and (expected < 0.6).sum() > 50   # the crease is in view
    var_sum = np.sum((e1 - e2) ** 2) / 2.0
    sem = math.sqrt(var_sum) / prim.count
    assert sem < 5e-4
    assert abs(np.mean(e1 - expected)) <= 3.0 * sem
    binomial = np.sqrt(expected * (1.0 - expected) / n)
    assert np.all(np.abs(e1 - expected) <= 5.0 * binomial + 1.0 / n)


def test_background_is_nan_and_dtype_float32():
    scene = _crease_scene()
    res = bake_reference(scene, (32, 24), 1.0, 16, cache=False)
    assert res.ao.dtype == np.float32 and res.ao.shape == (24, 32)
    from compositor.eval.primary import primary_hits
    from compositor.eval.raycast import RayScene

    prim = primary_hits(RayScene(scene), scene.camera, 32, 24)
    np.testing.assert_array_equal(np.isfinite(res.ao), prim.mask)
    assert np.all((res.ao[prim.mask] >= 0) & (res.ao[prim.mask] <= 1))
    assert res.rays_cast == prim.count * 16


def test_grazing_view_of_an_open_plane_is_all_ones():
    """A camera 1 unit above a huge plane looking 89.9 degrees from its normal: every hit
    pixel, far and grazing ones included, has AO = 1 exactly (no self-occlusion)."""
    angle = math.radians(89.9)
    target = (math.sin(angle) * 1000.0, 1.0 - math.cos(angle) * 1000.0, 0.0)
    cam = Camera(position=(0.0, 1.0, 0.0), target=target, fovy=10.0, near=0.01, far=5000.0)
    scene = Scene("plane", [quad("floor", (0, 0, 0), (0, 0, 1e4), (1e4, 0, 0))], cam)
    res = bake_reference(scene, (48, 36), 2.0, 32, cache=False)
    assert res.mask.sum() > 500
    assert np.all(res.ao[res.mask] == 1.0)


def test_empty_scene_is_all_background():
    res = bake_reference(Scene("empty", []), (8, 6), 1.0, 8, cache=False)
    assert res.ao.shape == (6, 8) and np.all(np.isnan(res.ao)) and res.rays_cast == 0


def test_result_does_not_depend_on_threads_or_batches():
    """Each pixel's randomisation depends only on (seed, pixel), so the image is bit-identical."""
    scene = cornell_standin()
    base = bake_reference(scene, (40, 30), 2.0, 32, threads=1, cache=False).ao
    for threads, batch in ((2, 1 << 16), (2, 64), (3, 1000)):
        other = bake_reference(scene, (40, 30), 2.0, 32, threads=threads, batch_rays=batch,
                               cache=False).ao
        np.testing.assert_array_equal(other, base)
    reseeded = bake_reference(scene, (40, 30), 2.0, 32, seed=5, cache=False).ao
    assert not np.array_equal(np.nan_to_num(reseeded), np.nan_to_num(base))


def test_closed_room_with_unlimited_radius_is_black():
    """From inside a closed box every ray hits a wall: AO = 0 for every pixel (r = inf)."""
    room = Scene("room", [box("room", (-5, 0, -5), (5, 10, 5), inward=True)],
                 Camera(position=(0, 5, 4), target=(0, 4, -5)))
    res = bake_reference(room, (32, 24), math.inf, 32, cache=False)
    assert res.mask.all() and np.all(res.ao == 0.0)


def test_cornell_creases_are_never_black():
    """The Cornell box (the sample if present, else the stand-in) in its own camera:
    finite values in [0, 1], and the wall-ceiling creases near 1/2, not 0."""
    try:
        from compositor.scene.presets import load_sample

        scene = load_sample("cornell")
    except Exception:  # the sample is another module's; the stand-in has the same room
        scene = cornell_standin()
    res = bake_reference(scene, (200, 150), 2.0, 64, cache=False)
    ao = res.ao[res.mask]
    assert np.all((ao >= 0.0) & (ao <= 1.0))
    from compositor.eval.primary import primary_hits
    from compositor.eval.raycast import RayScene

    prim = primary_hits(RayScene(scene), scene.camera, 200, 150)
    p = prim.position
    # pixels on the side walls within 0.05 of the ceiling, away from the back corners
    near_crease = ((np.abs(np.abs(p[:, 0]) - 5.0) < 1e-6) & (p[:, 1] > 9.95)
                   & (p[:, 2] > -3.0))
    assert near_crease.sum() >= 5
    vals = res.ao.reshape(-1)[prim.pixel[near_crease]]
    assert np.all(vals > 0.35), vals


@pytest.mark.parametrize("size", [(1, 1), (3, 2)])
def test_tiny_images(size):
    scene = cornell_standin()
    res = bake_reference(scene, size, 2.0, 16, cache=False)
    assert res.ao.shape == (size[1], size[0])
    assert np.all(np.isnan(res.ao) | ((res.ao >= 0) & (res.ao <= 1)))
