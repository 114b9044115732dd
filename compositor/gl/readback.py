"""Reading textures back as float32 numpy arrays, and writing images.

``Texture.read()`` and ``Framebuffer.read()`` default to 8 bits, which clamps
float targets to [0, 1] and quantises them; here every read uses the
texture's own type and converts to float32: 8-bit unorm to [0, 1] (value /
255), 16-bit unorm likewise (/ 65535), floats as they are, integers as their
values. Rows come back top row first (GL stores the bottom row first), the
orientation of a saved image and of :meth:`Camera.view_rays`.
"""
from __future__ import annotations

from pathlib import Path

import moderngl
import numpy as np

from compositor.errors import UsageError
from compositor.gl.formats import numpy_dtype, texture_args

_DEPTH = {"depth16", "depth24", "depth32", "depth32f"}


def read_texture(tex: moderngl.Texture, storage: str, channels: int | None = None) -> np.ndarray:
    """H x W x C float32 of a colour texture (C = ``channels`` or all stored)."""
    w, h = tex.size
    if storage in _DEPTH:
        data = np.frombuffer(tex.read(alignment=1), dtype=np.float32).reshape(h, w, 1)
        return np.ascontiguousarray(data[::-1])
    comps, dtype, _ = texture_args(storage)
    raw = np.frombuffer(tex.read(alignment=1), dtype=numpy_dtype(storage)).reshape(h, w, comps)
    out = raw.astype(np.float32)
    if dtype == "f1":
        out /= 255.0
    elif dtype == "nu2":
        out /= 65535.0
    if channels is not None:
        out = out[..., :channels]
    return np.ascontiguousarray(out[::-1])


def read_framebuffer(fbo: moderngl.Framebuffer, components: int = 4,
                     size: tuple[int, int] | None = None, raw=None) -> np.ndarray:
    """H x W x C float32 of the (0, 0, w, h) part of a framebuffer's first
    colour buffer (a window's is 8-bit); ``size`` defaults to the fbo's."""
    w, h = size or fbo.size
    if fbo.glo == 0:
        # moderngl reads the default framebuffer through GL_COLOR_ATTACHMENT0,
        # a GL error there; blit it to a temporary renderbuffer and read that.
        ctx = fbo.ctx
        rb = ctx.renderbuffer((w, h), 4)
        tmp = ctx.framebuffer([rb])
        try:
            if raw is not None and raw.available:
                raw.blit(0, tmp.glo, w, h)
            else:
                ctx.copy_framebuffer(tmp, fbo)
            data = tmp.read(components=components, alignment=1)
        finally:
            tmp.release()
            rb.release()
    else:
        data = fbo.read(viewport=(0, 0, w, h), components=components, alignment=1)
    raw_px = np.frombuffer(data, dtype=np.uint8)
    out = raw_px.reshape(h, w, components).astype(np.float32) / 255.0
    return np.ascontiguousarray(out[::-1])


def to_8bit(image: np.ndarray) -> np.ndarray:
    """Clamp to [0, 1] and quantise (NaN becomes 0), for PNG."""
    img = np.nan_to_num(np.asarray(image, dtype=np.float32), nan=0.0, posinf=1.0, neginf=0.0)
    return (np.clip(img, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)


def save_image(image: np.ndarray, path: str | Path) -> Path:
    """``.png`` (8-bit, clamped; 1, 2, 3 or 4 channels) or ``.npy`` (float32 as is)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".npy", ".png"):
        raise UsageError(f"output '{path}' must end in .png or .npy")
    from compositor.cachedir import atomic_write
    if suffix == ".npy":
        data = np.asarray(image, dtype=np.float32)
        return atomic_write(path, lambda f: np.save(f, data, allow_pickle=False), output=True)
    from PIL import Image
    img = to_8bit(image)
    if img.ndim == 3 and img.shape[2] == 1:
        img = img[..., 0]
    # Pillow infers L / LA / RGB / RGBA from the shape of uint8 data.
    pil = Image.fromarray(img)
    return atomic_write(path, lambda f: pil.save(f, format="PNG"), output=True)
