"""Textures OGRE's media needs: DDS (DXT1/3/5, uncompressed, volume, cube),
3D and cube textures in the executor, mirror addressing, and auto constants
wider than their uniform."""
from __future__ import annotations

import struct

import numpy as np
import pytest
from graph_defs import auto, compositor, material, named, output, program, quad, unit
from PIL import Image

from compositor.gl.dds import DDSError, read_dds
from compositor.gl.textures import cube_face_files
from shared_paths import SHARED

TEXTURES = SHARED / "ogre-media" / "materials" / "textures"


def dds(width: int, height: int, body: bytes, *, depth: int = 0, fourcc: bytes = b"",
        bits: int = 32, masks=(0xFF0000, 0xFF00, 0xFF, 0xFF000000), pf_flags: int = 0x41,
        caps2: int = 0) -> bytes:
    flags = 0x1007 | (0x800000 if depth else 0)
    if fourcc:
        pf_flags, bits, masks = 0x4, 0, (0, 0, 0, 0)
    head = struct.pack("<4s7I44x", b"DDS ", 124, flags, height, width, 0, depth, 0)
    head += struct.pack("<2I4s5I", 32, pf_flags, fourcc.ljust(4, b"\0") if fourcc else b"\0" * 4,
                        bits, *masks)
    head += struct.pack("<4I4x", 0x1000, caps2, 0, 0)
    assert len(head) == 128
    return head + body


@pytest.mark.parametrize("name", ["circuit.dds", "flare_alpha.dds", "particle.dds", "waves2.dds"])
def test_ogre_2d_dds_decode_as_pillow_does(name):
    path = TEXTURES / name
    if not path.is_file():
        pytest.skip(f"{path} is absent")
    d = read_dds(path.read_bytes())
    assert d.kind == "2d"
    ref = np.asarray(Image.open(path).convert("RGBA"), dtype=int)
    mine = d.pixels.astype(int)
    # DXT interpolation rounds 2/3-1/3 mixes; Pillow and this agree within 1
    assert mine.shape == ref.shape and np.abs(mine - ref).max() <= 1


@pytest.mark.parametrize("name, size", [("ASCII.dds", (16, 16, 128)),
                                        ("NoiseVolume.dds", (128, 128, 128)),
                                        ("Random3D.dds", (64, 64, 64))])
def test_ogre_volume_dds(name, size):
    path = TEXTURES / name
    if not path.is_file():
        pytest.skip(f"{path} is absent")
    d = read_dds(path.read_bytes())
    assert d.kind == "3d" and d.size == size
    # slices in file order, rows top first: the file's bytes after the header
    raw = np.frombuffer(path.read_bytes()[128:], np.uint8)
    c = d.pixels.shape[-1]
    if c == 1:
        assert np.array_equal(d.pixels.reshape(-1), raw[:d.pixels.size])
    else:           # BGRA in memory, RGBA decoded
        assert np.array_equal(d.pixels.reshape(-1, 4), raw.reshape(-1, 4)[:, [2, 1, 0, 3]])


def test_uncompressed_masks_luminance_and_16_bit():
    rgb565 = np.array([0xF800, 0x07E0, 0x001F, 0xFFFF], "<u2").tobytes()
    d = read_dds(dds(2, 2, rgb565, bits=16, masks=(0xF800, 0x07E0, 0x1F, 0)))
    assert d.pixels.tolist() == [[[255, 0, 0], [0, 255, 0]], [[0, 0, 255], [255, 255, 255]]]
    lum = read_dds(dds(2, 1, bytes([10, 200]), bits=8, masks=(0xFF, 0, 0, 0),
                       pf_flags=0x20000))
    assert lum.pixels[..., 0].tolist() == [[10, 200]]


