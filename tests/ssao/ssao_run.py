"""Helpers of the SSAO tests: chains of the sample, one-frame renders,
projections of world points to pixels, the 4x4-tile block means."""
from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from compositor.scene.camera import Camera
from compositor.ssao.choices import DEBUG_VIEWS, FILTERS, TECHNIQUES  # noqa: F401 (re-export)

GBUFFER = "SSAO/GBuffer:mrt"


def chain_of(technique: str, filter: str = "NoFilter", modulate: bool = False) -> str:
    """The sample's chain of a technique and filter (the declared one)."""
    name = f"SSAO/{technique}/{filter}"
    return name + (",SSAO/Post/Modulate" if modulate else "")


def render(res, chain, size: tuple[int, int], scene, params: Mapping[str, Any] | None = None,
           textures: Sequence[tuple[str, int]] = ()) -> tuple[np.ndarray, list[np.ndarray]]:
    """One frame of ``chain``: the output (H x W x C float32, row 0 at the top)
    and the textures asked for as (name, surface); the graph is released."""
    keep = sorted({name for name, _ in textures})
    with res.compile(chain, size, keep=keep) as g:
        for name, value in (params or {}).items():
            g.set_param(name, value)
        frame = g.render(scene, time=0.0)
        extra = [frame.texture(name, surface) for name, surface in textures]
        return frame.image, extra


def small_image_params(technique: str, size: tuple[int, int]) -> dict[str, float]:
    """CreaseShading's kernel is in pixels (3 apart, meant for 800x600): at a
    smaller size it is scaled down with the image, so that it covers the same
    part of the scene (its world range, 1 unit, would otherwise be left far
    behind by the kernel)."""
    if technique == "CreaseShading":
        return {"cKernelSize": 3.0 * size[0] / 800.0}
    return {}


def pixel_of(camera: Camera, size: tuple[int, int], world_point) -> tuple[int, int]:
    """(row, col) of the pixel that sees ``world_point`` (row 0 at the top)."""
    w, h = size
    p = camera.view_matrix() @ np.append(np.asarray(world_point, dtype=np.float64), 1.0)
    clip = camera.projection_matrix(w / h) @ p
    ndc = clip[:2] / clip[3]
    return (int(np.floor((1.0 - (ndc[1] * 0.5 + 0.5)) * h)),
            int(np.floor((ndc[0] * 0.5 + 0.5) * w)))


def view_depth_of(camera: Camera, world_point) -> float:
    p = camera.view_matrix() @ np.append(np.asarray(world_point, dtype=np.float64), 1.0)
    return float(-p[2])


def block(a: np.ndarray, rc: tuple[int, int], half: int = 2) -> float:
    """Mean of the 4x4 block around (row, col): one interleaving tile."""
    r, c = rc
    return float(a[r - half:r + half, c - half:c + half].mean())
