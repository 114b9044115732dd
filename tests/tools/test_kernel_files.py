"""The checked-in kernel textures are exactly what the generator writes."""
from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

from tools import make_kernels

from kernel_testlib import TEXTURES

EXPECTED = {
    "ssao_crytek_planes_4x4.png": (4, 4),
    "ssao_crytek_kernel_32x1.png": (32, 1),
    "ssao_hbao_rotation_jitter_4x4.png": (4, 4),
    "ssao_crease_random_32x1.png": (32, 1),
    "ssao_hemisphere_kernels_32x16.png": (32, 16),
    "ssao_volumetric_disk_32x16.png": (32, 16),
}


@pytest.mark.slow
def test_regenerated_files_are_byte_identical(tmp_path, built_textures):
    written = make_kernels.generate(tmp_path, plot=None, textures=list(built_textures.values()))
    assert sorted(p.name for p in written) == sorted(EXPECTED)
    for path in written:
        checked_in = TEXTURES / path.name
        assert checked_in.is_file(), f"{checked_in} is not checked in"
        assert path.read_bytes() == checked_in.read_bytes(), (
            f"{path.name} drifted from the generator: rerun python -m tools.make_kernels")


def test_files_have_documented_sizes_and_format():
    for name, size in EXPECTED.items():
        with Image.open(TEXTURES / name) as img:
            assert img.format == "PNG" and img.mode == "RGBA"
            assert img.size == size, name
            assert (TEXTURES / name).stat().st_size < 4096


def test_readme_documents_every_texture():
    readme = (TEXTURES / "README.md").read_text()
    for name in EXPECTED:
        assert name in readme, f"media/textures/README.md does not document {name}"
    assert "python -m tools.make_kernels" in readme


def test_two_builds_are_identical(built_textures):
    # determinism inside one process too (no global random state is used)
    from tools.kernels import hbao_rotation_jitter, hemisphere_kernels

    for build in (hbao_rotation_jitter, hemisphere_kernels):
        t = build()
        assert np.array_equal(t.pixels(), built_textures[t.file].pixels())


def test_seed_changes_the_texture(built_textures):
    from tools.kernels import hbao_rotation_jitter

    other = hbao_rotation_jitter(seed=12345)
    assert not np.array_equal(other.pixels(), built_textures[other.file].pixels())


def test_check_reports_a_tampered_file(tmp_path, built_textures, monkeypatch):
    monkeypatch.setattr(make_kernels, "build_all", lambda: list(built_textures.values()))
    make_kernels.generate(tmp_path, plot=None, textures=list(built_textures.values()))
    assert make_kernels.check(tmp_path) == []
    assert make_kernels.main(["--check", "--out", str(tmp_path)]) == 0
    target = tmp_path / "ssao_hbao_rotation_jitter_4x4.png"
    px = np.asarray(Image.open(target)).copy()
    px[0, 0, 2] ^= 1
    buf = io.BytesIO()
    Image.fromarray(px).save(buf, format="PNG")
    target.write_bytes(buf.getvalue())
    (tmp_path / "ssao_crease_random_32x1.png").unlink()
    problems = make_kernels.check(tmp_path)
    assert any("hbao" in p and "differs" in p for p in problems)
    assert any("crease" in p and "missing" in p for p in problems)
    assert make_kernels.main(["--check", "--out", str(tmp_path)]) == 1


def test_plot_is_drawn(tmp_path, built_textures):
    from tools.plot_disk import plot_disk_samples

    vol = built_textures["ssao_volumetric_disk_32x16.png"].extras["kernels"]
    path = plot_disk_samples(vol.points[0], vol.uniform[0], vol.points, tmp_path / "f.png")
    img = np.asarray(Image.open(path).convert("RGB")).astype(int)
    assert img.shape[0] == 500 and img.shape[1] == 1000
    green = (img[..., 1] > 100) & (img[..., 0] < 100) & (img[..., 2] < 100)
    black = img.sum(axis=-1) < 60
    assert green.sum() > 2000          # the uniform samples
    assert black.sum() > 500           # centroids, cell edges, circle
    assert (make_kernels.ROOT / "docs" / "images" / "volumetric_disk_samples.png").is_file()


def test_glsl_listing_matches_the_texture(built_textures):
    text = make_kernels.glsl_crytek_kernel()
    rows = [line for line in text.splitlines() if line.strip().startswith("vec4(")]
    values = np.array([[float(x) for x in r.strip().rstrip(",")[5:-1].split(",")] for r in rows])
    assert values.shape == (32, 4)
    tex = built_textures["ssao_crytek_kernel_32x1.png"]
    decoded = tex.pixels()[0].astype(float) / 255.0
    decoded[:, :3] = decoded[:, :3] * 2 - 1
    assert np.max(np.abs(values - decoded)) <= 1.0 / 255.0 + 1e-6
