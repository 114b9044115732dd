"""Textures from image files (Pillow) and the sampler state of texture units.

Image files are found by name in the material's resource group, decoded with
Pillow (DDS by :mod:`compositor.gl.dds`: 2D, volume and cube, DXT1/3/5) and
uploaded with a full mipmap chain (OGRE's default). Rows are uploaded in
file order, so texture coordinate v = 0 samples the top row of the file, as
in OGRE. A unit's ``texture FILE 3d`` is a 3D texture (a volume DDS, or a 2D
image as one slice), ``texture FILE cubic`` / ``cubic_texture`` a cube map
(a cube DDS, or six images: OGRE's ``NAME_rt/_lf/_up/_dn/_fr/_bk.EXT`` for
one name with ``combinedUVW``, or the six names front, back, left, right,
up, down). 8-bit images upload as 8-bit, 16-bit greyscale as
16-bit, floating-point (mode ``F``) as 32-bit float; palette, bilevel and
CMYK images are converted to RGBA/RGB first. Uploaded images are cached by
file and content and shared, with reference counts.

Each texture unit gets its own moderngl Sampler with the unit's filtering
(``filtering none|bilinear|trilinear|anisotropic`` or min/mag/mip triples)
and addressing (``wrap|clamp|mirror|border``), so one compositor texture
can be read point-sampled by one material and filtered by another. Textures
without mipmaps (render targets) ignore the mip part of the filter, which
would otherwise make them incomplete in GL.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import moderngl
import numpy as np

from compositor.defs.model import TextureUnitDef
from compositor.errors import CompositorError, SourceLoc
# where the faces' files are is the front end's (the build checks them); kept here by name
from compositor.frontend.cubemaps import CUBE_SUFFIXES, cube_face_files  # noqa: F401
from compositor.gl.rawgl import RawGL
from compositor.gl.tracker import ObjectTracker
from compositor.gl.dds import DDSError, is_dds, read_dds


class ImageFile(Protocol):
    """An image file as the front end resolves it (``resource_groups.ResourceFile``
    does): gl reads what it is handed and never looks a file up itself."""

    @property
    def name(self) -> str: ...

    @property
    def display(self) -> str: ...

    def read_bytes(self) -> bytes: ...

    def digest(self) -> str: ...


class ImageError(CompositorError):
    """An image file that Pillow cannot read."""


def decode_texture(rf: ImageFile, loc: SourceLoc | None = None) -> tuple[str, np.ndarray]:
    """(kind, pixels) of an image file: ``2d`` H x W x C, ``3d`` D x H x W x C,
    ``cube`` 6 x H x W x C (uint8, uint16 or float32), top row first."""
    data = rf.read_bytes()
    if is_dds(data):
        try:
            d = read_dds(data)
        except DDSError as exc:
            raise ImageError(f"cannot read image '{rf.display}': {exc}", loc) from None
        return d.kind, np.ascontiguousarray(d.pixels)
    return "2d", decode_image(rf, loc, data)


def decode_image(rf: ImageFile, loc: SourceLoc | None = None, data: bytes | None = None
                 ) -> np.ndarray:
    """Pixels as H x W x C (uint8, uint16 or float32), top row first."""
    import io
    import warnings

    from PIL import Image, UnidentifiedImageError
    if data is None:
        data = rf.read_bytes()
    try:
        with warnings.catch_warnings():
            # Pillow only warns between its limit and twice it: refuse both alike.
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            img = Image.open(io.BytesIO(data))
            img.load()
    except (Image.DecompressionBombError, Image.DecompressionBombWarning):
        size = _header_size(data)
        what = f"{size[0]}x{size[1]} pixels" if size else "too many pixels"
        raise ImageError(f"image '{rf.display}' is {what}, more than the "
                         f"{Image.MAX_IMAGE_PIXELS / 1e6:.1f} million pixels an image file may "
                         f"have here (Pillow's guard against decompression bombs); "
                         f"scale it down", loc) from None
    except (UnidentifiedImageError, OSError, ValueError) as exc:
        raise ImageError(f"cannot read image '{rf.display}': {exc}", loc) from None
    mode = img.mode
    if mode in ("P", "PA", "1", "RGBX", "RGBa", "La"):
        img = img.convert("RGBA" if "A" in img.getbands() or mode in ("P", "PA") else "L")
    elif mode == "CMYK" or mode == "YCbCr" or mode == "LAB" or mode == "HSV":
        img = img.convert("RGB")
    elif mode in ("I;16", "I;16B", "I;16L", "I;16N"):
        return np.asarray(img, dtype=np.uint16)[..., None]
    elif mode == "I":
        return np.asarray(img, dtype=np.float32)[..., None]
    elif mode == "F":
        return np.asarray(img, dtype=np.float32)[..., None]
    arr = np.asarray(img)
    if arr.ndim == 2:
        arr = arr[..., None]
    return np.ascontiguousarray(arr)


def _header_size(data: bytes) -> tuple[int, int] | None:
    """Width and height from a PNG's header, for the message about its size."""
    import struct
    if data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR":
        return struct.unpack(">II", data[16:24])
    return None


