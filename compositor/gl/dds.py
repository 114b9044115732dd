"""DirectDraw Surface (``.dds``) files, decoded to pixels: what OGRE's media ships
(2D, volume and cube DDS; uncompressed RGB(A)/luminance/alpha by bit masks,
and the block-compressed DXT1, DXT3 and DXT5).

Only the top mip level is read: the executor builds its own mipmap chain, as
it does for every image. Block-compressed data is decompressed here (GL on
llvmpipe takes S3TC, but moderngl cannot upload compressed data), so a DXT
texture costs its uncompressed size in texture memory.

Rows come top row first, as the file stores them and as OGRE uploads them
(v = 0 is the top row of an image); a volume's slices come in file order
(w = 0 first), a cube's faces in the file's order, which is GL's
(+x, -x, +y, -y, +z, -z).
"""
from __future__ import annotations

import struct
from dataclasses import dataclass

import numpy as np

_MAGIC = b"DDS "
DDSD_DEPTH = 0x800000
DDPF_ALPHAPIXELS, DDPF_ALPHA, DDPF_FOURCC = 0x1, 0x2, 0x4
DDPF_RGB, DDPF_YUV, DDPF_LUMINANCE = 0x40, 0x200, 0x20000
DDSCAPS2_CUBEMAP, DDSCAPS2_VOLUME = 0x200, 0x200000
#: DX10 DXGI formats read (the rest are refused by name).
_DXGI = {28: ("rgba8", 4), 29: ("rgba8", 4), 87: ("bgra8", 4), 88: ("bgrx8", 4),
         71: ("DXT1", 0), 72: ("DXT1", 0), 74: ("DXT3", 0), 75: ("DXT3", 0),
         77: ("DXT5", 0), 78: ("DXT5", 0), 61: ("r8", 1), 2: ("rgba32f", 4),
         10: ("rgba16f", 4), 41: ("r32f", 1)}


class DDSError(ValueError):
    """A DDS file this reader cannot decode (the message says what)."""


@dataclass
class DDSImage:
    kind: str                  # "2d" | "3d" | "cube"
    pixels: np.ndarray         # 2d: H x W x C; 3d: D x H x W x C; cube: 6 x H x W x C

    @property
    def size(self) -> tuple[int, ...]:
        p = self.pixels
        return (p.shape[-2], p.shape[-3]) + ((p.shape[0],) if self.kind == "3d" else ())


def is_dds(data: bytes) -> bool:
    return data[:4] == _MAGIC


