"""The scene of ../shared/ogre-renders (OGRE 1.12's own renders), made here:
OGRE's cornell.mesh loaded directly, its camera, light and background, and
OGRE's sample media as the resource group."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from compositor.api import Resources
from compositor.resource_groups import ResourceConfig
from compositor.scene.camera import Camera
from compositor.scene.load import load_mesh
from compositor.scene.model import Light, Scene

from shared_paths import SHARED

MEDIA = SHARED / "ogre-media"
RENDERS = SHARED / "ogre-renders" / "cornell-800x600"
SCENE_SCRIPTS = SHARED / "ogre-renders" / "scene"
SIZE = (800, 600)


def ogre_scene(material: str | None = None) -> Scene:
    scene = load_mesh(MEDIA / "models" / "cornell.mesh",
                      Camera(position=(0, 5, 20), target=(0, 5, 0), fovy=45, near=0.1, far=400),
                      material=material)
    scene.background = (0.5, 0.5, 0.5, 1.0)
    scene.ambient = (0.2, 0.2, 0.2)
    scene.light = Light(direction=(0.3, -0.5, -1.0), space="world", diffuse=(0.8, 0.8, 0.8))
    return scene


def ogre_resources(glctx, with_scene_scripts: bool = False) -> Resources:
    cfg = ResourceConfig.parse(MEDIA / "resources.cfg")
    if with_scene_scripts:
        cfg.groups["General"].add_location("FileSystem", SCENE_SCRIPTS)
    return Resources(cfg, context=glctx)


def reference(file: str) -> np.ndarray:
    """OGRE's render as H x W x 3 float in [0, 1], top row first."""
    from PIL import Image
    return np.asarray(Image.open(RENDERS / file).convert("RGB"), dtype=np.float64) / 255.0


def psnr(image: np.ndarray, ref: np.ndarray) -> float:
    """PSNR in dB of an image (float, top row first) against a reference in
    [0, 1], both as the 8-bit PNG values they are written as: inf when every
    pixel is the same."""
    img = np.round(np.clip(image[..., :3], 0.0, 1.0) * 255.0)
    mse = float(np.mean((img - np.round(ref * 255.0)) ** 2))
    return float("inf") if mse == 0.0 else 10.0 * np.log10(255.0 ** 2 / mse)
