"""Temporally upsampled half-resolution GTAO through the executor
(materials/SSAO/HalfResTemporal.*, shaders/SSAO/SSAOHalfPhase.glsl and
HalfResTemporalFP.glsl): the half-resolution pass evaluates, at frame f, the
full-resolution pixel (2x + i, 2y + j) of every block, (i, j) the frame's
phase; the full-resolution pass gives each pixel its own samples on its
phase's frames and starts pixels without history from an upsample.

What must hold: the phase visits every pixel of a block once in 4 frames;
the half-resolution texel is full-resolution GTAO's value at the pixel it
stands for, with the slices of that pixel's k-th sample (full-resolution
frame k); a still camera's accumulation is the ratio of each pixel's own
samples' sums; the first frame is the upsample (finite, in [0, 1], a convex
combination of the low samples around); broken histories, background and
extreme radii stay finite and in range."""
from __future__ import annotations

import numpy as np
import pytest

SIZE = (160, 120)
CHAIN = "SSAO/GTAO/HalfRes/Temporal/RatioOfSums"
FILL = "SSAO/GTAO/HalfRes/Temporal/Fill/RatioOfSums"
CHAINS = (CHAIN, FILL, "SSAO/GTAO/HalfRes/Temporal/EdgeAwareFilter/RatioOfSums",
          "SSAO/GTAO/HalfRes/Temporal/EdgeAwareFilter/Separable/RatioOfSums")
HALF = "SSAO/GTAO/HalfRes/Phased:occlusionHalf"
ACCUM = "SSAO/Post/Temporal/HalfRes/RatioOfSums:accum"
HISTORY = "SSAO/Post/Temporal/HalfRes/RatioOfSums:history"
#: full-resolution GTAO with the same settings (1 x 8, R2, turned per frame)
FULL = "SSAO/GBuffer,SSAO/GTAO,SSAO/Post/NoFilter"
FULL_OPEN = ("SSAO/GBuffer,SSAO/GTAO/OpenWeight/Temporal,"
             "SSAO/Post/EdgeAwareFilter/Temporal/RatioOfSums")
FULL_OPEN_TEX = "SSAO/GTAO/OpenWeight/Temporal:occlusionOpen"
SETTINGS = {"cSampleInScreenspace": 0.0, "cSampleLengthWorldSpace": 1.0, "cSliceCount": 1.0,
            "cSequence": 1.0, "cTemporalNoise": 1.0}
#: the phase order of SSAOHalfPhase.glsl, (i, j) in GL's pixels (y up)
PHASES = [(0, 0), (1, 1), (1, 0), (0, 1)]
#: float32 throughout, the same arithmetic: only the last bits may differ
EXACT = 2e-5
#: the full-resolution open weight's PF_FLOAT16_GR texture (the ratio and its weight)
HALF_FLOAT = 2e-3


def _frames(res, chain, n, scene, keep=(), size=SIZE, cameras=None, **params):
    """``n`` frames of ``chain`` with SETTINGS and ``params`` set (a value
    None leaves that setting out)."""
    with res.compile(chain, size, timing="off", keep=list(keep)) as g:
        for k, v in {**SETTINGS, **params}.items():
            if v is not None:
                g.set_param(k, v)
        out = []
        for i in range(n):
            f = g.render(scene) if cameras is None else g.render(scene, cameras[i])
            # rows bottom first, as GL's pixels: (i, j) read directly
            out.append((f.image[::-1, :, 0].copy(), [f.texture(t)[::-1].copy() for t in keep]))
        return out


