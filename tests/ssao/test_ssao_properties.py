"""Properties of the SSAO sample through the real executor (scripts, render
graph, G-buffer pass, technique and filter passes), on real meshes.

- an open plane facing the camera is unoccluded: AO within 0.02 of 1 away
  from the edges (and a slanted one too), with and without a filter;
- in the Cornell box, corners are darker than wall centres (4x4 block
  means of the box-filtered output, one interleaving tile each);
- every technique x filter chain, with and without Modulate, and every
  debug view runs on the Cornell box and the nave and writes values in
  [0, 1] with no NaN or Inf.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from compositor.eval import shapes
from compositor.scene.camera import Camera
from compositor.scene.model import Scene
from ssao_run import (DEBUG_VIEWS, FILTERS, TECHNIQUES, block, chain_of, pixel_of, render,
                      small_image_params)

SIZE = (200, 150)


def _open_plane(camera: Camera, tilt_degrees: float = 0.0) -> Scene:
    """A square of side 400 through the camera's target, facing the camera
    (turned about the vertical axis by ``tilt_degrees``): it fills the view."""
    t = math.radians(tilt_degrees)
    half_u = (200.0 * math.cos(t), 0.0, -200.0 * math.sin(t))
    plane = shapes.quad("plane", camera.target, half_u, (0.0, 200.0, 0.0), divisions=8)
    return Scene("open-plane", [plane], camera)


def _interior(a: np.ndarray, margin: int = 8) -> np.ndarray:
    return a[margin:-margin, margin:-margin]


@pytest.mark.parametrize("filter", ["NoFilter", "CrossBilateralFilter"])
@pytest.mark.parametrize("technique", TECHNIQUES)
def test_open_plane_facing_camera_is_unoccluded(res, technique, filter):
    camera = Camera(position=(0.0, 5.0, 20.0), target=(0.0, 5.0, 0.0))
    img, _ = render(res, chain_of(technique, filter), SIZE, _open_plane(camera))
    ao = img[..., 0]
    assert np.all(np.isfinite(ao))
    inner = _interior(ao)
    assert np.abs(inner - 1.0).max() <= 0.02, (inner.min(), np.unravel_index(inner.argmin(),
                                                                              inner.shape))


@pytest.mark.parametrize("technique", TECHNIQUES)
def test_open_slanted_plane_is_unoccluded(res, technique):
    """The same plane turned 70 degrees from facing the camera: depth changes
    fast across every pixel, which must not read as occlusion."""
    camera = Camera(position=(0.0, 5.0, 20.0), target=(0.0, 5.0, 0.0))
    img, _ = render(res, chain_of(technique), SIZE, _open_plane(camera, 70.0))
    inner = _interior(img[..., 0])
    assert inner.min() >= 0.98, inner.min()


#: Points of the Cornell box (world units) that its camera sees at 200x150:
#: four inside corners of the back wall, and the centres of open walls.
CORNERS = [(-4.9, 0.1, -4.9), (4.9, 0.1, -4.9), (-4.9, 9.9, -4.9), (4.9, 9.9, -4.9)]
WALL_CENTRES = [(2.5, 7.5, -5.0), (-2.5, 7.5, -5.0), (-5.0, 5.0, -1.0), (5.0, 5.0, -1.0)]


@pytest.mark.parametrize("technique", TECHNIQUES)
def test_corners_are_darker_than_wall_centres(res, cornell, technique):
    img, _ = render(res, chain_of(technique, "BoxFilter"), SIZE, cornell,
                    small_image_params(technique, SIZE))
    ao = img[..., 0]
    corners = [block(ao, pixel_of(cornell.camera, SIZE, p)) for p in CORNERS]
    walls = [block(ao, pixel_of(cornell.camera, SIZE, p)) for p in WALL_CENTRES]
    # every corner darker than every wall centre, by a visible margin
    assert max(corners) < min(walls) - 0.01, (corners, walls)


@pytest.mark.parametrize("technique", ["HemisphereMC", "HorizonBased", "Volumetric"])
def test_physically_based_corners_are_clearly_dark(res, cornell, technique):
    """The estimators of (1/pi) integral V cos see a room corner as a corner:
    three walls within r cover much of the hemisphere."""
    img, _ = render(res, chain_of(technique, "BoxFilter"), SIZE, cornell)
    ao = img[..., 0]
    corners = [block(ao, pixel_of(cornell.camera, SIZE, p)) for p in CORNERS]
    assert max(corners) < 0.9, corners


def _check_range(img: np.ndarray) -> None:
    assert np.all(np.isfinite(img)), "NaN or Inf in the output"
    assert img.min() >= 0.0 and img.max() <= 1.0, (img.min(), img.max())


@pytest.mark.parametrize("filter", FILTERS)
@pytest.mark.parametrize("technique", TECHNIQUES)
def test_every_chain_runs_in_range(res, cornell, nave, technique, filter):
    for scene in (cornell, nave):
        img, _ = render(res, chain_of(technique, filter), (64, 48), scene,
                        small_image_params(technique, (64, 48)))
        _check_range(img)
        np.testing.assert_array_equal(img[..., 3], 1.0)
        # the occlusion is grey: the filters write (A, A, A, 1)
        np.testing.assert_array_equal(img[..., 0], img[..., 1])
        assert img[..., 0].min() < 0.99, f"{scene.name}: no occlusion at all"


@pytest.mark.parametrize("technique", TECHNIQUES)
def test_modulate_darkens_the_lit_scene(res, cornell, technique):
    lit, _ = render(res, "", (64, 48), cornell)
    img, _ = render(res, chain_of(technique, "BoxFilter", modulate=True), (64, 48), cornell)
    ao, _ = render(res, chain_of(technique, "BoxFilter"), (64, 48), cornell)
    _check_range(img)
    # the lit scene (8-bit) times the filtered accessibility (8-bit)
    expected = np.round(np.clip(lit[..., :3], 0, 1) * 255) / 255 * \
        (np.round(ao[..., :1] * 255) / 255)
    np.testing.assert_allclose(img[..., :3], expected, atol=1.5 / 255)


@pytest.mark.parametrize("view", DEBUG_VIEWS)
def test_debug_views_run(res, cornell, nave, view):
    from compositor.ssao.gbuffer import decode_normals

    for scene in (cornell, nave):
        img, (e, pos) = render(res, f"SSAO/GBuffer/{view}", (64, 48), scene,
                               textures=[("SSAO/GBuffer:mrt", 0), ("SSAO/GBuffer:mrt", 1)])
        _check_range(img[..., :3])
        geometry = pos[..., 3] > 0
        assert geometry.any()
        assert np.all(img[~geometry][:, :3] == 0.0), "background must be black"
        if view == "ShowNormals":
            n = decode_normals(e[geometry])
            np.testing.assert_allclose(img[geometry][:, :3], n * 0.5 + 0.5, atol=1e-6)
        elif view == "ShowDepth":
            dist = np.linalg.norm(pos[geometry][:, :3], axis=1) / scene.camera.far
            np.testing.assert_allclose(img[geometry][:, 0], np.clip(dist * 10.0, 0, 1),
                                       atol=1e-5)
        else:
            np.testing.assert_allclose(
                img[geometry][:, :3], np.clip(0.5 + 0.5 * pos[geometry][:, :3] * 0.05, 0, 1),
                atol=1e-5)
