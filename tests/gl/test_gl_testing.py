"""The golden-image pytest plugin (compositor.testing)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from compositor.testing import compare_images, write_failure_images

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


def run_pytest(folder: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           "--compositor-resources", str(CFG), str(folder / "test_golden.py")],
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
    assert (tmp_path / "failures" / "test_gradient" / "diff.png").is_file()