@pytest.mark.parametrize("chain", CHAINS)
def test_the_chains_resolve(res, chain):
    plan = res.plan(chain, SIZE)
    live = [p.name for p in plan.live_passes]
    for name in (HALF, ACCUM):
        assert any(n.startswith(name + "#") for n in live), (name, live)
    # the history's copy (SSAO/Post/Temporal's Copy material) is a swap
    assert [(w.source.name, w.history.name) for w in plan.swaps] == [(ACCUM, HISTORY)]
    # the half-resolution target is a quarter of the pixels
    t = plan.texture(HALF)
    w, h = t.width, t.height
    assert (w, h) == (SIZE[0] // 2, SIZE[1] // 2)


def test_the_phase_visits_every_pixel_of_a_block_once_in_four_frames(res, cornell):
    frames = _frames(res, CHAIN, 5, cornell, keep=(ACCUM,))
    acc = [f[1][0] for f in frames]
    geo = acc[0][..., 2] > 0.0
    assert geo.mean() > 0.3
    h, w = geo.shape
    ys, xs = np.mgrid[0:h, 0:w]
    seen = np.zeros((h, w), int)
    for k in range(5):
        n_prev = acc[k - 1][..., 1] if k else np.zeros((h, w))
        took = geo & (acc[k][..., 1] > n_prev + 0.5)
        i, j = PHASES[k % 4]
        phase = (xs % 2 == i) & (ys % 2 == j)
        # exactly the phase's pixels took a sample, each one
        assert np.array_equal(took, geo & phase), k
        # and the others kept their count
        assert np.array_equal(acc[k][..., 1][geo & ~phase], n_prev[geo & ~phase]), k
        if k < 4:
            seen += took
    assert np.all(seen[geo] == 1)


def test_a_half_resolution_texel_is_full_resolution_gtao_at_its_pixel(res, cornell):
    n = 8
    half = [f[1][0] for f in _frames(res, CHAIN, n, cornell, keep=(HALF,))]
    full = [f[0] for f in _frames(res, FULL, 2, cornell)]
    # the sample index advances the slices: frames 0 and 4 differ
    assert np.mean(np.abs(half[4][..., 0] - half[0][..., 0])) > 1e-3
    for f in range(n):
        i, j = PHASES[f % 4]
        ref = full[f // 4][j::2, i::2]
        got = half[f][..., 0]
        assert np.mean(ref < 0.99) > 0.05
        # every texel, background (the mask follows the phase) and open ones too
        assert np.max(np.abs(got - ref)) < EXACT, f


def test_a_still_camera_converges_to_each_pixels_own_samples(res, cornell):
    k = 3
    n = 4 * k
    acc = _frames(res, CHAIN, n, cornell, keep=(ACCUM,))[-1][1][0]
    singles = _frames(res, FULL_OPEN, k, cornell, keep=(FULL_OPEN_TEX,))
    a = np.array([s[1][0][..., 0] for s in singles], dtype=np.float64)
    w = np.array([s[1][0][..., 1] for s in singles], dtype=np.float64)
    geo = acc[..., 2] > 0.0
    # every pixel has its k own samples, and no upsample left in it
    assert np.all(acc[..., 1][geo] == k)
    ratio = np.sum(w * a, axis=0) / np.sum(w, axis=0)
    assert np.max(np.abs(acc[..., 0] - ratio)[geo]) < HALF_FLOAT
    assert np.mean(np.abs(acc[..., 0] - ratio)[geo]) < 1e-4
    # the plain mean without the weighting, against float32 GTAO: exact
    plain = _frames(res, CHAIN, n, cornell, keep=(ACCUM,), cRatioOfSums=0.0)[-1][1][0]
    full = np.array([f[0] for f in _frames(res, FULL, k, cornell)], dtype=np.float64)
    assert np.max(np.abs(plain[..., 0] - full.mean(axis=0))[geo]) < EXACT


def test_the_upsample_weight_is_replaced_by_the_pixels_own_samples(res, cornell):
    w0 = 1.0
    acc = [f[1][0] for f in _frames(res, CHAIN, 8, cornell, keep=(ACCUM,), cRatioOfSums=0.0,
                                    cPriorWeight=w0)]
    full = [f[0] for f in _frames(res, FULL, 2, cornell)]
    geo = acc[0][..., 2] > 0.0
    # the prior counts as w0 samples: N = w0 + own samples
    assert np.all(acc[7][..., 1][geo] == w0 + 2)
    # pixels of phase 0 took their samples on frames 0 and 4, on their first
    # frame's upsample (their own sample: the upsample's only tap): the mean
    i, j = PHASES[0]
    got = acc[7][j::2, i::2, 0]
    ref = 0.5 * (full[0] + full[1])[j::2, i::2]
    g = geo[j::2, i::2]
    # (w0 a_0 + a_0 + a_1) / (w0 + 2): a_0's weight grows by the prior's
    expect = (w0 * full[0][j::2, i::2] + full[0][j::2, i::2] + full[1][j::2, i::2]) / (w0 + 2)
    assert np.max(np.abs(got - expect)[g]) < EXACT
    assert np.mean(np.abs(got - ref)[g]) > 1e-4


def test_the_first_frame_is_the_upsample(res, cornell):
    img, (acc, half) = _frames(res, CHAIN, 1, cornell, keep=(ACCUM, HALF))[0]
    assert np.all(np.isfinite(img)) and img.min() >= 0.0 and img.max() <= 1.0
    geo = acc[..., 2] > 0.0
    h, w = geo.shape
    ys, xs = np.mgrid[0:h, 0:w]
    own = (xs % 2 == 0) & (ys % 2 == 0)
    # phase (0, 0)'s pixels: their own sample; the others: the upsample only
    assert np.all(acc[..., 1][geo & own] == 1.0)
    assert np.all(acc[..., 1][geo & ~own] == 0.0)
    assert np.max(np.abs(img - np.repeat(np.repeat(half[..., 0], 2, 0), 2, 1))[geo & own]) \
        < 1e-6
    # a ratio of weighted sums of the 2x2 low samples around: within their range
    lo = half[..., 0]
    pad = np.pad(lo, 1, mode="edge")
    # low samples t = floor(p / 2) and t + 1 (phase 0: low sample t sits at 2t)
    tx, ty = xs // 2, ys // 2
    taps = np.stack([pad[ty + 1 + dy, tx + 1 + dx] for dy in (0, 1) for dx in (0, 1)])
    inside = geo & ~own & (xs < w - 2) & (ys < h - 2)
    a = img[inside]
    assert np.all(a >= taps.min(axis=0)[inside] - 1e-6)
    assert np.all(a <= taps.max(axis=0)[inside] + 1e-6)
    # not the nearest sample's copy: the taps of a block's other pixels mix
    assert np.mean(np.abs(img - np.repeat(np.repeat(lo, 2, 0), 2, 1))[inside]) > 1e-3


def test_background_is_open_and_never_a_history(res, cornell):
    _, (acc,) = _frames(res, CHAIN, 3, cornell, keep=(ACCUM,))[-1]
    img = _frames(res, CHAIN, 3, cornell)[-1][0]
    bg = acc[..., 2] == 0.0
    assert bg.sum() > 100
    assert np.all(img[bg] == 1.0) and np.all(acc[..., 1][bg] == 0.0)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, 7.0, -1.0])