def test_dxt1_block_with_transparent_index():
    # c0 <= c1: three colours and transparent black; indices 0,1,2,3 across row 0
    block = struct.pack("<HHI", 0x0000, 0xFFFF, 0b11100100)
    d = read_dds(dds(4, 4, block, fourcc=b"DXT1"))
    row = d.pixels[0]
    assert row[0].tolist() == [0, 0, 0, 255] and row[1].tolist() == [255, 255, 255, 255]
    assert row[2].tolist() == [128, 128, 128, 255] and row[3, 3] == 0


def test_cube_dds_faces_in_file_order():
    faces = b"".join(bytes([i * 40, 0, 0, 255]) * 4 for i in range(6))
    d = read_dds(dds(2, 2, faces, caps2=0x200 | 0xFC00))
    assert d.kind == "cube" and d.pixels.shape == (6, 2, 2, 4)
    assert d.pixels[:, 0, 0, 2].tolist() == [0, 40, 80, 120, 160, 200]   # BGRA: blue = i*40


@pytest.mark.parametrize("data, message", [
    (b"DDS " + b"\0" * 10, "not a DDS file"),
    (dds(4, 4, b"", fourcc=b"ATI2"), "compression b'ATI2' is not supported"),
    (dds(4, 4, b"\0" * 10), "truncated"),
])
def test_broken_dds(data, message):
    with pytest.raises(DDSError, match=message):
        read_dds(data)


def test_cube_face_names_follow_ogre():
    from compositor.defs.model import TextureUnitDef
    one = TextureUnitDef(texture="sky.jpg", texture_type="cubic")
    assert cube_face_files(one) == ["sky_rt.jpg", "sky_lf.jpg", "sky_up.jpg", "sky_dn.jpg",
                                    "sky_fr.jpg", "sky_bk.jpg"]
    six = TextureUnitDef(texture="f.png", texture_type="cubic",
                         attributes={"cubic_texture": ("f.png", "b.png", "l.png", "r.png",
                                                       "u.png", "d.png", "separateUV")})
    assert cube_face_files(six) == ["r.png", "l.png", "u.png", "d.png", "f.png", "b.png"]
    assert cube_face_files(TextureUnitDef(texture="env.dds", texture_type="cubic")) is None


# ----------------------------------------------------------------------
# in the executor
# ----------------------------------------------------------------------
def _run(res, name, size):
    with res.compile([name], size) as g:
        return g.render().image


def test_3d_texture_from_a_volume_dds(make_resources, tmp_path):
    # 2x1 texels, 4 slices: slice k is grey 60*k
    body = b"".join(bytes([60 * k]) * 2 for k in range(4))
    (tmp_path / "vol.dds").write_bytes(dds(2, 1, body, depth=4, bits=8, masks=(0xFF, 0, 0, 0),
                                           pf_flags=0x20000, caps2=0x200000))
    fp = program("T/Tex3D_fp", "fragment", "tex3d_fp.glsl", named("vol", "int", 0))
    mats = []
    for k in range(4):
        tu = unit("vol.dds")
        tu.texture_type = "3d"
        mats.append(material(f"T/Vol{k}", "T/Tex3D_fp", tu,
                             params=[named("w", "float", (k + 0.5) / 4)]))
    comps = [compositor(f"V{k}", output(quad(f"T/Vol{k}"))) for k in range(4)]
    res = make_resources(fp, *mats, *comps, locations=[tmp_path])
    for k in range(4):
        img = _run(res, f"V{k}", (2, 1))
        np.testing.assert_allclose(img[..., 0], 60 * k / 255, atol=1e-6)
        np.testing.assert_allclose(img[..., 3], 1.0)         # luminance: (L, L, L, 1)


