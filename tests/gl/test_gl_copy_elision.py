"""Copy elision through the executor: the temporal chains' copy of their
accumulation into the history left out and the two textures swapped at frame
end (compositor/graph/elide.py, Executor._swapped_records) must give every
frame bit for bit the picture of the copying path (COMPOSITOR_COPY_ELISION=0):
a still camera and a moving one, the first frame, a rebuild and a resize, two
graphs alive at once; and OGRE's Motion Blur, whose copy declares nothing,
runs its copy as before."""
from __future__ import annotations

import numpy as np
import pytest

from compositor.api import Resources
from compositor.resource_groups import ResourceConfig
from shared_paths import SHARED

SIZE = (96, 72)
SEPARABLE = "SSAO/GTAO/Temporal/EdgeAwareFilter/Separable/RatioOfSums"
RATIO = "SSAO/GTAO/Temporal/EdgeAwareFilter/RatioOfSums"
PLAIN = "SSAO/GBuffer,SSAO/GTAO,SSAO/Post/Temporal,SSAO/Post/EdgeAwareFilter"
CHAINS = [SEPARABLE, RATIO, PLAIN]
COPIES = {SEPARABLE: "SSAO/Post/Temporal/RatioOfSums:history#0",
          RATIO: "SSAO/Post/Temporal/RatioOfSums:history#0",
          PLAIN: "SSAO/Post/Temporal:history#0"}
#: GTAO's spatio-temporal noise on for the plain chain, as README's command
PLAIN_PARAMS = {"cSequence": 1.0, "cTemporalNoise": 1.0}


@pytest.fixture(scope="module")
def res(glctx):
    r = Resources.from_cfg(context=glctx)
    yield r
    r.release()


@pytest.fixture(scope="module")
def cornell():
    from compositor.scene.presets import load_sample

    return load_sample("cornell")


def _cameras(scene, n: int, moving: bool):
    cam = scene.camera
    if not moving:
        return [cam] * n
    r, _, _ = cam.basis()
    # a slow sideways drift and a turn: the history is read between texels
    return [cam.with_(position=tuple(np.add(cam.position, r * 0.03 * k)),
                      target=tuple(np.add(cam.target, r * 0.01 * k))) for k in range(n)]


def _params(chain):
    return PLAIN_PARAMS if chain == PLAIN else {}


