"""Speed-up of 2 Dask workers over 1 on a scene set: ``compositor evaluate --scenes`` end to end.

    python tools/bench_cluster.py [--scenes samples.cfg] [--size 400x300] [--rays 256] [--runs 3]

Two LocalClusters (1 and 2 worker processes, one thread each) are started
and warmed up with one untimed evaluation each (every worker then has its GL
context, compiled scripts and Embree scenes), then the same evaluation is
timed on each in turns, ``--runs`` times: references baked afresh (no cache)
in tiles, every technique x filter rendered and scored. Prints the medians,
the speed-up, and whether both gave the same records (times aside).

On one machine the two workers share its cores (and the baker of each tile
uses all of them), so this measures what a second process adds here; on a
cluster each worker brings its own machine.
"""
from __future__ import annotations

import argparse
import time

from compositor.api import Resources
from compositor.bench.runs import interleave, median
from compositor.eval.cluster import DaskRunner, import_distributed
from compositor.eval.evaluate import sample_targets
from compositor.eval.radius import RadiusSpec
from compositor.eval.scene_eval import EvalOptions, evaluate_cases
from compositor.eval.scene_set import load_scene_set
from compositor.eval.worker import ResourceSpec
from compositor.resource_groups import default_samples_cfg
from compositor.ssao.choices import SampleChoices


def _untimed(results) -> list:
    return [{k: v for k, v in r.to_json().items() if k != "gpu_ms"}
            for cr in results for r in cr.evaluation.records]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenes", default=str(default_samples_cfg()),
                    help="scene set (default: every scene of samples.cfg)")
    ap.add_argument("--size", default="400x300")
    ap.add_argument("--rays", type=int, default=256)
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--filters", default="NoFilter,CrossBilateralFilter")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--tile-rows", type=int, default=16)
    args = ap.parse_args(argv)
    distributed = import_distributed()
    w, h = (int(v) for v in args.size.split("x"))
    cases = load_scene_set(args.scenes, RadiusSpec.world(2.0))
    opts = EvalOptions(size=(w, h), rays=args.rays, frames=args.frames, cache=False,
                       tile_rows=args.tile_rows)
    with Resources.from_cfg() as res:
        choices = SampleChoices.from_catalog(res.catalog)
        targets = sample_targets(res.catalog, list(choices.techniques),
                                 args.filters.split(","))
        clusters = {n: distributed.LocalCluster(n_workers=n, threads_per_worker=1,
                                                processes=True, dashboard_address=":0",
                                                silence_logs=40) for n in (1, 2)}
        clients = {n: distributed.Client(c, set_as_default=False) for n, c in clusters.items()}
        try:
            records: dict[int, list] = {}

            def run(n: int) -> float:
                t0 = time.perf_counter()
                out = evaluate_cases(DaskRunner(clients[n]), ResourceSpec(), res, cases,
                                     targets, opts)
                records[n] = _untimed(out)
                return time.perf_counter() - t0

            # one warm-up round, untimed; then 1 and 2 workers in turns
            times = interleave({1: lambda: run(1), 2: lambda: run(2)}, args.runs, warmup=1,
                               alternate=False)
        finally:
            for c in clients.values():
                c.close()
            for c in clusters.values():
                c.close()
    m1, m2 = median(times[1]), median(times[2])
    print(f"{len(cases)} cases of {args.scenes}, {len(targets)} chains each, {w}x{h}, "
          f"{args.rays} rays/px, references baked afresh in tiles of {args.tile_rows} rows")
    print(f"1 worker : median {m1:.2f} s  ({', '.join(f'{t:.2f}' for t in times[1])})")
    print(f"2 workers: median {m2:.2f} s  ({', '.join(f'{t:.2f}' for t in times[2])})")
    print(f"speed-up of 2 workers over 1: {m1 / m2:.2f}x")
    print(f"same records (times aside): {'yes' if records[1] == records[2] else 'NO'}")
    return 0 if records[1] == records[2] else 1


if __name__ == "__main__":
    raise SystemExit(main())