def test_cube_map_from_six_images(make_resources, tmp_path):
    colours = {"rt": (255, 0, 0), "lf": (0, 255, 0), "up": (0, 0, 255), "dn": (255, 255, 0),
               "fr": (0, 255, 255), "bk": (255, 0, 255)}
    for suffix, c in colours.items():
        Image.fromarray(np.full((2, 2, 3), c, np.uint8)).save(tmp_path / f"sky_{suffix}.png")
    fp = program("T/Cube_fp", "fragment", "cube_fp.glsl", named("cube", "int", 0))
    dirs = {"rt": (1, 0, 0), "lf": (-1, 0, 0), "up": (0, 1, 0), "dn": (0, -1, 0),
            "fr": (0, 0, 1), "bk": (0, 0, -1)}
    mats, comps = [], []
    for suffix, d in dirs.items():
        tu = unit("sky.png")
        tu.texture_type = "cubic"
        mats.append(material(f"T/Cube_{suffix}", "T/Cube_fp", tu,
                             params=[named("dir", "float3", *d)]))
        comps.append(compositor(f"C_{suffix}", output(quad(f"T/Cube_{suffix}"))))
    res = make_resources(fp, *mats, *comps, locations=[tmp_path])
    for suffix, c in colours.items():
        img = _run(res, f"C_{suffix}", (1, 1))
        np.testing.assert_allclose(img[0, 0, :3], np.array(c) / 255, atol=1e-6)


def test_mirror_addressing_mirrors(make_resources, tmp_path):
    Image.fromarray(np.array([[[0, 0, 0, 255], [255, 255, 255, 255]]], np.uint8)).save(
        tmp_path / "two.png")
    m = material("T/PM", "T/Shift_fp", unit("two.png", address=("mirror", "mirror", "mirror")),
                 params=[named("shift", "float2", 0.75, 0.0)])
    res = make_resources(m, compositor("M", output(quad("T/PM"))), locations=[tmp_path])
    out = _run(res, "M", (4, 1))[0, :, 0]
    # u + 0.75 at texel centres: 0.875, 1.125, 1.375, 1.625 -> mirrored 0.875, 0.875,
    # 0.625, 0.375: texels 1, 1, 1, 0 (wrap would give 1, 0, 0, 1)
    np.testing.assert_array_equal(out, [1, 1, 1, 0])


def test_auto_constant_wider_than_its_uniform_is_truncated(make_resources, tmp_path):
    Image.fromarray(np.zeros((2, 4, 4), np.uint8)).save(tmp_path / "four.png")
    fp = program("T/Texel_fp", "fragment", "texel_fp.glsl",
                 auto("texel", "inverse_texture_size", 0))
    m = material("T/Texel", "T/Texel_fp", unit("four.png"))
    res = make_resources(fp, m, compositor("T", output(quad("T/Texel"))),
                         locations=[tmp_path])
    img = _run(res, "T", (1, 1))
    # inverse_texture_size is (1/w, 1/h, 1, 1); a vec2 takes (1/4, 1/2)
    np.testing.assert_allclose(img[0, 0, :2], [0.25, 0.5], atol=1e-7)


def test_corrupt_dds_are_dds_errors_never_tracebacks():
    rng = np.random.default_rng(7)
    good = dds(4, 4, bytes(range(64)))
    cube = dds(2, 2, b"\0" * 96, caps2=0x200 | 0xFC00)
    huge_mips = bytearray(cube)
    huge_mips[28:32] = struct.pack("<I", 0xFFFFFFFF)      # mip count: 4 billion
    cases = [bytes(huge_mips)] + [good[:n] for n in rng.integers(4, len(good), 20)]
    for _ in range(40):
        b = bytearray(good)
        for i in rng.integers(4, 128, 3):
            b[i] = int(rng.integers(0, 256))
        cases.append(bytes(b))
    for case in cases:
        try:
            read_dds(case)
        except DDSError:
            pass


def test_zero_colour_mask_reads_zero():
    d = read_dds(dds(1, 1, bytes([9, 8, 7, 6]), masks=(0xFF0000, 0, 0xFF, 0)))
    # the little-endian word 0x06070809: red (0xFF0000) 7, green (no mask) 0, blue 9
    assert d.pixels[0, 0].tolist() == [7, 0, 9]
