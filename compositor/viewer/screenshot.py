"""Screenshots: the graph's output (never the UI) as PNG, with what made it.

The PNG carries ``tEXt`` chunks naming the chain, the parameters (JSON, the
uniforms' values as the graph ran them), the camera (a ``--camera`` value),
scene, size and renderer, so a picture found later says how to render it
again; the file name says the same in short:
``cornell_HemisphereMC_CrossBilateralFilter_800x600_20261201-153012.png``.
"""
from __future__ import annotations

import json
import re
import time
from pathlib import Path
from typing import Any

import numpy as np

from compositor.errors import UsageError

#: PNG text keys (``Software`` and ``Description`` are PNG's registered keywords).
KEYS = ("Software", "Description", "chain", "compositors", "parameters", "camera", "scene",
        "size", "renderer", "timing")


def view_metadata(*, chain: str, compositors: list[str], parameters: dict[str, Any],
                  camera: str, scene: str, size: tuple[int, int], renderer: str,
                  timing: str = "") -> dict[str, str]:
    params = {k: (list(v) if isinstance(v, tuple) else v) for k, v in sorted(parameters.items())}
    return {
        "Software": "ogre-compositor view",
        "Description": f"{chain} on {scene}, {size[0]}x{size[1]}",
        "chain": chain,
        "compositors": ",".join(compositors),
        "parameters": json.dumps(params, sort_keys=True),
        "camera": camera,
        "scene": scene,
        "size": f"{size[0]}x{size[1]}",
        "renderer": renderer,
        "timing": timing,
    }


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9.+-]+", "_", text).strip("_") or "view"


def screenshot_name(scene: str, chain: str, size: tuple[int, int],
                    when: float | None = None) -> str:
    """A descriptive file name: scene, chain (without the SSAO/ prefix), size, time."""
    stamp = time.strftime("%Y%m%d-%H%M%S", time.localtime(time.time() if when is None else when))
    label = chain[len("SSAO/"):] if chain.startswith("SSAO/") else chain
    return f"{_slug(scene)}_{_slug(label)}_{size[0]}x{size[1]}_{stamp}.png"


def unique_path(folder: Path, name: str) -> Path:
    """``folder/name``, with -2, -3, ... before the suffix if it exists."""
    path = folder / name
    n = 2
    while path.exists():
        path = folder / f"{Path(name).stem}-{n}{Path(name).suffix}"
        n += 1
    return path


def save_png(image: np.ndarray, path: str | Path, metadata: dict[str, str]) -> Path:
    """Write ``image`` (H x W x C float, top row first) as an 8-bit RGB PNG."""
    from PIL import Image, PngImagePlugin

    from compositor.gl.readback import to_8bit

    path = Path(path)
    if path.suffix.lower() != ".png":
        raise UsageError(f"screenshot '{path}' must end in .png")
    img = to_8bit(image)
    if img.ndim == 3 and img.shape[2] >= 3:
        # A window's framebuffer has no alpha worth keeping.
        img = img[..., :3]
    elif img.ndim == 3:
        img = img[..., 0]
    info = PngImagePlugin.PngInfo()
    for k, v in metadata.items():
        info.add_text(k, v)
    from compositor.cachedir import atomic_write

    pil = Image.fromarray(np.ascontiguousarray(img))
    return atomic_write(path, lambda f: pil.save(f, format="PNG", pnginfo=info), output=True)


def read_metadata(path: str | Path) -> dict[str, str]:
    """The text chunks of a PNG."""
    from PIL import Image
    with Image.open(path) as im:
        im.load()
        return dict(getattr(im, "text", {}))
