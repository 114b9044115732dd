"""pytest plugin: golden-image tests for compositor chains.

Registered as the ``compositor`` pytest plugin (entry point ``pytest11``), so
any project that installs this package gets two fixtures:

``compositor_render(chain, size, **options) -> np.ndarray``
    Renders ``chain`` (names separated by commas, or a script chain) at
    ``size`` and returns the output as H x W x C float32, top row first.
    Options: ``sample="cornell"`` or ``mesh="file.glb"`` or ``scene=Scene``,
    ``camera=Camera``, ``params={"name": value}`` (as ``set_param``),
    ``texture="Comp:tex"`` / ``mrt=1`` (read a texture instead of the output),
    ``frames=1``, ``time=0.0`` (fixed, so ``time`` auto constants are
    reproducible), ``resources=Resources | "path/resources.cfg"``.
    The default resources are ``--compositor-resources CFG`` (or the ini
    option ``compositor_resources``), else the project's ``resources.cfg``.

``golden_image.check(image, *, max_error, percentile=99.0, percentile_error, ...)``
    Compares a float32 image with its golden copy ``<test module>/<test
    name>.npz`` (pytest-datadir's folder beside the test file) using three
    tolerances set per test: the largest per-pixel error (the error of a
    pixel is its largest channel difference, alpha included), the error at a
    high percentile, and optionally the mean. NaN against a number is an
    infinite error. On failure the actual, golden and difference images are
    written to ``<test folder>/failures/<name>/`` (PNG and .npy) and the
    message gives the figures. The first run, and ``--force-regen``, write
    the golden file (through pytest-regressions' ``ndarrays_regression``) and
    fail, so a regenerated golden is always looked at before it is
    committed.

Adding a golden test for a new compositor script (see docs/tutorial.md)::

    def test_my_edges(compositor_render, golden_image):
        img = compositor_render("SSAO/GBuffer,My/Edges", (200, 150), sample="cornell")
        golden_image.check(img, max_error=2e-3, percentile=99.5, percentile_error=1e-4)

Run it once (it fails, writing ``test_my_edges.npz``), look at the PNG it
wrote next to it, then commit both.

pytest-regressions' own ``image_regression`` scores only the mean
difference of 8-bit RGB images (alpha dropped), which lets a broken corner
or a float target clamped at 1 through; hence this fixture.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("compositor", "compositor golden images")
    group.addoption("--compositor-resources", metavar="CFG", default=None,
                    help="resources.cfg the compositor_render fixture loads scripts from "
                         "(default: the ini option compositor_resources, else the project's)")
    parser.addini("compositor_resources", "resources.cfg for compositor_render", default="")


# ---------------------------------------------------------------------------
# comparison (no GL, no pytest state: usable on its own)
# ---------------------------------------------------------------------------

@dataclass
class ImageComparison:
    """Per-pixel error figures of ``actual`` against ``golden``."""

    max_error: float
    percentile: float
    percentile_error: float
    mean_error: float
    bad_pixels: int               # pixels over the max tolerance
    error: "Any"                  # H x W per-pixel error (numpy)

    def summary(self) -> str:
        return (f"max error {self.max_error:.6g}, {self.percentile:g}th percentile "
                f"{self.percentile_error:.6g}, mean {self.mean_error:.6g}")


def compare_images(actual, golden, percentile: float = 99.0,
                   max_tolerance: float | None = None) -> ImageComparison:
    """Per-pixel errors: the largest absolute channel difference of each pixel
    (NaN or inf against a finite value counts as infinite)."""
    import numpy as np
    a = np.asarray(actual, dtype=np.float64)
    g = np.asarray(golden, dtype=np.float64)
    if a.shape != g.shape:
        raise AssertionError(f"image shape {a.shape} differs from the golden {g.shape}")
    if a.ndim == 2:
        a, g = a[..., None], g[..., None]
    with np.errstate(invalid="ignore"):
        diff = np.abs(a - g)
    same_nonfinite = (~np.isfinite(a)) & (~np.isfinite(g)) & (
        (np.isnan(a) & np.isnan(g)) | (a == g))
    diff = np.where(same_nonfinite, 0.0, diff)
    diff = np.where(np.isnan(diff), np.inf, diff)
    err = diff.max(axis=-1)
    tol = max_tolerance if max_tolerance is not None else 0.0
    return ImageComparison(float(err.max()) if err.size else 0.0, percentile,
                           # "higher": no interpolation, so infinite errors stay infinite
                           float(np.percentile(err, percentile, method="higher"))
                           if err.size else 0.0,
                           float(err.mean()) if err.size else 0.0,
                           int((err > tol).sum()), err)


def write_failure_images(folder: Path, actual, golden, error) -> list[Path]:
    """actual/golden/diff as .npy and PNG; the diff PNG is the error scaled
    so its largest finite value is white (infinite errors are red)."""
    import numpy as np

    from compositor.gl.readback import save_image
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for name, img in (("actual", actual), ("golden", golden)):
        np.save(folder / f"{name}.npy", np.asarray(img, np.float32))
        out.append(save_image(_displayable(img), folder / f"{name}.png"))
    np.save(folder / "diff.npy", np.asarray(error, np.float32))
    finite = np.isfinite(error)
    top = float(error[finite].max()) if finite.any() else 1.0
    scaled = np.where(finite, error / (top if top > 0 else 1.0), 1.0)
    rgb = np.stack([scaled, np.where(finite, scaled, 0.0), np.where(finite, scaled, 0.0)], -1)
    out.append(save_image(rgb, folder / "diff.png"))
    return out


def _displayable(img):
    import numpy as np
    a = np.asarray(img, np.float32)
    if a.ndim == 3 and a.shape[2] == 4:
        a = a[..., :3]         # alpha is compared, but a PNG with alpha 0 shows nothing
    return a


class GoldenImage:
    """The ``golden_image`` fixture."""

    def __init__(self, request: pytest.FixtureRequest, ndarrays_regression,
                 original_datadir: Path) -> None:
        self.request = request
        self.regression = ndarrays_regression
        self.datadir = Path(original_datadir)

    def path(self, basename: str | None = None) -> Path:
        name = basename or re.sub(r"[\W]", "_", self.request.node.name)
        return self.datadir / f"{name}.npz"

    def check(self, image, *, max_error: float, percentile: float = 99.0,
              percentile_error: float | None = None, mean_error: float | None = None,
              basename: str | None = None) -> ImageComparison | None:
        """Compare ``image`` with its golden copy; tolerances are absolute."""
        __tracebackhide__ = True
        import numpy as np
        img = np.asarray(image, dtype=np.float32)
        path = self.path(basename)
        cfg = self.request.config
        regen = cfg.getoption("force_regen", False) or cfg.getoption("regen_all", False)
        if regen or not path.is_file():
            # pytest-regressions writes the file and fails, so it gets looked at.
            path.parent.mkdir(parents=True, exist_ok=True)
            if not regen:
                # An image to look at beside the new golden.
                from compositor.gl.readback import save_image
                save_image(_displayable(img), path.with_suffix(".png"))
            self.regression.check({"image": img}, fullpath=path,
                                  default_tolerance={"atol": max_error, "rtol": 0.0})
            return None
        with np.load(path) as data:
            golden = data["image"]
        cmp = compare_images(img, golden, percentile, max_error)
        problems = []
        if cmp.max_error > max_error:
            problems.append(f"max error {cmp.max_error:.6g} > {max_error:g} "
                            f"({cmp.bad_pixels} pixels over)")
        if percentile_error is not None and cmp.percentile_error > percentile_error:
            problems.append(f"{percentile:g}th percentile error {cmp.percentile_error:.6g} > "
                            f"{percentile_error:g}")
        if mean_error is not None and cmp.mean_error > mean_error:
            problems.append(f"mean error {cmp.mean_error:.6g} > {mean_error:g}")
        if problems:
            folder = Path(self.request.node.fspath).parent / "failures" / path.stem
            files = write_failure_images(folder, img, golden, cmp.error)
            raise AssertionError(f"image differs from {path}: " + "; ".join(problems)
                                 + f"\n({cmp.summary()})\nwritten: "
                                 + ", ".join(str(f) for f in files))
        return cmp


@pytest.fixture
def golden_image(request: pytest.FixtureRequest, ndarrays_regression,
                 original_datadir: Path) -> GoldenImage:
    """Compare float32 images with golden copies (see :mod:`compositor.testing`)."""
    return GoldenImage(request, ndarrays_regression, original_datadir)


# ---------------------------------------------------------------------------
# rendering
# ---------------------------------------------------------------------------

@pytest.fixture(scope="session")
def compositor_resources(pytestconfig: pytest.Config):
    """The Resources of ``--compositor-resources`` (else the project's)."""
    from compositor.api import Resources
    cfg = pytestconfig.getoption("compositor_resources") or \
        pytestconfig.getini("compositor_resources") or None
    if cfg and not Path(cfg).is_absolute():
        cfg = Path(pytestconfig.rootpath) / cfg
    res = Resources.from_cfg(cfg)
    yield res
    res.release()


@pytest.fixture
def compositor_render(compositor_resources, request) -> Callable[..., Any]:
    """Render a chain to a float32 image (see :mod:`compositor.testing`)."""
    made = []

    def render(chain, size=(200, 150), *, scene=None, sample: str | None = None,
               mesh: str | Path | None = None, camera=None, params: dict | None = None,
               texture: str | None = None, mrt: int | str = 0, frames: int = 1,
               time: float = 0.0, resources=None):
        from compositor.api import Resources
        res = resources if resources is not None else compositor_resources
        if isinstance(res, (str, Path)):
            res = Resources.from_cfg(res)
            made.append(res)
        if scene is None:
            if sample is not None:
                from compositor.scene.samples import load_sample
                scene = load_sample(sample)
            elif mesh is not None:
                from compositor.scene.load import load_mesh
                scene = load_mesh(mesh, camera=camera)
        keep = [texture] if texture else []
        with res.compile(chain, tuple(size), keep=keep) as graph:
            for name, value in (params or {}).items():
                graph.set_param(name, value)
            frame = None
            for _ in range(max(1, frames)):
                frame = graph.render(scene, camera, time=time)
            return frame.texture(texture, mrt) if texture else frame.image

    yield render
    for res in made:
        res.release()
