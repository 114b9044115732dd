"""The deterministic PNG writer: valid PNGs that decode to the exact pixels."""
import io
import zlib

import numpy as np
import pytest
from PIL import Image

from tools.png8 import encode_rgba8, write_rgba8


def _decode(data: bytes) -> np.ndarray:
    img = Image.open(io.BytesIO(data))
    assert img.mode == "RGBA"
    return np.asarray(img)


@pytest.mark.parametrize("shape", [(1, 1, 4), (4, 4, 4), (16, 32, 4), (300, 70, 4)])
def test_roundtrip_through_pillow(shape):
    rng = np.random.default_rng(3)
    px = rng.integers(0, 256, size=shape, dtype=np.uint8)
    data = encode_rgba8(px)
    assert np.array_equal(_decode(data), px)
    # the same pixels give the same bytes, different pixels different bytes
    assert encode_rgba8(px.copy()) == data
    px2 = px.copy()
    px2[0, 0, 0] ^= 1
    assert encode_rgba8(px2) != data


def test_large_image_uses_several_stored_blocks():
    # 300 x 70 x 4 + 300 filter bytes = 84300 > 65535: two stored blocks
    px = np.full((300, 70, 4), 7, dtype=np.uint8)
    data = encode_rgba8(px)
    start = data.index(b"IDAT") + 4
    length = int.from_bytes(data[start - 8:start - 4], "big")
    raw = zlib.decompress(data[start:start + length])
    assert len(raw) == 300 * (1 + 70 * 4)
    assert np.array_equal(_decode(data), px)


def test_write_creates_folders(tmp_path):
    path = write_rgba8(tmp_path / "a" / "b.png", np.zeros((2, 3, 4), np.uint8))
    assert path.is_file()
    assert _decode(path.read_bytes()).shape == (2, 3, 4)


@pytest.mark.parametrize("bad", [np.zeros((2, 2, 3), np.uint8), np.zeros((2, 2, 4), np.float32),
                                 np.zeros((0, 2, 4), np.uint8), np.zeros((4, 4), np.uint8)])
def test_rejects_what_is_not_rgba8(bad):
    with pytest.raises(ValueError):
        encode_rgba8(bad)