def read_dds(data: bytes) -> DDSImage:
    """Decode a DDS file; raises :class:`DDSError`."""
    if len(data) < 128 or not is_dds(data):
        raise DDSError("not a DDS file (no 'DDS ' header of 128 bytes)")
    (size, flags, height, width, _pitch, depth, _mips) = struct.unpack_from("<7I", data, 4)
    pf_flags, fourcc, bits, rmask, gmask, bmask, amask = struct.unpack_from("<I4s5I", data, 80)
    caps2 = struct.unpack_from("<I", data, 112)[0]
    if size != 124 or width == 0 or height == 0:
        raise DDSError(f"bad DDS header (size {size}, {width}x{height})")
    offset = 128
    fmt = None
    if pf_flags & DDPF_FOURCC and fourcc == b"DX10":
        if len(data) < 148:
            raise DDSError("truncated DX10 header")
        dxgi, dim, misc, array = struct.unpack_from("<4I", data, 128)[:4]
        offset = 148
        if dxgi not in _DXGI:
            raise DDSError(f"DXGI format {dxgi} is not supported")
        fmt = _DXGI[dxgi][0]
        if misc & 0x4:
            caps2 |= DDSCAPS2_CUBEMAP
        if dim == 4:
            caps2 |= DDSCAPS2_VOLUME
    elif pf_flags & DDPF_FOURCC:
        fmt = {b"DXT1": "DXT1", b"DXT2": "DXT3", b"DXT3": "DXT3", b"DXT4": "DXT5",
               b"DXT5": "DXT5", b"t\x00\x00\x00": "rgba32f", b"q\x00\x00\x00": "rgba16f",
               b"r\x00\x00\x00": "r32f"}.get(fourcc)
        if fmt is None:
            raise DDSError(f"compression {fourcc!r} is not supported (DXT1, DXT3, DXT5 are)")
    volume = bool(caps2 & DDSCAPS2_VOLUME) and flags & DDSD_DEPTH and depth > 1
    cube = bool(caps2 & DDSCAPS2_CUBEMAP)
    layers = depth if volume else 6 if cube else 1
    # a chain never has more levels than halvings to 1x1 (a corrupt count
    # would otherwise walk billions of empty levels)
    mips = min(max(1, _mips), max(width, height).bit_length()) if cube else 1
    images = []
    pos = offset
    for _ in range(layers):
        img, used = _decode_level(data, pos, width, height, fmt, pf_flags, bits,
                                  (rmask, gmask, bmask, amask))
        images.append(img)
        pos += used
        if cube:
            # every face carries its own mip chain: skip to the next face
            w, h = width, height
            for _level in range(1, mips):
                w, h = max(1, w // 2), max(1, h // 2)
                pos += _level_bytes(w, h, fmt, bits)
    if pos > len(data):
        raise DDSError(f"truncated: {len(data)} bytes, the header's image needs {pos}")
    if volume:
        return DDSImage("3d", np.stack(images))
    if cube:
        return DDSImage("cube", np.stack(images))
    return DDSImage("2d", images[0])


def _level_bytes(w: int, h: int, fmt: str | None, bits: int) -> int:
    if fmt in ("DXT1", "DXT3", "DXT5"):
        return max(1, (w + 3) // 4) * max(1, (h + 3) // 4) * (8 if fmt == "DXT1" else 16)
    per = {"rgba32f": 16, "rgba16f": 8, "r32f": 4, "rgba8": 4, "bgra8": 4, "bgrx8": 4,
           "r8": 1}.get(fmt or "", bits // 8)
    return w * h * per


def _decode_level(data: bytes, pos: int, w: int, h: int, fmt: str | None, pf_flags: int,
                  bits: int, masks: tuple[int, int, int, int]) -> tuple[np.ndarray, int]:
    n = _level_bytes(w, h, fmt, bits)
    if pos + n > len(data):
        raise DDSError(f"truncated: {len(data)} bytes, the header's image needs {pos + n}")
    raw = np.frombuffer(data, dtype=np.uint8, count=n, offset=pos)
    if fmt in ("DXT1", "DXT3", "DXT5"):
        return _decode_dxt(raw, w, h, fmt), n
    if fmt == "rgba32f":
        return raw.view("<f4").reshape(h, w, 4).astype(np.float32), n
    if fmt == "rgba16f":
        return raw.view("<f2").reshape(h, w, 4).astype(np.float32), n
    if fmt == "r32f":
        return raw.view("<f4").reshape(h, w, 1).astype(np.float32), n
    if fmt in ("rgba8", "bgra8", "bgrx8", "r8"):
        c = 1 if fmt == "r8" else 4
        px = raw.reshape(h, w, c).copy()
        if fmt.startswith("bgr"):
            px = px[..., [2, 1, 0, 3]]
            if fmt == "bgrx8":
                px[..., 3] = 255
        return px, n
    return _decode_masks(raw, w, h, pf_flags, bits, masks), n


def _channel(words: np.ndarray, mask: int) -> np.ndarray:
    if mask == 0:
        return np.zeros(words.shape, np.uint8)
    shift = (mask & -mask).bit_length() - 1
    top = mask >> shift
    v = (words >> np.uint32(shift)) & np.uint32(top)
    if top == 255:
        return v.astype(np.uint8)
    return np.round(v.astype(np.float64) * (255.0 / top)).astype(np.uint8)


def _decode_masks(raw: np.ndarray, w: int, h: int, pf_flags: int, bits: int,
                  masks: tuple[int, int, int, int]) -> np.ndarray:
    if bits not in (8, 16, 24, 32):
        raise DDSError(f"{bits}-bit uncompressed pixels are not supported")
    b = bits // 8
    px = raw.reshape(h * w, b).astype(np.uint32)
    words = np.zeros(h * w, dtype=np.uint32)
    for i in range(b):
        words |= px[:, i] << np.uint32(8 * i)
    r, g, bl, a = masks
    if pf_flags & (DDPF_RGB | DDPF_YUV):
        chans = [_channel(words, m) for m in (r, g, bl)]
        if pf_flags & DDPF_ALPHAPIXELS and a:
            chans.append(_channel(words, a))
        return np.stack(chans, axis=-1).reshape(h, w, len(chans))
    if pf_flags & DDPF_LUMINANCE:
        chans = [_channel(words, r)]
        if pf_flags & DDPF_ALPHAPIXELS and a:
            chans.append(_channel(words, a))
        return np.stack(chans, axis=-1).reshape(h, w, len(chans))
    if pf_flags & DDPF_ALPHA and a:
        alpha = _channel(words, a).reshape(h, w)
        out = np.zeros((h, w, 4), np.uint8)
        out[..., 3] = alpha
        return out
    raise DDSError(f"pixel format flags 0x{pf_flags:x} are not supported")


def _rgb565(c: np.ndarray) -> np.ndarray:
    """(..., ) uint16 -> (..., 3) float in 0..255."""
    r = ((c >> 11) & 31).astype(np.float64) * (255.0 / 31)
    g = ((c >> 5) & 63).astype(np.float64) * (255.0 / 63)
    b = (c & 31).astype(np.float64) * (255.0 / 31)
    return np.stack([r, g, b], axis=-1)


def _decode_dxt(raw: np.ndarray, w: int, h: int, fmt: str) -> np.ndarray:
    bw, bh = max(1, (w + 3) // 4), max(1, (h + 3) // 4)
    size = 8 if fmt == "DXT1" else 16
    blocks = raw.reshape(bh * bw, size)
    colour = blocks[:, size - 8:]
    c0 = colour[:, 0].astype(np.uint16) | (colour[:, 1].astype(np.uint16) << 8)
    c1 = colour[:, 2].astype(np.uint16) | (colour[:, 3].astype(np.uint16) << 8)
    p0, p1 = _rgb565(c0), _rgb565(c1)
    four = (c0 > c1) | (fmt != "DXT1")        # DXT3/5 colour blocks always use 4 colours
    pal = np.empty((len(blocks), 4, 4))
    pal[:, 0, :3], pal[:, 1, :3] = p0, p1
    pal[:, 2, :3] = np.where(four[:, None], (2 * p0 + p1) / 3, (p0 + p1) / 2)
    pal[:, 3, :3] = np.where(four[:, None], (p0 + 2 * p1) / 3, 0.0)
    pal[:, :, 3] = 255.0
    pal[~four, 3, 3] = 0.0                    # DXT1 3-colour mode: index 3 is transparent
    bits = (colour[:, 4:8].astype(np.uint32) << np.array([0, 8, 16, 24], np.uint32)).sum(axis=1)
    idx = (bits[:, None] >> (2 * np.arange(16, dtype=np.uint32))) & 3
    texels = np.take_along_axis(pal, idx[:, :, None].astype(np.int64), axis=1)   # (n, 16, 4)
    if fmt == "DXT3":
        a = blocks[:, :8]
        nib = np.stack([a & 15, a >> 4], axis=-1).reshape(len(blocks), 16)
        texels[:, :, 3] = nib.astype(np.float64) * 17.0
    elif fmt == "DXT5":
        a0, a1 = blocks[:, 0].astype(np.float64), blocks[:, 1].astype(np.float64)
        apal = np.empty((len(blocks), 8))
        apal[:, 0], apal[:, 1] = a0, a1
        six = a0 > a1
        for i in range(1, 7):
            apal[:, 1 + i] = np.where(six, ((7 - i) * a0 + i * a1) / 7,
                                      ((5 - i) * a0 + i * a1) / 5 if i < 5 else 0.0)
        apal[~six, 6] = 0.0
        apal[~six, 7] = 255.0
        abits = np.zeros(len(blocks), dtype=np.uint64)
        for i in range(6):
            abits |= blocks[:, 2 + i].astype(np.uint64) << np.uint64(8 * i)
        aidx = (abits[:, None] >> (3 * np.arange(16, dtype=np.uint64))) & np.uint64(7)
        texels[:, :, 3] = np.take_along_axis(apal, aidx.astype(np.int64), axis=1)
    img = texels.reshape(bh, bw, 4, 4, 4).transpose(0, 2, 1, 3, 4).reshape(bh * 4, bw * 4, 4)
    return np.round(img[:h, :w]).astype(np.uint8)
