"""The golden-image pytest plugin (compositor.testing)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from compositor.testing import (LEGEND_HEIGHT, check_tolerances, compare_images, file_name,
                                write_failure_images)

CFG = Path(__file__).resolve().parents[1] / "data" / "graph" / "resources.cfg"


def test_compare_images_figures():
    a = np.zeros((4, 5, 4), np.float32)
    b = a.copy()
    assert compare_images(a, b).max_error == 0.0
    b[1, 2, 3] = 0.5                  # alpha counts
    b[0, 0, 0] = 0.01
    c = compare_images(a, b, percentile=50, max_tolerance=0.1)
    assert c.max_error == 0.5 and c.bad_pixels == 1 and c.percentile_error == 0.0
    assert c.mean_error == pytest.approx((0.5 + 0.01) / 20)
    b[3, 4, 1] = np.nan
    assert compare_images(a, b).max_error == np.inf
    a[3, 4, 1] = np.nan
    assert compare_images(a, b).max_error == 0.5      # NaN where the golden has NaN: equal
    with pytest.raises(AssertionError, match="shape"):
        compare_images(a, b[:2])


def test_failure_images_are_written(tmp_path):
    a = np.random.default_rng(1).random((6, 7, 4)).astype(np.float32)
    g = a.copy()
    g[2, 3] += 1
    cmp = compare_images(a, g)
    files = write_failure_images(tmp_path / "f", a, g, cmp.error)
    assert {f.name for f in files} == {"actual.png", "golden.png", "diff.png"}
    assert np.load(tmp_path / "f" / "diff.npy").max() == pytest.approx(1.0)


TEST_MODULE = '''
def test_gradient(compositor_render, golden_image):
    img = compositor_render("Test/Copy", (16, 8))
    golden_image.check(img, max_error=1e-6, percentile=99.0, percentile_error=1e-7)
'''


def run_pytest(folder: Path, *files: str, options: tuple[str, ...] = ()
               ) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           "--compositor-resources", str(CFG), *options,
                           *[str(folder / f) for f in files or ("test_golden.py",)]],
                          cwd=folder, capture_output=True, text=True, timeout=300)


def test_golden_workflow_in_a_user_project(tmp_path):
    (tmp_path / "test_golden.py").write_text(TEST_MODULE)
    first = run_pytest(tmp_path)
    assert first.returncode == 1, first.stdout + first.stderr
    golden = tmp_path / "test_golden" / "test_gradient.npz"
    assert golden.is_file() and golden.with_suffix(".png").is_file()
    assert "File not found" in first.stdout

    second = run_pytest(tmp_path)
    assert second.returncode == 0, second.stdout + second.stderr

    data = dict(np.load(golden))
    data["image"][0, 0, 0] += 0.25
    np.savez(golden, **data)
    third = run_pytest(tmp_path)
    assert third.returncode == 1
    assert "max error 0.25" in third.stdout and "1 pixels over" in third.stdout
    failure = tmp_path / "failures" / "test_golden.test_gradient"
    assert (failure / "diff.png").is_file()

    data["image"][0, 0, 0] -= 0.25
    np.savez(golden, **data)
    fourth = run_pytest(tmp_path)
    assert fourth.returncode == 0, fourth.stdout + fourth.stderr
    assert not failure.exists(), "a passing test leaves no failure images behind"


def test_diff_image_has_a_labelled_colour_scale(tmp_path):
    from PIL import Image
    a = np.zeros((8, 16, 4), np.float32)
    g = a.copy()
    g[1, 1, 0] = 0.5
    g[2, 2, 0] = np.inf
    cmp = compare_images(a, g)
    write_failure_images(tmp_path, a, g, cmp.error)
    diff = np.asarray(Image.open(tmp_path / "diff.png").convert("RGB")).astype(int)
    assert diff.shape[0] == 8 + LEGEND_HEIGHT and diff.shape[1] >= 200
    assert tuple(diff[1, 1]) == (255, 255, 255) and tuple(diff[2, 2]) == (255, 0, 0)
    bar = diff[8 + 8, :, 0]                                   # a row through the bar
    ramp = bar[4:diff.shape[1] - 40]
    assert ramp[0] == 0 and ramp[-1] == 255 and (np.diff(ramp) >= 0).all()
    assert (diff[8 + 8, -20] == (255, 0, 0)).all()           # the swatch of infinite errors
    labels = diff[8 + 15:, :, :]
    assert (labels > 160).all(axis=-1).sum() > 20            # the values are written


@pytest.mark.parametrize("bad", [{"max_error": float("nan")}, {"max_error": -1.0},
                                 {"max_error": float("inf")},
                                 {"max_error": 0.1, "percentile_error": float("nan")},
                                 {"max_error": 0.1, "mean_error": -0.5},
                                 {"max_error": 0.1, "percentile": 101.0},
                                 {"max_error": 0.1, "percentile": float("nan")}])
def test_tolerances_must_be_finite_and_not_negative(bad):
    args = {"percentile": 99.0, "percentile_error": None, "mean_error": None, **bad}
    with pytest.raises(ValueError, match="must be"):
        check_tolerances(**args)


def test_file_names_keep_old_goldens_and_separate_punctuation():
    assert file_name("test_cornell_golden[Crytek-NoFilter]") == \
        "test_cornell_golden_Crytek_NoFilter_"
    assert file_name("test_gradient") == "test_gradient"
    names = {file_name(i) for i in ("test_x[crytek/nofilter]", "test_x[crytek-nofilter]",
                                    "test_x[crytek.nofilter]", "test_x[crytek_nofilter]",
                                    "test_x_crytek_nofilter_")}
    assert len(names) == 5


USER_TESTS = '''
import pytest


@pytest.mark.parametrize("variant", ["crytek/nofilter", "crytek-nofilter"])
def test_ids(compositor_render, golden_image, variant):
    img = compositor_render("Test/Copy", (16, 8))
    golden_image.check(img * (0.5 if "/" in variant else 1.0), max_error=1e-6)


@pytest.mark.parametrize("variant", ["nofilter"])
def test_ids_crytek(compositor_render, golden_image, variant):
    # Its name meets test_ids[crytek-nofilter]'s: an error, not a shared file.
    golden_image.check(compositor_render("Test/Copy", (16, 8)), max_error=1e-6)


def test_nan_tolerance(compositor_render, golden_image):
    golden_image.check(compositor_render("Test/Copy", (16, 8)), max_error=float("nan"))
'''

OTHER_MODULE = '''
def test_gradient(compositor_render, golden_image):
    img = compositor_render("Test/Copy", (16, 8))
    golden_image.check(img * 0.5, max_error=1e-6)
'''


def test_golden_plugin_hostile_cases(tmp_path):
    (tmp_path / "test_user.py").write_text(USER_TESTS)
    first = run_pytest(tmp_path, "test_user.py")
    out = first.stdout + first.stderr
    assert "max_error must be a finite number >= 0, got nan" in out, out
    assert "would share the golden file" in out, out
    # Ids that differ only in punctuation get a golden each, so both pass next time.
    goldens = sorted(p.name for p in (tmp_path / "test_user").glob("*.npz"))
    assert len(goldens) == 2, goldens
    second = run_pytest(tmp_path, "test_user.py", options=("-k", "test_ids and not test_ids_crytek"))
    assert second.returncode == 0, second.stdout + second.stderr

    # Two modules with a test of one name: failure images do not collide.
    (tmp_path / "test_golden.py").write_text(TEST_MODULE)
    (tmp_path / "test_other.py").write_text(OTHER_MODULE)
    run_pytest(tmp_path, "test_golden.py", "test_other.py")
    for module in ("test_golden", "test_other"):
        golden = tmp_path / module / "test_gradient.npz"
        data = dict(np.load(golden))
        data["image"] = data["image"] + 0.125
        np.savez(golden, **data)
    failed = run_pytest(tmp_path, "test_golden.py", "test_other.py")
    assert failed.returncode == 1 and "2 failed" in failed.stdout, failed.stdout
    own = np.load(tmp_path / "failures" / "test_golden.test_gradient" / "actual.npy")
    other = np.load(tmp_path / "failures" / "test_other.test_gradient" / "actual.npy")
    assert np.allclose(other, own * 0.5)

    # --force-regen rewrites the .npz and the PNG beside it, without
    # pytest-regressions' table advising --force-regen, and fails once.
    png = tmp_path / "test_golden" / "test_gradient.png"
    png.write_bytes(b"stale")
    regen = run_pytest(tmp_path, "test_golden.py", options=("--force-regen",))
    assert regen.returncode == 1 and "rewrote the golden image" in regen.stdout, regen.stdout
    assert "obtained" not in regen.stdout and "Use --force-regen" not in regen.stdout
    from PIL import Image
    assert Image.open(png).size == (16, 8)
    assert not (tmp_path / "failures" / "test_golden.test_gradient").exists()
    again = run_pytest(tmp_path, "test_golden.py", options=("--force-regen",))
    assert again.returncode == 0, again.stdout      # matching goldens are left alone
