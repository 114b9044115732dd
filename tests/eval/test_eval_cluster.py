"""evaluate, stability and tiled references on a real Dask LocalCluster of 2 worker
processes give what the in-process run gives, bit for bit, also when a worker is
killed mid-run. Scenes are tiny: the machine has 2 cores shared with others."""
from __future__ import annotations

import json
import os
import signal
import threading
import time

import numpy as np
import pytest

distributed = pytest.importorskip("distributed", reason="the 'dask' extra is not installed")

from compositor.cli import main  # noqa: E402
from compositor.eval import worker  # noqa: E402
from compositor.eval.cache import ArrayCache  # noqa: E402
from compositor.eval.cluster import DaskRunner, InProcess  # noqa: E402
from compositor.eval.radius import RadiusSpec, bake_matching_reference  # noqa: E402
from compositor.eval.tiles import TiledBake, bake_many, bake_tiled, tile_rows  # noqa: E402
from compositor.scene.presets import load_sample  # noqa: E402

SCENE_SET = """
[[scene]]
sample = "cornell"
radii = [1.0, 2.0]

[[scene]]
sample = "nave"
screen_radius = 0.05
"""
EVAL = ["--techniques", "Crytek,HemisphereMC", "--filters", "NoFilter", "--size", "48x36",
        "--rays", "16", "--frames", "1", "--no-progress", "--tile-rows", "5"]


def _cluster():
    return distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                    dashboard_address=":0", silence_logs=40)


@pytest.fixture(scope="module")
def cluster():
    with _cluster() as c, distributed.Client(c, set_as_default=False) as client:
        yield c, client


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def _untimed(report: dict) -> dict:
    """The report without what is measured in time (the only part a run may change)."""
    def strip(d):
        return {k: v for k, v in d.items() if k not in ("gpu_ms",)}

    return {"records": [strip(r) for r in report["records"]],
            "aggregate": [strip(a) for a in report.get("aggregate", [])]}


@pytest.mark.parametrize("spec,falloff", [(RadiusSpec.world(2.0), "none"),
                                          (RadiusSpec.screen(0.05), "none"),
                                          (RadiusSpec.world(3.0), "linear")],
                         ids=["world", "screen", "world-linear"])
def test_tiled_reference_is_the_whole_image_bake(cluster, spec, falloff):
    _, client = cluster
    scene = load_sample("cornell")
    size = (53, 37)                        # bands of 5 rows: the last one is short
    whole = bake_matching_reference(scene, size, spec, 16, falloff=falloff, cache=False)
    local = bake_tiled(InProcess(), scene, size, spec, 16, rows=5, falloff=falloff,
                       cache=False)
    remote = bake_tiled(DaskRunner(client), scene, size, spec, 16, rows=5, falloff=falloff,
                        cache=False)
    assert _same(local.ao, whole.ao) and _same(remote.ao, whole.ao)
    assert remote.info["tiles"] == 8 and remote.rays_cast == whole.rays_cast
    assert np.isfinite(whole.ao).sum() > 500
    if spec.mode == "screen":
        assert remote.info["max_radius"] == whole.info["max_radius"]
        assert remote.info["min_radius"] == whole.info["min_radius"]


def test_tile_plan_covers_every_row_once():
    for size, rays, rows in (((800, 600), 256, None), ((7, 5), 1, 2), ((1600, 1200), 512, None)):
        plan = tile_rows(size, rays, rows)
        assert plan[0][0] == 0 and plan[-1][1] == size[1]
        assert all(a[1] == b[0] for a, b in zip(plan, plan[1:]))
    assert len(tile_rows((1600, 1200), 512)) == 120


def test_tiles_are_cached_as_they_come_and_a_stopped_bake_resumes(tmp_path):
    scene = load_sample("cornell")
    spec, size = RadiusSpec.world(2.0), (40, 30)
    store = ArrayCache(tmp_path)
    whole = bake_matching_reference(scene, size, spec, 8, cache=False)

    class Stop(Exception):
        pass

    class StopsAfterThree(InProcess):
        def map(self, fn, calls, *, desc, progress=False, on_done=None):
            def done(i, result):
                on_done(i, result)
                if i == 2:
                    raise Stop
            return super().map(fn, calls, desc=desc, on_done=done)

    with pytest.raises(Stop):
        bake_tiled(StopsAfterThree(), scene, size, spec, 8, rows=4, cache=store)
    again = TiledBake(scene, size, spec, 8, rows=4, cache=store)
    assert len(again.todo) == len(again.plan) - 3
    result = bake_many(InProcess(), [again])[0]
    assert _same(result.ao, whole.ao) and result.info["tiles_from_cache"] == 3
    assert not list((tmp_path / "reference-tiles").glob("*.npy"))   # dropped once whole
    # the whole image is under the in-process bake's key: either finds the other's
    cached = bake_matching_reference(scene, size, spec, 8, cache=store)
    assert cached.cached and _same(cached.ao, whole.ao)


