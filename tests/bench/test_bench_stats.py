"""The benchmarks' shared machinery on a fake clock: what is timed, in which
order, and how the figures are summarised. No GL, no real time."""
from __future__ import annotations

import io
import json
import math

import pytest

from compositor.bench.baseline import check_baseline, load_baseline
from compositor.bench.clock import elapsed_ms, finished_ms, frame_time
from compositor.bench.output import print_json, round_all, round_ms
from compositor.bench.runs import interleave, median, medians, ratio, ratios, round_order
from compositor.errors import UsageError


class FakeClock:
    """Seconds that move only when work is done (``advance``)."""

    def __init__(self) -> None:
        self.now = 100.0
        self.reads = 0

    def __call__(self) -> float:
        self.reads += 1
        return self.now

    def advance(self, ms: float) -> None:
        self.now += ms / 1e3


class FakeContext:
    """Records finishes; a finish waits for the queued (fake) GPU work."""

    def __init__(self, clock: FakeClock) -> None:
        self.clock = clock
        self.queued = 0.0
        self.log: list[str] = []

    def finish(self) -> None:
        self.log.append("finish")
        self.clock.advance(self.queued)
        self.queued = 0.0


def test_finished_ms_keeps_earlier_work_out_and_waits_for_this_work():
    clock = FakeClock()
    ctx = FakeContext(clock)
    ctx.queued = 50.0                       # an earlier pass still running

    def work() -> None:
        ctx.log.append("work")
        clock.advance(2.0)                  # issuing the commands
        ctx.queued += 8.0                   # what the GPU (llvmpipe's threads) does after

    assert finished_ms(ctx, work, clock) == pytest.approx(10.0)
    assert ctx.log == ["finish", "work", "finish"]
    # without the fences only the issue time is seen: the llvmpipe trap
    ctx.queued = 0.0
    assert elapsed_ms(work, clock) == pytest.approx(2.0)


def test_interleave_runs_each_subject_once_per_round_and_alternates():
    clock = FakeClock()
    order: list[str] = []
    cost = {"a": 1.0, "b": 2.0, "c": 4.0}

    def subject(k: str):
        def run() -> float:
            order.append(k)
            return elapsed_ms(lambda: clock.advance(cost[k]), clock)
        return run

    times = interleave({k: subject(k) for k in cost}, 3, warmup=1)
    # one forward warm-up round, dropped; then forward, backward, forward
    assert order == list("abc") + list("abc") + list("cba") + list("abc")
    assert list(times) == ["a", "b", "c"]
    assert {k: pytest.approx(v) for k, v in times.items()} == \
        {"a": [1.0, 1.0, 1.0], "b": [2.0, 2.0, 2.0], "c": [4.0, 4.0, 4.0]}
    order.clear()
    interleave({k: subject(k) for k in cost}, 2, alternate=False)
    assert order == list("abcabc")
    assert round_order(["x", "y"], 1) == ["y", "x"]
    assert round_order(["x", "y"], 1, alternate=False) == ["x", "y"]
    with pytest.raises(UsageError, match="at least one round"):
        interleave({"a": lambda: 0.0}, 0)


def test_a_load_spike_in_one_round_leaves_the_medians_and_their_ratio():
    # a busy spell doubles every subject's time for one round out of five:
    # the medians ignore it, and the interleaved ratio is exact
    clock = FakeClock()
    rounds = iter([1, 1, 2, 1, 1] * 2)
    load = {"r": 1}

    def subject(ms: float, first: bool):
        def run() -> float:
            if first:
                load["r"] = next(rounds)
            return elapsed_ms(lambda: clock.advance(ms * load["r"]), clock)
        return run

    times = interleave({"base": subject(10.0, True), "ours": subject(15.0, False)}, 5,
                       alternate=False)
    med = medians(times)
    assert med == pytest.approx({"base": 10.0, "ours": 15.0})
    assert max(times["ours"]) == pytest.approx(30.0)
    assert ratios(med, med["base"]) == pytest.approx({"base": 1.0, "ours": 1.5})


def test_median_and_ratio_edges():
    assert median([3.0, 1.0, 2.0]) == 2.0 and median([1.0, 2.0]) == 1.5
    assert math.isnan(median([]))
    assert ratio(3.0, 2.0) == 1.5
    for base in (0.0, -1.0, float("nan"), float("inf")):
        assert ratio(1.0, base) is None, base
    assert ratio(float("nan"), 1.0) is None


def test_frame_time_prefers_the_graphs_pass_times():
    class Frame:
        frame_ms = 7.5

        def __init__(self, stats):
            self.stats = stats

    assert frame_time(Frame({"gpu_ms": 3.25, "timing": "fenced"})) == (3.25, "fenced")
    assert frame_time(Frame({"gpu_ms": None, "frame_ms": 6.0})) == (6.0, "frame wall clock")
    assert frame_time(Frame({})) == (7.5, "frame wall clock")


def test_output_rounding_and_json():
    assert round_ms(1.23456) == 1.235 and round_ms(None) is None
    assert round_all({"b": 1.0004, "a": 2.00051}) == {"b": 1.0, "a": 2.001}
    out = io.StringIO()
    print_json({"x": [1, 2]}, stream=out)
    assert out.getvalue() == '{\n "x": [\n  1,\n  2\n ]\n}\n'
    assert json.loads(out.getvalue()) == {"x": [1, 2]}


def test_a_baseline_file_is_read_and_checked(tmp_path):
    path = tmp_path / "peer.json"
    path.write_text(json.dumps({"scene": "cornell", "size": [64, 48], "label": "a peer",
                                "baseline": {"frame_ms": 2.5},
                                "records": [{"technique": "Crytek", "filter": "NoFilter",
                                             "frame_ms": 9.0}]}))
    base = load_baseline(path)
    assert (base.label, base.scene, base.size, base.scene_only_ms) == ("a peer", "cornell",
                                                                       (64, 48), 2.5)
    assert base.frames == {("Crytek", "NoFilter"): 9.0}
    check_baseline(base, "cornell", (64, 48))
    with pytest.raises(UsageError, match="measured at 64x48; this run is 32x24"):
        check_baseline(base, "cornell", (32, 24))
    bad = tmp_path / "bad.json"
    bad.write_text('{\n "records": [1,,]\n}')
    with pytest.raises(UsageError, match=r"bad\.json:2:16: error: not JSON"):
        load_baseline(bad)