def upload_image(ctx: moderngl.Context, pixels: np.ndarray, mipmaps: bool = True,
                 kind: str = "2d") -> moderngl.Texture:
    h, w, c = pixels.shape[-3:]
    dtype = {np.dtype(np.uint8): "f1", np.dtype(np.uint16): "nu2",
             np.dtype(np.float32): "f4"}[pixels.dtype]
    data = np.ascontiguousarray(pixels).tobytes()
    if kind == "3d":
        tex = ctx.texture3d((w, h, pixels.shape[0] if pixels.ndim == 4 else 1), c, data=data,
                            dtype=dtype, alignment=1)
    elif kind == "cube":
        tex = ctx.texture_cube((w, h), c, data=data, dtype=dtype, alignment=1)
    else:
        tex = ctx.texture((w, h), c, data=data, dtype=dtype, alignment=1)
    if c == 1:
        # OGRE reads a one-channel image as luminance: (L, L, L, 1).
        tex.swizzle = "RRR1"
    elif c == 2:
        tex.swizzle = "RRRG"
    if mipmaps:
        tex.build_mipmaps()
    return tex


@dataclass(eq=False)
class CachedImage:
    key: tuple
    texture: moderngl.Texture
    size: tuple[int, int]
    nbytes: int
    refs: int = 0


class ImageCache:
    """Uploaded images by file and content, reference counted; the
    ``keep_idle`` most recently released stay for the next graph."""

    def __init__(self, ctx: moderngl.Context, tracker: ObjectTracker,
                 keep_idle: int = 64) -> None:
        self.ctx = ctx
        self.tracker = tracker
        self.keep_idle = keep_idle
        self._cache: dict[tuple, CachedImage] = {}
        self._idle: dict[tuple, None] = {}

    def get(self, rf: ImageFile | list[ImageFile], loc: SourceLoc | None = None,
            mipmaps: bool = True, texture_type: str = "2d") -> CachedImage:
        """The texture of an image file for a unit of ``texture_type``
        (``1d``/``2d``, ``3d``, ``cubic``); a list of six files is a cube's
        faces in GL's order (+x, -x, +y, -y, +z, -z)."""
        files = rf if isinstance(rf, list) else [rf]
        key = (tuple((f.display, f.digest()) for f in files), mipmaps, texture_type)
        ci = self._cache.get(key)
        if ci is None:
            kind, pixels = self._decode(files, loc, texture_type)
            tex = upload_image(self.ctx, pixels, mipmaps, kind)
            h, w, c = pixels.shape[-3:]
            layers = pixels.shape[0] if pixels.ndim == 4 else 1
            # With mipmaps a texture takes about 4/3 of its top level.
            nbytes = int(w * h * c * layers * pixels.dtype.itemsize * (4 / 3 if mipmaps else 1))
            self.tracker.add("texture", tex, nbytes)
            ci = CachedImage(key, tex, (w, h), nbytes)
            self._cache[key] = ci
        ci.refs += 1
        self._idle.pop(key, None)
        return ci

    @staticmethod
    def _decode(files: list[ImageFile], loc: SourceLoc | None, texture_type: str
                ) -> tuple[str, np.ndarray]:
        want = {"3d": "3d", "cubic": "cube"}.get(texture_type, "2d")
        if len(files) == 6:
            faces = [decode_texture(f, loc) for f in files]
            shapes = {p.shape for _, p in faces}
            if any(k != "2d" for k, _ in faces) or len(shapes) != 1:
                raise ImageError(f"the six faces of cube map '{files[0].display}' and the "
                                 f"others must be 2D images of one size and format (got "
                                 f"{', '.join(str(p.shape) for _, p in faces)})", loc)
            return "cube", np.stack([p for _, p in faces])
        kind, pixels = decode_texture(files[0], loc)
        if kind == want:
            return kind, pixels
        if want == "3d" and kind == "2d":
            return "3d", pixels[None]                 # a 2D image is a volume of one slice
        if want == "2d" and kind == "3d":
            raise ImageError(f"image '{files[0].display}' is a volume texture; the texture "
                             f"unit must say 'texture {files[0].name} 3d'", loc)
        raise ImageError(f"image '{files[0].display}' is a {kind} texture, the unit asks for "
                         f"'{texture_type}'", loc)

    def release(self, ci: CachedImage) -> None:
        ci.refs -= 1
        if ci.refs <= 0 and self._cache.get(ci.key) is ci:
            self._idle[ci.key] = None
            while len(self._idle) > self.keep_idle:
                old = next(iter(self._idle))
                del self._idle[old]
                self.tracker.release(self._cache.pop(old).texture)

    def clear(self) -> None:
        for ci in list(self._cache.values()):
            self.tracker.release(ci.texture)
        self._cache.clear()
        self._idle.clear()

    def __len__(self) -> int:
        return len(self._cache)