def _scene_set(tmp_path):
    path = tmp_path / "scenes.toml"
    path.write_text(SCENE_SET, encoding="utf-8")
    return path


def test_evaluate_scene_set_on_the_cluster_is_the_in_process_report(cluster, tmp_path,
                                                                      capsys):
    c, client = cluster
    scenes = _scene_set(tmp_path)
    tune = ["--tune", "Crytek", "--tune-filter", "NoFilter", "--tune-renders", "5"]
    assert main(["evaluate", "--scenes", str(scenes), *EVAL, *tune, "--no-cache",
                 "-o", str(tmp_path / "here")]) == 0
    assert main(["evaluate", "--scenes", str(scenes), *EVAL, *tune, "--no-cache",
                 "--scheduler", c.scheduler_address, "-o", str(tmp_path / "there")]) == 0
    capsys.readouterr()
    here = json.loads((tmp_path / "here" / "report.json").read_text())
    there = json.loads((tmp_path / "there" / "report.json").read_text())
    assert _untimed(here) == _untimed(there)
    assert len(here["records"]) == 3 * 3            # 3 cases x (2 chains + the tuned one)
    assert {r["scene"] for r in here["records"]} == {"cornell", "nave"}
    def searched(report):
        return [{k: v for k, v in t["best"].items() if k != "gpu_ms"} for t in report["tune"]]

    assert searched(here) == searched(there) and len(searched(here)) == 3
    timed = {s["timed_on"] for s in there["settings"]["scenes"]}
    assert "in-process" not in timed and all(":" in t for t in timed)
    for name in ("report.md", "pareto.png", "sheet.png", "sheet-3-nave.png"):
        assert (tmp_path / "there" / name).is_file()
    # each worker made one GL context (one thread each) and one Embree scene per
    # scene it baked tiles of, however many tasks it ran
    made = client.run(worker.made)
    assert all(m["resources"] <= 1 and m["ray_scenes"] <= 2 for m in made.values())
    assert sum(m["resources"] for m in made.values()) >= 1


def test_one_scene_on_the_cluster_writes_todays_report(cluster, tmp_path, capsys):
    c, _ = cluster
    args = ["evaluate", "--sample", "cornell", *EVAL, "--no-cache"]
    assert main([*args, "-o", str(tmp_path / "a")]) == 0
    assert main([*args, "--scheduler", c.scheduler_address, "-o", str(tmp_path / "b")]) == 0
    capsys.readouterr()
    a = json.loads((tmp_path / "a" / "report.json").read_text())
    b = json.loads((tmp_path / "b" / "report.json").read_text())
    assert "aggregate" not in a and _untimed(a) == _untimed(b)
    assert a["settings"]["reference"]["key"] == b["settings"]["reference"]["key"]
    assert "timed on one Dask worker" in (tmp_path / "b" / "report.md").read_text()
    assert "Dask worker" not in (tmp_path / "a" / "report.md").read_text()


def test_sweep_and_limit_on_the_cluster_write_the_in_process_report(cluster, tmp_path,
                                                                     capsys):
    c, _ = cluster
    args = ["evaluate", "--sample", "cornell", "--sweep", "--techniques", "HemisphereMC",
            "--sweep-filter", "NoFilter", "--limit", "--limit-rays", "8",
            *[a for a in EVAL if a not in ("--techniques", "Crytek,HemisphereMC",
                                            "--filters", "NoFilter")], "--no-cache"]
    assert main([*args, "-o", str(tmp_path / "a")]) == 0
    assert main([*args, "--scheduler", c.scheduler_address, "-o", str(tmp_path / "b")]) == 0
    capsys.readouterr()
    a = json.loads((tmp_path / "a" / "report.json").read_text())
    b = json.loads((tmp_path / "b" / "report.json").read_text())
    assert _untimed(a) == _untimed(b)
    names = [r["technique"] for r in a["records"]]
    assert sum(n.startswith("HemisphereMC ") for n in names) >= 5       # the sweep's points
    from compositor.eval.limit import LIMIT_TECHNIQUE

    assert sum(r["technique"] == LIMIT_TECHNIQUE for r in a["records"]) == 4   # its 4 t
    assert (tmp_path / "b" / "sweep.png").is_file()


