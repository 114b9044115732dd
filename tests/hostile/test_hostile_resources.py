"""resources.cfg and its locations: every location that cannot serve files is
a located diagnostic (resources.cfg:LINE:COL), never "0 scripts, 0 errors";
a location serves only regular files of its own, read with a size limit."""
from __future__ import annotations

import os
import zipfile
import zlib
from pathlib import Path

import pytest

from compositor.resource_groups import MAX_FILE_BYTES, ResourceConfig

GOOD = "material Good { technique { pass { ambient 1 0 0 } } }\n"


def _cfg(tmp_path: Path, body: str | bytes) -> Path:
    (tmp_path / "good").mkdir(exist_ok=True)
    (tmp_path / "good" / "good.material").write_text(GOOD)
    cfg = tmp_path / "resources.cfg"
    head = "[General]\nFileSystem=good\n"
    cfg.write_bytes(head.encode() + (body.encode() if isinstance(body, str) else body))
    return cfg


def _check_cfg(hostile, cfg: Path, *expected: str):
    out = hostile("check", "--resources", cfg)
    out.assert_clean_error(*expected)
    assert "1 materials" in out.stdout          # the rest of the group still loads
    return out


@pytest.mark.parametrize("line,expected", [
    ("FileSystem=/no/such/dir", "resources.cfg:3:12: error: resource location of group "
                                "'General': folder '/no/such/dir' does not exist"),
    ("Zip=nothere.zip", "resources.cfg:3:5: error: resource location of group 'General': "
                        "zip file '"),
    ("Zip=good", "is a folder, not a zip file"),
    ("FileSystem=", "resources.cfg:3:12: error: empty path after 'FileSystem='"),
    ("FileSystem=good/good.material", "is a file, not a folder"),
])
def test_unusable_locations_are_located_errors(hostile, tmp_path, line, expected):
    _check_cfg(hostile, _cfg(tmp_path, line + "\n"), expected)


def test_a_corrupt_zip_is_a_located_error(hostile, tmp_path):
    (tmp_path / "bad.zip").write_bytes(b"PK\x03\x04" + os.urandom(2000))
    _check_cfg(hostile, _cfg(tmp_path, "Zip=bad.zip\n"),
               "resources.cfg:3:5: error:", "is not a readable zip file")


def test_nul_in_a_path_is_a_located_error(hostile, tmp_path):
    _check_cfg(hostile, _cfg(tmp_path, b"FileSystem=go\x00od\n"),
               "resources.cfg:3:12: error: the path contains a NUL character")


def _zip(path: Path, files: dict[str, str]) -> Path:
    with zipfile.ZipFile(path, "w", zipfile.ZIP_STORED) as zf:
        for name, text in files.items():
            zf.writestr(name, text)
    return path


def test_an_encrypted_member_is_a_located_error(hostile, tmp_path):
    z = _zip(tmp_path / "enc.zip", {"secret.material": GOOD.replace("Good", "Secret")})
    data = bytearray(z.read_bytes())
    # set the "encrypted" flag in the local and the central header, as zip -e does
    local, central = data.find(b"PK\x03\x04"), data.find(b"PK\x01\x02")
    data[local + 6] |= 1
    data[central + 8] |= 1
    z.write_bytes(bytes(data))
    out = _check_cfg(hostile, _cfg(tmp_path, "Zip=enc.zip\n"),
                     "enc.zip!secret.material: error: cannot read script: the zip member is "
                     "encrypted")
    assert out.output.count("error:") == 1


class _Repeat:
    """A stand-in deflate compressor whose output for each 16 MiB chunk of
    zeros is the same full-flushed block: a 4 GiB member costs no compression
    time (zlib's output for it would be the same bytes)."""

    def __init__(self, block: bytes, end: bytes) -> None:
        self.block, self.end = block, end

    def compress(self, data: bytes) -> bytes:
        return self.block

    def flush(self) -> bytes:
        return self.end


@pytest.fixture(scope="module")
def zip_bomb(tmp_path_factory) -> Path:
    chunk = bytes(1 << 24)
    c = zlib.compressobj(9, zlib.DEFLATED, -15)
    block = c.compress(chunk) + c.flush(zlib.Z_FULL_FLUSH)
    path = tmp_path_factory.mktemp("bomb") / "bomb.zip"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zf:
        with zf.open("bomb.material", "w", force_zip64=True) as f:
            f._compressor = _Repeat(block, c.flush())
            for _ in range(256):
                f.write(chunk)
    return path


def test_a_zip_bomb_is_not_inflated(hostile, tmp_path, zip_bomb):
    assert zip_bomb.stat().st_size < 5 * 1024 * 1024
    with zipfile.ZipFile(zip_bomb) as zf:
        assert zf.getinfo("bomb.material").file_size == 4 << 30
    (tmp_path / "bomb.zip").symlink_to(zip_bomb)
    out = hostile("check", "--resources", _cfg(tmp_path, "Zip=bomb.zip\n"), seconds=30,
                  memory_mb=1536)
    out.assert_clean_error("bomb.material: error: cannot read script: the zip member "
                           "inflates to 4.0 GiB, over the 256.0 MiB limit")


