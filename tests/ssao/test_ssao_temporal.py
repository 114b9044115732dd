"""SSAO/Post/Temporal and GTAO's spatio-temporal noise, through the real executor.

The accumulation must be what its header says: on a still camera the mean of
the frames it has seen (while under the cap), restarted on a new graph's first
frame and on a cut, history kept across a small move wherever last frame saw
the same surface and dropped where it did not (a disocclusion, the screen's
edge), and robust to a history of NaN, Inf or out-of-range values.
"""
from __future__ import annotations

import numpy as np
import pytest

SIZE = (160, 120)
PLAIN = "SSAO/GBuffer,SSAO/GTAO,SSAO/Post/NoFilter"
TEMPORAL = "SSAO/GBuffer,SSAO/GTAO,SSAO/Post/Temporal,SSAO/Post/NoFilter"
ACCUM = "SSAO/Post/Temporal:accum"
HISTORY = "SSAO/Post/Temporal:history"
DEPTH = "SSAO/GBuffer:mrt"


def _graph(res, chain: str, noise: float = 1.0, keep: tuple[str, ...] = (), **params):
    g = res.compile(chain, SIZE, timing="off", keep=list(keep))
    g.set_param("cSampleInScreenspace", 0.0)
    g.set_param("cSampleLengthWorldSpace", 1.0)
    g.set_param("cSequence", 1.0)
    g.set_param("cTemporalNoise", noise)
    for k, v in params.items():
        g.set_param(k, v)
    return g


def _ao(frame) -> np.ndarray:
    return frame.image[..., 0].copy()


def test_temporal_noise_off_is_the_same_picture_every_frame(res, cornell):
    with _graph(res, PLAIN, noise=0.0) as g:
        frames = [_ao(g.render(cornell)) for _ in range(3)]
    assert np.array_equal(frames[0], frames[1]) and np.array_equal(frames[0], frames[2])


@pytest.mark.parametrize("sequence", [0.0, 1.0])
def test_temporal_noise_starts_at_the_still_picture_and_then_moves(res, cornell, sequence):
    with _graph(res, PLAIN, noise=0.0, cSequence=sequence) as g:
        still = _ao(g.render(cornell))
    with _graph(res, PLAIN, noise=1.0, cSequence=sequence) as g:
        frames = [_ao(g.render(cornell)) for _ in range(3)]
    # frame 0 is today's picture, bit for bit: goldens do not move
    assert np.array_equal(frames[0], still)
    geo = still < 0.999
    for f in frames[1:]:
        assert np.mean(np.abs(f - still)[geo]) > 1e-3
    assert np.mean(np.abs(frames[2] - frames[1])[geo]) > 1e-3


def test_tile_noise_cycles_through_sixteen_frames(res, cornell):
    with _graph(res, PLAIN, cSequence=0.0) as g:
        frames = [_ao(g.render(cornell)) for _ in range(17)]
    assert np.array_equal(frames[16], frames[0])
    assert all(not np.array_equal(frames[k], frames[0]) for k in range(1, 16))


def test_the_frame_index_reaches_a_variant_set_param_swaps_in(res, cornell):
    # cSliceCount is compiled in (a program variant per value): the logic's
    # cFrameIndex must follow the pass to the new program
    with _graph(res, PLAIN) as g:
        g.render(cornell)
        g.render(cornell)
        g.set_param("cSliceCount", 1.0)
        swapped = [_ao(g.render(cornell)) for _ in range(3)]
    with _graph(res, PLAIN, cSliceCount=1.0) as g:
        fresh = [_ao(g.render(cornell)) for _ in range(5)]
    for k in range(3):
        assert np.array_equal(swapped[k], fresh[k + 2])
    assert not np.array_equal(swapped[1], swapped[0])


def test_still_camera_accumulates_the_mean_of_its_frames(res, cornell):
    n = 6
    with _graph(res, PLAIN) as g:
        singles = [_ao(g.render(cornell)) for _ in range(n)]
    with _graph(res, TEMPORAL, keep=(ACCUM,)) as g:
        for k in range(n):
            frame = g.render(cornell)
            acc = frame.texture(ACCUM)
            mean = np.mean(singles[:k + 1], axis=0)
            assert np.max(np.abs(_ao(frame) - mean)) < 2e-5, k
            geo = acc[..., 2] > 0.0
            assert np.all(acc[..., 1][geo] == k + 1)
            # background: open, no history, no depth
            assert np.all(acc[~geo][:, :3] == [1.0, 0.0, 0.0])
    # the frames differ (so the mean is a test of the blend, not of one frame)
    geo = mean < 0.999
    assert np.mean(np.abs(singles[1] - singles[0])[geo]) > 1e-3