def test_scheduler_address_from_the_environment(cluster, tmp_path, capsys, monkeypatch):
    c, _ = cluster
    monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", c.scheduler_address)
    out = tmp_path / "ref.npy"
    assert main(["reference", "--size", "32x24", "--radius", "2", "--rays", "8",
                 "--no-cache", "--tile-rows", "6", "--progress", "-o", str(out)]) == 0
    cap = capsys.readouterr()
    assert "4 tiles (0 cached)" in cap.out
    assert "reference tiles (cornell)" in cap.err and "4/4" in cap.err   # tasks done
    whole = bake_matching_reference(load_sample("cornell"), (32, 24), RadiusSpec.world(2.0),
                                    8, cache=False)
    assert _same(np.load(out), whole.ao)


def test_stability_on_the_cluster_gives_the_same_records(cluster, capsys):
    c, _ = cluster
    args = ["stability", "--quick", "--json", "--no-progress", "--no-cache",
            "--techniques", "Crytek,HemisphereMC", "--filters", "NoFilter",
            "--group", "nominal", "--group", "radius", "--group", "float16",
            "--group", "crytek-scaling",
            # a chain with a history: its frames run on the worker as here
            "--chain", "SSAO/GTAO/Temporal/EdgeAwareFilter/RatioOfSums"]
    assert main(args) == 0
    here = json.loads(capsys.readouterr().out)
    assert main([*args, "--scheduler", c.scheduler_address]) == 0
    there = json.loads(capsys.readouterr().out)
    assert len(here["cases"]) >= 8 and here["cases"] == there["cases"]
    assert any(r["frames"] > 1 for r in here["cases"])
    assert any(r["reference"].startswith("compare:") for r in here["cases"])


def test_a_worker_killed_mid_run_costs_a_retry_not_the_run(tmp_path, capsys):
    """SIGKILL a worker while it runs a reference tile, and another while it renders:
    the scheduler reschedules their tasks, the nannies start new workers, and the
    report is the in-process one."""
    scenes = _scene_set(tmp_path)
    heavy = [a if a != "16" else "256" for a in EVAL]   # tiles long enough to be caught
    assert main(["evaluate", "--scenes", str(scenes), *heavy, "--no-cache",
                 "-o", str(tmp_path / "here")]) == 0
    with _cluster() as c, distributed.Client(c, set_as_default=False) as client:
        pids = client.run(os.getpid)
        outcome: dict = {}

        def run() -> None:
            outcome["rc"] = main(["evaluate", "--scenes", str(scenes), *heavy, "--no-cache",
                                  "--scheduler", c.scheduler_address,
                                  "-o", str(tmp_path / "there")])

        thread = threading.Thread(target=run)
        thread.start()
        killed: dict[str, int] = {}          # task kind -> pid of the worker killed in it
        deadline = time.monotonic() + 120
        while len(killed) < 2 and time.monotonic() < deadline and thread.is_alive():
            busy = client.processing()
            if any(w not in pids for w in busy):     # a nanny's new worker
                pids = client.run(os.getpid, on_error="ignore")
            for w, keys in busy.items():
                kinds = {str(k).split("-")[0] for k in keys}
                kind = next((k for k in ("bake_band_task", "evaluate_task")
                             if k in kinds and k not in killed), None)
                pid = pids.get(w)
                if kind and pid and pid not in killed.values():
                    os.kill(pid, signal.SIGKILL)
                    killed[kind] = pid
                    break
            time.sleep(0.005)
        thread.join(timeout=240)
        assert set(killed) == {"bake_band_task", "evaluate_task"}, killed
        assert outcome.get("rc") == 0
        alive = client.run(os.getpid, on_error="ignore").values()
        assert not set(killed.values()) & set(alive)
    capsys.readouterr()
    here = json.loads((tmp_path / "here" / "report.json").read_text())
    there = json.loads((tmp_path / "there" / "report.json").read_text())
    assert _untimed(here) == _untimed(there)


def test_a_task_that_kills_every_worker_fails_the_run_in_one_line():
    """A poison task is not rescheduled for ever: after the scheduler's allowed
    failures it is a CompositorError naming the batch and the task."""
    import dask

    from compositor.errors import CompositorError

    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        with _cluster() as c, distributed.Client(c, set_as_default=False) as client:
            runner = DaskRunner(client)
            assert runner.map(abs, [(-2,), (3,)], desc="fine") == [2, 3]
            with pytest.raises(CompositorError, match=r"poison: task 0 killed every worker"):
                runner.map(os._exit, [(3,)], desc="poison")


def test_workers_on_one_machine_share_its_cores(cluster):
    """Two 1-thread workers on this machine: a tile's baker gets half the cores."""
    from compositor.eval.cluster import task_threads
    from compositor.eval.reference import default_threads

    _, client = cluster
    share = DaskRunner(client).host_threads()
    assert sum(share.values()) == 2
    got = [client.submit(task_threads, share, workers=[w], pure=False).result()
           for w in client.scheduler_info()["workers"]]
    assert got == [max(1, default_threads() // 2)] * 2
    assert task_threads(share) is None                 # not on a worker: every core