def test_a_lying_zip_header_inflates_no_further_than_the_limit(tmp_path):
    big = "// " + "x" * 5000 + "\n"
    z = _zip(tmp_path / "a.zip", {"a.material": big})
    loc = ResourceConfig.from_paths([z]).groups["General"].locations[0]
    assert loc.read("a.material") == big.encode()
    with pytest.raises(OSError, match="over the 1.0 KiB limit"):
        loc.read("a.material", limit=1024)


def _dir_with(tmp_path: Path) -> Path:
    d = tmp_path / "loc"
    d.mkdir()
    (d / "good.material").write_text(GOOD)
    return d


def test_a_fifo_in_a_location_does_not_hang(hostile, tmp_path):
    d = _dir_with(tmp_path)
    os.mkfifo(d / "pipe.material")
    out = hostile("check", d, seconds=30)
    out.assert_clean_error("pipe.material: error: 'pipe.material' is left out of group "
                           "'General': not a regular file")
    assert "1 materials" in out.stdout


def test_a_link_to_dev_zero_does_not_hang(hostile, tmp_path):
    d = _dir_with(tmp_path)
    (d / "zero.material").symlink_to("/dev/zero")
    out = hostile("check", d, seconds=30, memory_mb=1024)
    out.assert_clean_error("zero.material: error: 'zero.material' is left out of group "
                           "'General': a symbolic link to a path outside the location is not "
                           "followed")


def test_a_huge_file_is_refused_unread(hostile, tmp_path):
    d = _dir_with(tmp_path)
    with open(d / "huge.material", "wb") as f:       # sparse: costs no disk
        f.truncate(MAX_FILE_BYTES + 1)
    out = hostile("check", d, seconds=30, memory_mb=1024)
    out.assert_clean_error("huge.material: error: cannot read script: the file is 256.0 MiB, "
                           "over the 256.0 MiB limit")


def test_a_file_is_not_a_location(hostile, tmp_path):
    f = tmp_path / "hostname"
    f.write_text("box\n")
    out = hostile("graph", "SSAO/Crytek/NoFilter", "--location", f)
    out.assert_clean_error("is a file; a location is a folder or a .zip file")


def test_a_device_or_fifo_named_as_a_path_does_not_hang(hostile, tmp_path):
    fifo = tmp_path / "named.material"
    os.mkfifo(fifo)
    for target in ("/dev/zero", fifo):
        out = hostile("check", target, seconds=30, memory_mb=1024)
        out.assert_clean_error(f"{target}: error: resource location of group 'General': "
                               f"'{target}' is not a folder (a FIFO, device or socket)")


def test_a_location_lists_a_bounded_number_of_entries(tmp_path, monkeypatch):
    from compositor import resource_groups as resources
    monkeypatch.setattr(resources, "MAX_LOCATION_ENTRIES", 10)
    d = tmp_path / "big"
    for i in range(4):
        (d / f"sub{i}").mkdir(parents=True)
        for j in range(5):
            (d / f"sub{i}" / f"f{i}{j}.glsl").write_text("x")
    group = ResourceConfig.from_paths([d]).groups["General"]
    assert len(group.files()) < 10
    errors = [e for e in group.diagnostics if e.severity == "error"]
    assert len(errors) == 1
    assert "holds more than 10 files and folders; the rest are not listed" in errors[0].message


def test_damaged_zips_give_located_problems_or_read_errors_only(tmp_path):
    """Random damage to a zip (flipped bytes, truncation) surfaces as a
    location problem or an OSError on read, never as another exception
    (zipfile raises NotImplementedError, UnicodeDecodeError, zlib.error...)."""
    import io
    import random
    from compositor.resource_groups import Location
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("a.material", GOOD * 20)
        zf.writestr("b.glsl", "void main() {}\n")
    good = buf.getvalue()
    rng = random.Random(4)
    path = tmp_path / "z.zip"
    outcomes = set()
    for _ in range(400):
        data = bytearray(good)
        for _ in range(rng.randint(1, 6)):
            data[rng.randrange(len(data))] = rng.randrange(256)
        if rng.random() < 0.2:
            data = data[:rng.randrange(len(data))]
        path.write_bytes(bytes(data))
        loc = Location("Zip", path)
        if loc.problem() is not None:
            outcomes.add("problem")
            continue
        for member in loc.members():
            try:
                loc.read(member)
                outcomes.add("read")
            except OSError as exc:
                assert exc.strerror
                outcomes.add("error")
    assert outcomes == {"problem", "read", "error"}
