"""A byte-deterministic writer of 8-bit RGBA PNG files.

The kernel and noise textures are tiny (at most a few KiB), so they are written
with *stored* (uncompressed) deflate blocks: the bytes then depend on nothing
but the pixels, not on the zlib (or zlib-ng) build that Pillow or Python links,
which is what lets a test compare a regenerated file with the checked-in one
byte for byte.
"""
from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_MAX_STORED = 0xFFFF


def _chunk(kind: bytes, data: bytes) -> bytes:
    return (struct.pack(">I", len(data)) + kind + data
            + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))


def _zlib_stored(raw: bytes) -> bytes:
    """A zlib stream of stored deflate blocks (RFC 1950/1951, BTYPE 00)."""
    out = bytearray(b"\x78\x01")        # deflate, 32 KiB window, no dictionary, level 0
    if not raw:
        out += b"\x01\x00\x00\xff\xff"
    for start in range(0, len(raw), _MAX_STORED):
        block = raw[start:start + _MAX_STORED]
        final = start + _MAX_STORED >= len(raw)
        out += bytes([1 if final else 0])
        out += struct.pack("<HH", len(block), len(block) ^ 0xFFFF)
        out += block
    out += struct.pack(">I", zlib.adler32(raw) & 0xFFFFFFFF)
    return bytes(out)


def encode_rgba8(pixels: np.ndarray) -> bytes:
    """PNG bytes of an (H, W, 4) uint8 array; row 0 is the top row of the image."""
    pixels = np.asarray(pixels)
    if pixels.dtype != np.uint8 or pixels.ndim != 3 or pixels.shape[2] != 4:
        raise ValueError(f"expected an (H, W, 4) uint8 array, got {pixels.dtype} {pixels.shape}")
    height, width = pixels.shape[:2]
    if height == 0 or width == 0:
        raise ValueError("a PNG needs at least one pixel")
    # filter type 0 (None) on every row: the rows are stored as they are
    raw = b"".join(b"\x00" + np.ascontiguousarray(row).tobytes() for row in pixels)
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)  # 8-bit RGBA, no interlace
    return (_SIGNATURE + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", _zlib_stored(raw))
            + _chunk(b"IEND", b""))


def write_rgba8(path: str | Path, pixels: np.ndarray) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(encode_rgba8(pixels))
    return path
