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
    infinite error. Tolerances must be finite and >= 0 (a NaN tolerance would
    pass anything). On failure the actual, golden and difference images
    (the difference with a colour scale) are written to
    ``<test folder>/failures/<module>.<test id>/`` (PNG and .npy; removed
    again when the test passes) and the message gives the figures. The
    first run writes the golden file and a PNG of it beside it and fails,
    so that a new golden is always looked at before it is committed;
    ``--force-regen`` (pytest-regressions' option) rewrites both for the
    images that no longer match and fails those tests once, and
    ``--regen-all`` rewrites every golden.

    Golden files are named after the test id (``test_x[a-b]`` ->
    ``test_x_a_b_.npz``); an id with other punctuation gets a short hash of
    the exact id as well (``test_x[a/b]`` -> ``test_x_a_b_-1f2e3d4c.npz``),
    so ids that differ only in punctuation never share a file.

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

import hashlib
import math
import re
import shutil
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import pytest


class CompositorWarning(UserWarning):
    """A warning of the render graph (a sampler reading an empty unit, ...)."""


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
    so its largest finite value is white (infinite errors are red), with a
    legend bar below it that gives the scale's values."""
    import numpy as np

    from compositor.cachedir import atomic_write
    from compositor.gl.readback import save_image
    out = []
    for name, img in (("actual", actual), ("golden", golden)):
        data = np.asarray(img, np.float32)
        atomic_write(folder / f"{name}.npy", lambda f, d=data: np.save(f, d), output=True)
        out.append(save_image(_displayable(img), folder / f"{name}.png"))
    err = np.asarray(error, np.float32)
    atomic_write(folder / "diff.npy", lambda f: np.save(f, err), output=True)
    legend = diff_with_legend(err)
    out.append(atomic_write(folder / "diff.png", lambda f: legend.save(f, format="PNG"),
                            output=True))
    return out


#: Height of the legend strip below a difference image, pixels.
LEGEND_HEIGHT = 34


def diff_with_legend(error: Any) -> Any:
    """The per-pixel error as a grey PIL image (0 black, the largest finite
    error white, infinite red) above a bar of the same scale labelled with
    its values; at least 200 pixels wide so that the labels fit."""
    import numpy as np
    from PIL import Image, ImageDraw

    err = np.asarray(error, np.float64)
    finite = np.isfinite(err)
    top = float(err[finite].max()) if finite.any() else 0.0
    scaled = np.where(finite, err / (top if top > 0 else 1.0), 1.0)
    grey = (np.clip(scaled, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
    rgb = np.stack([grey, np.where(finite, grey, 0), np.where(finite, grey, 0)], -1)
    h, w = err.shape
    width = max(w, 200)
    canvas = Image.new("RGB", (width, h + LEGEND_HEIGHT), (32, 32, 32))
    canvas.paste(Image.fromarray(rgb.astype(np.uint8), "RGB"), (0, 0))
    draw = ImageDraw.Draw(canvas)
    x0, x1 = 4, width - (40 if not finite.all() else 4)
    bar_top = h + 4
    for x in range(x0, x1):
        v = int(round(255 * (x - x0) / max(1, x1 - 1 - x0)))
        draw.line([(x, bar_top), (x, bar_top + 9)], fill=(v, v, v))
    if not finite.all():
        draw.rectangle([x1 + 6, bar_top, width - 4, bar_top + 9], fill=(255, 0, 0))
        draw.text((x1 + 6, bar_top + 11), "inf", fill=(255, 255, 255))
    for frac, anchor in ((0.0, "la"), (0.5, "ma"), (1.0, "ra")):
        x = x0 + frac * (x1 - 1 - x0)
        draw.text((x, bar_top + 11), f"{frac * top:.3g}", fill=(255, 255, 255), anchor=anchor)
    return canvas


def check_tolerances(max_error: float, percentile: float, percentile_error: float | None,
                     mean_error: float | None) -> None:
    """A ValueError for a tolerance that is not a finite number >= 0 (NaN
    compares false with everything, so ``max_error=nan`` would pass any image)
    or a percentile outside [0, 100]."""
    for name, value in (("max_error", max_error), ("percentile_error", percentile_error),
                        ("mean_error", mean_error)):
        if value is None and name != "max_error":
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or value < 0:
            raise ValueError(f"golden_image.check: {name} must be a finite number >= 0, "
                             f"got {value!r}")
    if isinstance(percentile, bool) or not isinstance(percentile, (int, float)) \
            or not 0 <= percentile <= 100:
        raise ValueError(f"golden_image.check: percentile must be in [0, 100], "
                         f"got {percentile!r}")


_PLAIN_ID = re.compile(r"\w+(\[[A-Za-z0-9]+(-[A-Za-z0-9]+)*\])?")


def file_name(test_id: str) -> str:
    """A file name for a test id: the id with every non-word character as
    ``_`` (the names golden files have always had), and a hash of the exact
    id added when the id has punctuation beyond pytest's ``[a-b]``, so that
    ``x[a/b]`` and ``x[a-b]`` get different files."""
    name = re.sub(r"\W", "_", test_id)
    if _PLAIN_ID.fullmatch(test_id) and not (name.endswith("_") and "[" not in test_id):
        return name
    return f"{name}-{hashlib.sha1(test_id.encode('utf-8')).hexdigest()[:8]}"


def _displayable(img):
    import numpy as np
    a = np.asarray(img, np.float32)
    if a.ndim == 3 and a.shape[2] == 4:
        a = a[..., :3]         # alpha is compared, but a PNG with alpha 0 shows nothing
    return a


#: Golden file -> the test id that uses it, for the session: two ids whose
#: names still meet in one file are an error, not a shared golden.
_CLAIMED: dict[Path, str] = {}


class GoldenImage:
    """The ``golden_image`` fixture."""

    def __init__(self, request: pytest.FixtureRequest, original_datadir: Path) -> None:
        self.request = request
        self.datadir = Path(original_datadir)

    def path(self, basename: str | None = None) -> Path:
        name = basename or file_name(self.request.node.name)
        return self.datadir / f"{name}.npz"

    def failure_folder(self) -> Path:
        """``failures/<module>.<test id>`` beside the test file: keyed by the
        whole node id below the folder, so two modules' (or classes') tests of
        one name do not write over each other's images."""
        node = self.request.node
        inner = node.nodeid.split("::", 1)[1] if "::" in node.nodeid else node.name
        return Path(node.fspath).parent / "failures" / (
            f"{Path(node.fspath).stem}.{file_name(inner)}")

    def _write_golden(self, img, path: Path) -> None:
        import numpy as np

        from compositor.cachedir import atomic_write
        from compositor.gl.readback import save_image
        atomic_write(path, lambda f: np.savez_compressed(f, image=img), output=True)
        save_image(_displayable(img), path.with_suffix(".png"))

    def check(self, image, *, max_error: float, percentile: float = 99.0,
              percentile_error: float | None = None, mean_error: float | None = None,
              basename: str | None = None) -> ImageComparison | None:
        """Compare ``image`` with its golden copy; tolerances are absolute."""
        __tracebackhide__ = True
        import numpy as np
        check_tolerances(max_error, percentile, percentile_error, mean_error)
        img = np.asarray(image, dtype=np.float32)
        path = self.path(basename)
        if basename is None:
            owner = _CLAIMED.setdefault(path.resolve(), self.request.node.nodeid)
            if owner != self.request.node.nodeid:
                raise ValueError(f"golden_image: tests '{owner}' and "
                                 f"'{self.request.node.nodeid}' would share the golden file "
                                 f"{path}; give one of them basename=")
        cfg = self.request.config
        if cfg.getoption("regen_all", False) or not path.is_file():
            new = not path.is_file()
            self._write_golden(img, path)
            pytest.fail(("File not found in data directory, created:" if new else
                         "--regen-all: rewrote the golden image:")
                        + f"\n- {path}\n- {path.with_suffix('.png')} (look at it before "
                          f"committing both)", pytrace=False)
        with np.load(path) as data:
            golden = data["image"]
        try:
            cmp = compare_images(img, golden, percentile, max_error)
        except AssertionError:
            if not cfg.getoption("force_regen", False):
                raise
            cmp = None
        problems = []
        if cmp is None:
            pass
        elif cmp.max_error > max_error:
            problems.append(f"max error {cmp.max_error:.6g} > {max_error:g} "
                            f"({cmp.bad_pixels} pixels over)")
        if cmp is not None and percentile_error is not None \
                and cmp.percentile_error > percentile_error:
            problems.append(f"{percentile:g}th percentile error {cmp.percentile_error:.6g} > "
                            f"{percentile_error:g}")
        if cmp is not None and mean_error is not None and cmp.mean_error > mean_error:
            problems.append(f"mean error {cmp.mean_error:.6g} > {mean_error:g}")
        folder = self.failure_folder()
        if (cmp is None or problems) and cfg.getoption("force_regen", False):
            self._write_golden(img, path)
            shutil.rmtree(folder, ignore_errors=True)
            why = "; ".join(problems) if cmp is not None else "the shape changed"
            pytest.fail(f"--force-regen: rewrote the golden image ({why}):\n- {path}\n- "
                        f"{path.with_suffix('.png')} (look at it before committing both)",
                        pytrace=False)
        if problems:
            files = write_failure_images(folder, img, golden, cmp.error)
            raise AssertionError(f"image differs from {path}: " + "; ".join(problems)
                                 + f"\n({cmp.summary()})\nwritten: "
                                 + ", ".join(str(f) for f in files))
        # Images of an earlier failure would say this test still fails.
        shutil.rmtree(folder, ignore_errors=True)
        return cmp


@pytest.fixture
def golden_image(request: pytest.FixtureRequest, original_datadir: Path) -> GoldenImage:
    """Compare float32 images with golden copies (see :mod:`compositor.testing`)."""
    return GoldenImage(request, original_datadir)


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
                from compositor.scene.presets import load_sample
                scene = load_sample(sample)
            elif mesh is not None:
                from compositor.scene.load import load_mesh
                scene = load_mesh(mesh, camera=camera)
        keep = [texture] if texture else []
        with res.compile(chain, tuple(size), keep=keep) as graph:
            for w in graph.plan.warnings:
                # Said where pytest shows it; a test that must not have any
                # can turn warnings into errors (-W error).
                warnings.warn(str(w), CompositorWarning, stacklevel=2)
            for name, value in (params or {}).items():
                graph.set_param(name, value)
            frame = None
            for _ in range(max(1, frames)):
                frame = graph.render(scene, camera, time=time)
            return frame.texture(texture, mrt) if texture else frame.image

    yield render
    for res in made:
        res.release()