_MIN = {("point", "none"): moderngl.NEAREST, ("linear", "none"): moderngl.LINEAR,
        ("point", "point"): moderngl.NEAREST_MIPMAP_NEAREST,
        ("linear", "point"): moderngl.LINEAR_MIPMAP_NEAREST,
        ("point", "linear"): moderngl.NEAREST_MIPMAP_LINEAR,
        ("linear", "linear"): moderngl.LINEAR_MIPMAP_LINEAR}


def _axis(f: str) -> str:
    return {"none": "point", "point": "point", "linear": "linear",
            "anisotropic": "linear"}.get(f, "linear")


def sampler_filter(tu: TextureUnitDef | None, mipmapped: bool, integer: bool = False
                   ) -> tuple[int, int]:
    """(min, mag) GL filters of a unit's ``filtering``."""
    if tu is None or integer:
        return moderngl.NEAREST, moderngl.NEAREST
    fmin, fmag, fmip = tu.filtering
    mip = fmip if mipmapped and fmip in ("point", "linear") else "none"
    return (_MIN[(_axis(fmin), mip)],
            moderngl.NEAREST if _axis(fmag) == "point" else moderngl.LINEAR)


def make_sampler(ctx: moderngl.Context, raw: RawGL | None, tu: TextureUnitDef | None,
                 texture: moderngl.Texture, mipmapped: bool, integer: bool = False
                 ) -> moderngl.Sampler:
    """A sampler with a unit's state, bound to ``texture``."""
    modes = tu.address_mode if tu is not None else ("clamp", "clamp", "clamp")
    sampler = ctx.sampler(repeat_x=modes[0] in ("wrap", "mirror"),
                          repeat_y=modes[1] in ("wrap", "mirror"),
                          repeat_z=modes[2] in ("wrap", "mirror"),
                          filter=sampler_filter(tu, mipmapped, integer),
                          compare_func="", texture=texture)
    if tu is not None:
        if tu.filtering[0] == "anisotropic" and tu.max_anisotropy > 1:
            sampler.anisotropy = float(tu.max_anisotropy)
        if "border" in modes[:2]:
            sampler.border_color = tuple(tu.border_colour)
        if "mirror" in modes and raw is not None and raw.available:
            from compositor.compat import sampler_name

            raw.mirror(sampler_name(sampler), tuple(m == "mirror" for m in modes))
    return sampler