def test_the_cap_turns_the_mean_into_an_exponential_average(res, cornell):
    cap = 3
    with _graph(res, PLAIN) as g:
        singles = [_ao(g.render(cornell)) for _ in range(6)]
    expected = singles[0]
    for k in range(1, 6):
        expected = expected + (singles[k] - expected) / min(k + 1, cap)
    with _graph(res, TEMPORAL, keep=(ACCUM,), cMaxFrames=cap) as g:
        for _ in range(6):
            frame = g.render(cornell)
        acc = frame.texture(ACCUM)
        out = _ao(frame)
    assert np.max(np.abs(out - expected)) < 2e-5
    assert np.all(acc[..., 1][acc[..., 2] > 0.0] == cap)


def test_first_frame_and_cuts_restart_the_history(res, cornell):
    # 35 degrees: past the logic's 30-degree cut, and the box still in view (a
    # wider turn shows only background, where the check below holds vacuously)
    turned = cornell.camera.with_(target=tuple(np.add(cornell.camera.target,
                                                      _sideways(cornell.camera, 0.7))))
    with _graph(res, PLAIN) as g:
        first = _ao(g.render(cornell))
        g.render(cornell)
        g.render(cornell)
        cut_single = _ao(g.render(cornell, turned))
    with _graph(res, TEMPORAL, keep=(ACCUM,)) as g:
        f0 = g.render(cornell)
        assert np.array_equal(_ao(f0), first)
        g.render(cornell)
        g.render(cornell)
        cut = g.render(cornell, turned)           # a turn of more than 30 degrees
        listener = _listener(g, "SSAO/Post/Temporal")
        assert listener.resets == [0, 3]
        assert np.array_equal(_ao(cut), cut_single)
        acc = cut.texture(ACCUM)
        geometry = acc[..., 2] > 0.0
        assert geometry.sum() > 1000, geometry.sum()
        assert np.all(acc[..., 1][geometry] == 1.0)
    # a new graph on the same resources starts again: no history of the old one
    with _graph(res, TEMPORAL) as g:
        assert np.array_equal(_ao(g.render(cornell)), first)


@pytest.mark.parametrize("moving_cap", [None, 16.0])
def test_a_move_keeps_history_where_the_surface_was_seen_and_drops_it_elsewhere(res, cornell,
                                                                                moving_cap):
    a = cornell.camera
    b = _moved(a, 3.0)            # a fifth of the box's depth: the block uncovers wall
    k = 4
    params = {} if moving_cap is None else {"cMovingFrames": moving_cap}
    with _graph(res, TEMPORAL, keep=(ACCUM, DEPTH), **params) as g:
        for _ in range(k):
            fa = g.render(cornell, a)
        za = fa.texture(DEPTH, 2)[..., 0].copy()
        fb = g.render(cornell, b)
        zb = fb.texture(DEPTH, 2)[..., 0].copy()
        frames = fb.texture(ACCUM)[..., 1]
    seen, unseen = _classify(a, b, za, zb)
    assert seen.sum() > 2000 and unseen.sum() > 30, (seen.sum(), unseen.sum())
    # the history of every surface last frame saw: k frames and this one, up
    # to the cap where the history moved (cMovingFrames, default 4)
    expected = min(k + 1, 4.0 if moving_cap is None else moving_cap)
    assert np.mean(frames[seen] == expected) > 0.99
    # disoccluded (the wall the box uncovers) and entering from off screen: restart
    assert np.mean(frames[unseen] == 1.0) > 0.99
    # and little else restarts (silhouettes' pixels, which neither class holds)
    geo = zb > 0.0
    assert np.mean(frames[geo] == 1.0) < 0.05


@pytest.mark.parametrize("bad_ao, bad_n", [(np.nan, np.nan), (np.inf, np.inf),
                                           (-np.inf, -np.inf), (7.0, 0.5), (-1.0, 1e7)])