def _frames(res, monkeypatch, chain, scene, cameras, elide: bool, *, resize_at: int = -1,
            rebuild_at: int = -1):
    monkeypatch.setenv("COMPOSITOR_COPY_ELISION", "1" if elide else "0")
    out, names = [], []
    with res.compile(chain, SIZE, timing="off") as g:
        for k, v in _params(chain).items():
            g.set_param(k, v)
        for i, cam in enumerate(cameras):
            if i == resize_at:
                g.resize((SIZE[0] // 2 + 3, SIZE[1] // 2 + 1))
            if i == rebuild_at:
                g.rebuild()
            f = g.render(scene, cam)
            out.append(f.image.copy())
            names.append(set(f.stats["passes"]))
        swaps = len(g.plan.swaps)
    return out, names, swaps


@pytest.mark.parametrize("moving", [False, True], ids=["still", "moving"])
@pytest.mark.parametrize("chain", CHAINS)
def test_every_frame_is_the_copying_paths_bit_for_bit(res, cornell, monkeypatch, chain, moving):
    cams = _cameras(cornell, 6, moving)
    on, on_names, swaps = _frames(res, monkeypatch, chain, cornell, cams, True)
    off, off_names, no_swaps = _frames(res, monkeypatch, chain, cornell, cams, False)
    assert (swaps, no_swaps) == (1, 0)
    copy = COPIES[chain]
    assert all(not any(n.startswith(copy) for n in names) for names in on_names)
    assert all(any(n.startswith(copy) for n in names) for names in off_names)
    for k, (a, b) in enumerate(zip(on, off)):
        assert np.array_equal(a, b), (chain, moving, k, float(np.max(np.abs(a - b))))
    # the history matters: later frames are not the first one again
    assert np.max(np.abs(on[-1] - on[0])) > 1e-3


@pytest.mark.parametrize("timing", ["fenced", "query"])
def test_timed_frames_time_each_parity_and_list_no_copy(res, cornell, monkeypatch, timing):
    # each parity's records have their own timer slots: every frame's stats
    # name the passes that ran, the copy not among them
    monkeypatch.setenv("COMPOSITOR_COPY_ELISION", "1")
    with res.compile(SEPARABLE, SIZE, timing=timing) as g:
        live = {p.name for p in g.plan.live_passes}
        for _ in range(3):
            stats = g.render(cornell).stats
            assert set(stats["passes"]) == live
            assert not any(n.startswith(COPIES[SEPARABLE]) for n in stats["passes"])
            assert any(c["name"].startswith(COPIES[SEPARABLE])
                       and "swapped at frame end" in c["reason"] for c in stats["culled"])


def test_the_swapped_textures_read_back_as_the_copying_paths(res, cornell, monkeypatch):
    # after a frame both hold this frame's accumulation (the copy's result),
    # though the copy never ran: each is read from the texture it has now
    cams = _cameras(cornell, 4, True)
    got = {}
    for elide in (True, False):
        monkeypatch.setenv("COMPOSITOR_COPY_ELISION", "1" if elide else "0")
        with res.compile(PLAIN, SIZE, timing="off") as g:
            for k, v in PLAIN_PARAMS.items():
                g.set_param(k, v)
            assert bool(g.plan.swaps) == elide
            frames = []
            for cam in cams:
                f = g.render(cornell, cam)
                frames.append([f.texture(t).copy() for t in
                               ("SSAO/Post/Temporal:accum", "SSAO/Post/Temporal:history")])
            got[elide] = frames
    for k, (on, off) in enumerate(zip(got[True], got[False])):
        assert np.array_equal(on[0], off[0]) and np.array_equal(on[1], off[1]), k
        assert np.array_equal(on[0], on[1]), k


@pytest.mark.parametrize("at", ["resize", "rebuild"])
def test_a_rebuild_or_resize_midway_is_the_copying_paths_too(res, cornell, monkeypatch, at):
    cams = _cameras(cornell, 6, True)
    kw = {"resize_at": 3} if at == "resize" else {"rebuild_at": 3}
    on, _, _ = _frames(res, monkeypatch, SEPARABLE, cornell, cams, True, **kw)
    off, _, _ = _frames(res, monkeypatch, SEPARABLE, cornell, cams, False, **kw)
    for k, (a, b) in enumerate(zip(on, off)):
        assert a.shape == b.shape and np.array_equal(a, b), (at, k)


def test_two_graphs_alive_at_once_keep_their_own_histories(res, cornell, monkeypatch):
    # one pool and one program cache for both: interleaved frames must not
    # hand one graph's textures, or its odd frames' records, to the other
    cams = _cameras(cornell, 5, True)
    alone = {c: _frames(res, monkeypatch, c, cornell, cams, False)[0] for c in (SEPARABLE, PLAIN)}
    monkeypatch.setenv("COMPOSITOR_COPY_ELISION", "1")
    with res.compile(SEPARABLE, SIZE, timing="off") as a, \
            res.compile(PLAIN, SIZE, timing="off") as b:
        for k, v in PLAIN_PARAMS.items():
            b.set_param(k, v)
        assert a.plan.swaps and b.plan.swaps
        for i, cam in enumerate(cams):
            fa = a.render(cornell, cam).image.copy()
            fb = b.render(cornell, cam).image.copy()
            assert np.array_equal(fa, alone[SEPARABLE][i]), i
            assert np.array_equal(fb, alone[PLAIN][i]), i


# -- OGRE's Motion Blur: its Copyback declares nothing ------------------------

#: OGRE's Motion Blur compositor (Examples.compositor of OGRE 1.12, not in
#: ../shared), as OGRE writes it, on ../shared's MotionBlur.material
_MOTION_BLUR = """
compositor "Motion Blur"
{
    technique
    {
        texture scene target_width target_height PF_R8G8B8
        texture sum target_width target_height PF_R8G8B8
        texture temp target_width target_height PF_R8G8B8

        target scene
        {
            input previous
        }
        target sum
        {
            input previous
            only_initial on
        }
        target temp
        {
            input none
            pass render_quad
            {
                material Ogre/Compositor/Combine
                input 0 scene
                input 1 sum
            }
        }
        target sum
        {
            input none
            pass render_quad
            {
                material Ogre/Compositor/Copyback
                input 0 temp
            }
        }
        target_output
        {
            input none
            pass render_quad
            {
                material Ogre/Compositor/MotionBlur
                input 0 sum
            }
        }
    }
}
"""


def test_ogres_motion_blur_still_copies_back(glctx, tmp_path, monkeypatch):
    media = SHARED / "ogre-media"
    if not media.is_dir():
        pytest.skip(f"OGRE's media is not at {media} (../shared is absent)")
    from ogre_scene import ogre_scene

    (tmp_path / "MotionBlurTest.compositor").write_text(_MOTION_BLUR)
    cfg = ResourceConfig.parse(media / "resources.cfg")
    cfg.groups["General"].add_location("FileSystem", tmp_path)
    scene = ogre_scene()
    r, _, _ = scene.camera.basis()
    cams = [scene.camera.with_(position=tuple(np.add(scene.camera.position, r * 0.5 * k)))
            for k in range(4)]
    images = {}
    for elide in (True, False):
        monkeypatch.setenv("COMPOSITOR_COPY_ELISION", "1" if elide else "0")
        res = Resources(cfg, context=glctx)
        try:
            with res.compile(["Motion Blur"], (160, 120), timing="off") as g:
                copy = next(p for p in g.plan.passes if "Copyback" in p.label)
                assert not copy.culled and not copy.elided and g.plan.swaps == []
                images[elide] = [g.render(scene, c).image.copy() for c in cams]
        finally:
            res.release()
    for a, b in zip(images[True], images[False]):
        assert np.array_equal(a, b)
    # it blurs: a moved frame is not the sharp scene of that frame
    assert np.max(np.abs(images[True][-1] - images[True][0])) > 1e-2