def test_a_broken_history_restarts_the_pixel_from_the_upsample(res, cornell, bad):
    w, h = SIZE
    with res.compile(CHAIN, SIZE, timing="off", keep=[ACCUM]) as g:
        for k, v in SETTINGS.items():
            g.set_param(k, v)
        for _ in range(5):
            g.render(cornell)
        tex = g.executor.segment_texture(g.plan.texture(HISTORY).surfaces[0].segments[-1])
        hist = np.frombuffer(tex.read(), np.float32).reshape(h, w, 4).copy()
        hist[:, : w // 2, 0] = bad       # the texture's rows are bottom first, as here
        hist[:, : w // 2, 1] = bad
        tex.write(hist.astype(np.float32).tobytes())
        frame = g.render(cornell)
        out = frame.image[::-1, :, 0]
        acc = frame.texture(ACCUM)[::-1]
    assert np.all(np.isfinite(acc)) and out.min() >= 0.0 and out.max() <= 1.0
    geo = acc[..., 2] > 0.0
    left = geo.copy()
    left[:, w // 2 - 2:] = False
    right = geo.copy()
    right[:, : w // 2 + 2] = False
    # frame 5 is phase 1's: on the broken side, its pixels restart with their
    # own sample, the rest from the upsample; the other side keeps counting
    ys, xs = np.mgrid[0:h, 0:w]
    i, j = PHASES[1]
    own = (xs % 2 == i) & (ys % 2 == j)
    assert np.all(acc[..., 1][left & own] == 1.0)
    assert np.all(acc[..., 1][left & ~own] == 0.0)
    # the intact side: phase 0 took frames 0 and 4, phase 1 frames 1 and 5,
    # phases 2 and 3 one frame each
    for phase, count in zip(PHASES, (2.0, 2.0, 1.0, 1.0)):
        mine = right & (xs % 2 == phase[0]) & (ys % 2 == phase[1])
        assert np.all(acc[..., 1][mine] == count), phase


@pytest.mark.parametrize("chain", CHAINS)
def test_extremes_stay_finite_and_in_range(res, cornell, chain):
    for r in (1e-4, 1.0, 1e4):
        for img, _ in _frames(res, chain, 5, cornell, cSampleLengthWorldSpace=r):
            assert np.all(np.isfinite(img)) and img.min() >= 0.0 and img.max() <= 1.0, r


def test_an_odd_size_stays_in_range_and_samples_every_whole_block(res, cornell):
    size = (161, 121)
    frames = _frames(res, CHAIN, 5, cornell, keep=(ACCUM,), size=size)
    for img, (acc,) in frames:
        assert np.all(np.isfinite(img)) and img.min() >= 0.0 and img.max() <= 1.0
    acc = frames[-1][1][0]
    # the 2x2 blocks inside the image: each pixel took its sample in 4 frames
    # (an odd last column or row either has blocks of the half target, or
    # keeps the upsample)
    whole = acc[:120, :160]
    geo = whole[..., 2] > 0.0
    assert geo.mean() > 0.3 and np.all(whole[..., 1][geo] >= 1.0)


def test_a_slow_orbit_keeps_the_history_and_stays_in_range(res, cornell):
    import math

    def turned(cam, deg):
        a = math.radians(deg)
        rel = np.subtract(cam.position, cam.target)
        rot = np.array([[math.cos(a), 0.0, math.sin(a)], [0.0, 1.0, 0.0],
                        [-math.sin(a), 0.0, math.cos(a)]])
        return cam.with_(position=tuple(np.add(cam.target, rot @ rel)))

    cams = [turned(cornell.camera, 0.25 * k) for k in range(9)]
    frames = _frames(res, CHAIN, 9, cornell, keep=(ACCUM,), cameras=cams)
    acc = frames[-1][1][0]
    geo = acc[..., 2] > 0.0
    # in motion the samples are capped at cMovingFrames (4); most pixels
    # kept their history through 9 frames of motion: 2 or 3 own samples,
    # read between texels of other phases' counts (a blend of 2 and 3)
    assert np.mean(acc[..., 1][geo] >= 1.5) > 0.9
    assert np.all(acc[..., 1][geo] <= 4.0)
    for img, _ in frames:
        assert np.all(np.isfinite(img)) and img.min() >= 0.0 and img.max() <= 1.0


def test_the_fill_reads_the_accumulation_and_leaves_the_resolve_out(res):
    live = [p.name for p in res.plan(FILL, SIZE).live_passes]
    assert any(n.startswith("SSAO/Post/Temporal/HalfRes/Fill:") for n in live), live
    assert not any(n.startswith("SSAO/Post/Temporal/HalfRes/RatioOfSums:occlusion")
                   for n in live), live


def _fill_expected(acc: np.ndarray, prior: float = 1.0) -> np.ndarray:
    """The fill's ratio of sums over 3x3 with tent x samples x W weights, as
    where every tap lies on the pixel's plane (plane weight 1)."""
    a, n, w = acc[..., 0], acc[..., 1], acc[..., 3]
    c = np.where(n >= 1.0, n, prior) * w
    num = np.zeros_like(a, dtype=np.float64)
    den = np.zeros_like(a, dtype=np.float64)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            k = (2 - abs(dx)) * (2 - abs(dy))
            cs = np.roll(np.roll(c, -dy, 0), -dx, 1)
            as_ = np.roll(np.roll(a, -dy, 0), -dx, 1)
            num += k * cs * as_
            den += k * cs
    return num / den


def test_the_fill_is_the_sample_weighted_ratio_of_its_taps_sums(res, cornell):
    frames = _frames(res, FILL, 6, cornell, keep=(ACCUM,))
    for img, (acc,) in frames:
        assert np.all(np.isfinite(img)) and img.min() >= 0.0 and img.max() <= 1.0
        geo = acc[..., 2] > 0.0
        assert np.all(img[~geo] == 1.0)
    img, (acc,) = frames[-1]
    z = acc[..., 2].astype(np.float64)
    geo = z > 0.0
    # windows of one plane: every tap's depth within 1e-4 z of the
    # neighbours' linear prediction (the plane weight is then > 0.9999)
    flat = geo.copy()
    for dy, dx in ((0, 1), (1, 0), (1, 1), (1, -1)):
        ahead = np.roll(np.roll(z, -dy, 0), -dx, 1)
        behind = np.roll(np.roll(z, dy, 0), dx, 1)
        flat &= np.abs(ahead + behind - 2.0 * z) < 1e-5 * z
    ring = np.ones_like(geo)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            ring &= np.roll(np.roll(flat, dy, 0), dx, 1)
    ring[:2], ring[-2:], ring[:, :2], ring[:, -2:] = False, False, False, False
    assert ring.sum() > 500
    expect = _fill_expected(acc)
    assert np.max(np.abs(img - expect)[ring]) < 1e-3
    # and it filters: not the accumulation itself
    assert np.mean(np.abs(img - acc[..., 0])[ring]) > 1e-3


def test_a_large_centre_weight_shows_the_accumulation(res, cornell):
    img, (acc,) = _frames(res, FILL, 5, cornell, keep=(ACCUM,), cFillCentre=1e6)[-1]
    geo = acc[..., 2] > 0.0
    assert np.max(np.abs(img - acc[..., 0])[geo]) < 1e-4


# The visibility bitmask phased alike (SSAO/VisibilityBitmask/HalfRes/Phased).
VB_FILL = "SSAO/VisibilityBitmask/HalfRes/Temporal/Fill/RatioOfSums"
VB_HALF = "SSAO/VisibilityBitmask/HalfRes/Phased:occlusionHalf"
VB_ACCUM = "SSAO/Post/Temporal/HalfRes/Bitmask/RatioOfSums:accum"
VB_HISTORY = "SSAO/Post/Temporal/HalfRes/Bitmask/RatioOfSums:history"
VB_FULL = "SSAO/GBuffer,SSAO/VisibilityBitmask,SSAO/Post/NoFilter"


def test_the_bitmask_chain_resolves_with_its_own_history(res):
    plan = res.plan(VB_FILL, SIZE)
    live = [p.name for p in plan.live_passes]
    for name in (VB_HALF, VB_ACCUM):
        assert any(n.startswith(name + "#") for n in live), (name, live)
    assert not any(n.startswith("SSAO/GTAO") for n in live)
    assert [(w.source.name, w.history.name) for w in plan.swaps] == [(VB_ACCUM, VB_HISTORY)]


def test_a_half_resolution_texel_is_the_full_resolution_bitmask_at_its_pixel(res, cornell):
    """Each pixel's first sample (frames 0-3, one phase each) is the
    full-resolution bitmask's frame 0 there (its material has no temporal
    noise, so only the first sample has a full-resolution twin); the second
    (frames 4-7) turns its slice."""
    half = [f[1][0] for f in _frames(res, VB_FILL, 8, cornell, keep=(VB_HALF,))]
    (full, _), = _frames(res, VB_FULL, 1, cornell,
                         **{"cTemporalNoise": None})
    assert np.mean(np.abs(half[4][..., 0] - half[0][..., 0])) > 1e-3
    for f in range(4):
        i, j = PHASES[f]
        ref = full[j::2, i::2]
        assert np.mean(ref < 0.99) > 0.05
        assert np.max(np.abs(half[f][..., 0] - ref)) < EXACT, f


def test_the_bitmask_writes_the_open_weight_gtao_writes(res, cornell):
    """Its .g is the slices' open visibility, a function of the normal and
    the slice alone: GTAO's on the same pixels and slices, so the ratio-of-sums
    pass weighs the two techniques' frames alike."""
    vb = [f[1][0] for f in _frames(res, VB_FILL, 4, cornell, keep=(VB_HALF,))]
    gtao = [f[1][0] for f in _frames(res, FILL, 4, cornell, keep=(HALF,))]
    for a, b in zip(vb, gtao):
        geo = ~((b[..., 0] == 1.0) & (b[..., 1] == 1.0))  # background writes (1, 1)
        assert geo.mean() > 0.3
        assert np.all(a[..., 1][geo] > 0.0)
        assert np.max(np.abs(a[..., 1] - b[..., 1])) < EXACT


def test_the_bitmask_chain_stays_finite_and_in_range(res, cornell):
    for r in (1e-4, 1.0, 1e4):
        for img, _ in _frames(res, VB_FILL, 5, cornell, cSampleLengthWorldSpace=r):
            assert np.all(np.isfinite(img)) and img.min() >= 0.0 and img.max() <= 1.0, r