def test_a_broken_history_restarts_the_pixel(res, cornell, bad_ao, bad_n):
    with _graph(res, PLAIN) as g:
        singles = [_ao(g.render(cornell)) for _ in range(2)]
    w, h = SIZE
    # in the images' row order (top first): the left half's AO broken, and
    # the frame counts of the top quarter
    broken_ao = np.zeros((h, w), bool)
    broken_ao[:, : w // 2] = True
    broken_n = np.zeros((h, w), bool)
    broken_n[: h // 4, :] = True
    with _graph(res, TEMPORAL, keep=(ACCUM,)) as g:
        g.render(cornell)
        tex = g.executor.segment_texture(g.plan.texture(HISTORY).surfaces[0].segments[-1])
        hist = np.frombuffer(tex.read(), np.float32).reshape(h, w, 4).copy()
        hist[broken_ao[::-1], 0] = bad_ao        # the texture's rows: bottom first
        hist[broken_n[::-1], 1] = bad_n
        tex.write(hist.astype(np.float32).tobytes())
        frame = g.render(cornell)
        out = _ao(frame)
        acc = frame.texture(ACCUM)
    assert np.all(np.isfinite(acc)) and np.all((out >= 0.0) & (out <= 1.0))
    geo = acc[..., 2] > 0.0
    broken = broken_ao | broken_n
    restarted = geo & broken & ~_grow(~broken)     # all four bilinear taps broken
    assert restarted.sum() > 1000
    assert np.max(np.abs(out[restarted] - singles[1][restarted])) < 2e-5
    assert np.all(acc[..., 1][restarted] == 1.0)
    kept = geo & ~_grow(broken)
    assert kept.sum() > 1000
    assert np.max(np.abs(out[kept] - 0.5 * (singles[0][kept] + singles[1][kept]))) < 2e-5
    assert np.all(acc[..., 1][kept] == 2.0)


# -- helpers ----------------------------------------------------------------

def _listener(g, compositor: str):
    run = g.executor.before_pass.__self__
    return run.listeners[compositor][1]


def _sideways(camera, amount: float) -> np.ndarray:
    r, _, b = camera.basis()
    dist = float(np.linalg.norm(np.subtract(camera.target, camera.position)))
    return r * amount * dist


def _moved(camera, shift: float):
    """The camera translated sideways by ``shift`` world units, same orientation."""
    r, _, _ = camera.basis()
    return camera.with_(position=tuple(np.add(camera.position, r * shift)),
                        target=tuple(np.add(camera.target, r * shift)))


def _grow(mask: np.ndarray) -> np.ndarray:
    out = mask.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            out |= np.roll(np.roll(mask, dy, 0), dx, 1)
    return out


def _classify(a, b, za: np.ndarray, zb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pixels of frame b whose surface frame a saw (well inside a surface) and
    pixels it did not (hidden behind something nearer, or off screen)."""
    w, h = SIZE
    geo = zb > 0.0
    rays = b.view_rays(w, h)
    pb = rays * zb[..., None]
    world = np.einsum("ij,hwj->hwi", np.linalg.inv(b.view_matrix()),
                      np.concatenate([pb, np.ones((h, w, 1))], axis=-1))
    pa = np.einsum("ij,hwj->hwi", a.view_matrix(), world)[..., :3]
    za_expected = np.where(geo, -pa[..., 2], 1.0)
    tan_y = np.tan(np.radians(a.fovy) / 2.0)
    tan_x = tan_y * w / h
    col = (pa[..., 0] / za_expected / tan_x + 1.0) * 0.5 * w - 0.5
    row = (1.0 - pa[..., 1] / za_expected / tan_y) * 0.5 * h - 0.5
    ci, ri = np.rint(col).astype(int), np.rint(row).astype(int)
    onscreen = (ci >= 1) & (ci < w - 1) & (ri >= 1) & (ri < h - 1)
    off = geo & ((col < -2.0) | (col > w + 1.0) | (row < -2.0) | (row > h + 1.0))
    same = np.zeros((h, w), bool)
    nearer = np.zeros((h, w), bool)
    ok = geo & onscreen
    ys, xs = np.nonzero(ok)
    all_same = np.ones(len(ys), bool)
    all_nearer = np.ones(len(ys), bool)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            zt = za[ri[ys, xs] + dy, ci[ys, xs] + dx]
            ze = za_expected[ys, xs]
            all_same &= np.abs(zt - ze) < 0.02 * ze
            all_nearer &= (zt > 0.0) & (zt < 0.8 * ze)
    same[ys, xs] = all_same
    nearer[ys, xs] = all_nearer
    # also away from b's own depth edges (the plane test's 1% of depth)
    flat = np.ones((h, w), bool)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            zn = np.roll(np.roll(zb, dy, 0), dx, 1)
            flat &= np.abs(zn - zb) < 0.05 * np.maximum(zb, 1e-6)
    return same & flat, (nearer & flat) | (off & flat)
