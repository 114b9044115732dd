"""Error of an AO image against the reference, on the pixels that have geometry.

Every metric is computed over the same mask: the reference's finite pixels
(background excluded), or a mask the caller gives (a subset of them).

Space
-----
``space="linear"`` (the default) compares AO values as they are: AO is a
linear quantity (a fraction of the cosine-weighted hemisphere), and it is
what techniques are tuned against (XeGTAO's auto-tune minimises linear MSE).
``space="display"`` first encodes both images with the sRGB transfer curve
(after clipping to [0, 1], since a display shows nothing else), which weighs
errors in dark creases more, as a viewer of a gamma-correct display sees them.
RMSE, MAE, PSNR and SSIM follow ``space``. FLIP always models a viewer of a
gamma-correct display, whatever ``space`` says: it is given the values with
their encoding declared (linear values as linear, encoded ones as sRGB), so
its answer is the same in both spaces.

* **RMSE, MAE** over the masked pixels; **PSNR** = ``10 log10(1 / MSE)`` dB
  (data range 1; ``inf`` for identical images).
* **SSIM** (scikit-image; ``data_range=1``, Gaussian weights with sigma 1.5,
  population covariances, as Wang et al. 2004): computed on the whole image
  with the background of *both* images filled with the same value (1, open
  sky), so background never differs, then the SSIM map is averaged over the
  mask less the 5-pixel image border, where the window leaves the image
  (scikit-image crops the same border from its mean). Undefined (NaN) for
  images smaller than the 11x11 window.
* **FLIP** (NVIDIA's LDR-FLIP, ``flip-evaluator``; its default viewing
  conditions, 67 pixels per degree, unless ``ppd`` is given): the grey
  image repeated to three channels (H x W x 3 float32: flip-evaluator
  crashes the process on H x W x 1), background filled as for SSIM, the
  error map averaged over the mask.

Bad values in the result are counted, not hidden: a NaN or Inf inside the
mask is replaced by the value farthest from the reference in [0, 1] (the
worst possible answer) and reported in ``nonfinite``. Values outside [0, 1]
are kept in linear space (they are errors) and clipped in display space and
for FLIP (which cannot take them).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from compositor.errors import UsageError

SPACES = ("linear", "display")
#: Background fill for SSIM and FLIP: the same in both images, so it never differs.
BACKGROUND_FILL = 1.0
SSIM_SIGMA = 1.5
#: scikit-image's window for Gaussian weights: 2 * int(3.5 * sigma + 0.5) + 1.
SSIM_WINDOW = 2 * int(3.5 * SSIM_SIGMA + 0.5) + 1
#: None: FLIP's own default viewing conditions (0.7 m from a 0.7 m wide 3840-pixel
#: display, 67.02 pixels per degree).
DEFAULT_PPD: float | None = None
#: The names of the metrics, in report order; lower is better except PSNR and SSIM.
METRIC_NAMES = ("rmse", "mae", "psnr", "ssim", "flip")
HIGHER_IS_BETTER = frozenset({"psnr", "ssim"})


@dataclass(frozen=True)
class Metrics:
    rmse: float
    mae: float
    psnr: float
    ssim: float
    flip: float
    pixels: int        # masked pixels compared
    nonfinite: int     # NaN/Inf result pixels inside the mask (scored as worst)
    space: str

    def as_dict(self) -> dict:
        return asdict(self)


def srgb_encode(x: np.ndarray | float) -> np.ndarray:
    """IEC 61966-2-1 transfer curve, for values in [0, 1]."""
    x = np.asarray(x, dtype=np.float64)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(np.maximum(x, 0.0), 1 / 2.4)
                    - 0.055)


def _as_image(a: np.ndarray, what: str) -> np.ndarray:
    arr = np.asarray(a)
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[..., 0]
    if arr.ndim != 2:
        raise UsageError(f"{what} must be a grey H x W image, got shape {arr.shape}")
    if not np.issubdtype(arr.dtype, np.number):
        raise UsageError(f"{what} must be numeric, got dtype {arr.dtype}")
    return arr.astype(np.float64)


@dataclass
class Prepared:
    """Result and reference made comparable: finite where ``mask``, filled elsewhere."""

    result: np.ndarray      # float64 (H, W), in the metric space
    reference: np.ndarray   # float64 (H, W), in the metric space
    mask: np.ndarray        # bool (H, W)
    nonfinite: int
    space: str


def prepare(result: np.ndarray, reference: np.ndarray, mask: np.ndarray | None = None,
            space: str = "linear") -> Prepared:
    """Check shapes, apply the mask and the space, score non-finite results as worst."""
    if space not in SPACES:
        raise UsageError(f"unknown metric space '{space}'; expected one of {', '.join(SPACES)}")
    ref = _as_image(reference, "reference")
    res = _as_image(result, "result")
    if res.shape != ref.shape:
        raise UsageError(f"result is {res.shape[1]}x{res.shape[0]} but the reference is "
                         f"{ref.shape[1]}x{ref.shape[0]}")
    valid = np.isfinite(ref)
    if mask is None:
        m = valid
    else:
        m = np.asarray(mask, dtype=bool)
        if m.shape != ref.shape:
            raise UsageError(f"mask shape {m.shape} differs from the reference's {ref.shape}")
        m = m & valid
    bad = m & ~np.isfinite(res)
    worst = np.where(ref >= 0.5, 0.0, 1.0)
    res = np.where(bad, worst, res)
    if space == "display":
        res = srgb_encode(np.clip(res, 0.0, 1.0))
        ref = srgb_encode(np.clip(np.where(valid, ref, BACKGROUND_FILL), 0.0, 1.0))
    fill = BACKGROUND_FILL if space == "linear" else float(srgb_encode(BACKGROUND_FILL))
    ref = np.where(m, ref, fill)
    res = np.where(m, res, fill)
    return Prepared(res, ref, m, int(bad.sum()), space)


def rmse(p: Prepared) -> float:
    if not p.mask.any():
        return math.nan
    d = p.result[p.mask] - p.reference[p.mask]
    return float(np.sqrt(np.mean(d * d)))


def mae(p: Prepared) -> float:
    if not p.mask.any():
        return math.nan
    return float(np.mean(np.abs(p.result[p.mask] - p.reference[p.mask])))


def psnr(p: Prepared) -> float:
    e = rmse(p)
    if math.isnan(e):
        return math.nan
    return math.inf if e == 0.0 else float(-20.0 * math.log10(e))


def ssim(p: Prepared) -> float:
    if not p.mask.any() or min(p.mask.shape) < SSIM_WINDOW:
        return math.nan
    from skimage.metrics import structural_similarity

    _, smap = structural_similarity(p.reference, p.result, data_range=1.0,
                                    gaussian_weights=True, sigma=SSIM_SIGMA,
                                    use_sample_covariance=False, full=True)
    pad = (SSIM_WINDOW - 1) // 2
    inner = np.zeros_like(p.mask)
    inner[pad:-pad, pad:-pad] = p.mask[pad:-pad, pad:-pad]
    if not inner.any():
        return math.nan
    return float(np.mean(smap[inner]))


def flip(p: Prepared, ppd: float | None = DEFAULT_PPD) -> float:
    if not p.mask.any():
        return math.nan
    import flip_evaluator

    def rgb(a: np.ndarray) -> np.ndarray:
        # H x W x 3 float32 in [0, 1]: flip-evaluator's LDR input (H x W x 1 crashes it).
        return np.ascontiguousarray(
            np.repeat(np.clip(a, 0.0, 1.0)[..., None], 3, axis=2), dtype=np.float32)

    fmap, _, _ = flip_evaluator.evaluate(rgb(p.reference), rgb(p.result), "LDR",
                                         inputsRGB=(p.space == "display"), applyMagma=False,
                                         computeMeanError=False,
                                         parameters={} if ppd is None else {"ppd": float(ppd)})
    fmap = np.asarray(fmap).reshape(p.mask.shape)
    return float(np.mean(fmap[p.mask]))


def compare(result: np.ndarray, reference: np.ndarray, mask: np.ndarray | None = None, *,
            space: str = "linear", ppd: float | None = DEFAULT_PPD) -> Metrics:
    """Every metric of ``result`` against ``reference`` (NaN = background) on the mask."""
    p = prepare(result, reference, mask, space)
    return Metrics(rmse=rmse(p), mae=mae(p), psnr=psnr(p), ssim=ssim(p), flip=flip(p, ppd),
                   pixels=int(p.mask.sum()), nonfinite=p.nonfinite, space=space)


def error_map(result: np.ndarray, reference: np.ndarray, signed: bool = False) -> np.ndarray:
    """Per-pixel error in linear space (NaN on background); ``|result - reference|`` by default."""
    ref = _as_image(reference, "reference")
    res = _as_image(result, "result")
    if res.shape != ref.shape:
        raise UsageError(f"result shape {res.shape} differs from the reference's {ref.shape}")
    d = res - ref
    return d if signed else np.abs(d)
