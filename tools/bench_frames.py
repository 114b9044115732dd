"""Benchmark: whole frames of several SSAO chains, interleaved.

    .venv/bin/python tools/bench_frames.py --sample cathedral \\
        --techniques Crytek,HalfRes/Crytek --filters NoFilter,CrossBilateralFilter \\
        [--frames 15] [--size 800x600] [--json]

``compositor bench`` times one technique x filter after another, so a change
in the machine's load between two cells moves their ratio. Here every chain
of the grid (and the plain scene, no compositor) is compiled first, then each
round renders one frame of every chain in turn (forward, then backward
order), each finished and wall-clock timed (scene included, 8-bit output as
a window's): load hits all of them alike, and the ratios of the medians hold
on a busy machine where the absolute times do not. Printed: medians, each
over the plain scene, and a ``HalfRes/<T>`` chain over its ``<T>`` (a
``HalfResFiltered/<T>/NoFilter`` over ``<T>/CrossBilateralFilter``).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv: list[str] | None = None) -> int:
    from compositor.api import Resources
    from compositor.argtypes import parse_size
    from compositor.bench.output import load_average, print_json
    from compositor.bench.runs import interleave, medians
    from compositor.scene.presets import load_sample
    from compositor.ssao.chains import grid

    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sample", default="cornell")
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--techniques", default=None)
    ap.add_argument("--filters", default="NoFilter,CrossBilateralFilter")
    ap.add_argument("--frames", type=int, default=15)
    ap.add_argument("--variant-set", metavar="NAME=VALUE", action="append", default=[],
                    help="also time every chain with this parameter set (repeatable: "
                         "all of them together), interleaved with the chains as they are")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    w, h = parse_size(args.size)
    scene = load_sample(args.sample)
    load_before = load_average()
    with Resources.from_cfg() as res:
        cells = grid(res.catalog, args.techniques, args.filters)
        labels = ["(plain scene)"] + [c.label for c in cells]
        graphs = [res.compile("", (w, h), timing="off", output_format="PF_BYTE_RGBA")]
        graphs += [res.compile(c.chain, (w, h), timing="off", output_format="PF_BYTE_RGBA")
                   for c in cells]
        if args.variant_set:
            from compositor.commands._common import parse_sets

            sets = parse_sets(args.variant_set)
            tag = " [" + ",".join(args.variant_set) + "]"
            for c in cells:
                g = res.compile(c.chain, (w, h), timing="off", output_format="PF_BYTE_RGBA")
                for name, value in sets:
                    if name.rpartition(":")[2] in {n.rpartition(":")[2] for n in g.params}:
                        g.set_param(name, value)
                graphs.append(g)
                labels.append(c.label + tag)
        try:
            # two warm-up rounds: compile variants, first draws
            times = interleave({i: (lambda g=g: g.render(scene).frame_ms)
                                for i, g in enumerate(graphs)}, args.frames, warmup=2)
        finally:
            for g in graphs:
                g.release()
    med = dict(zip(labels, medians(times).values()))
    plain = med["(plain scene)"]
    load_after = load_average()
    rows = []
    for lab in labels:
        base_label, _, _ = lab.partition(" [")
        tech, _, filt = base_label.rpartition("/")
        # the full-resolution chain of the same picture: HalfResFiltered/<T>
        # with NoFilter does what <T> with the cross-bilateral filter does
        if lab.startswith("HalfResFiltered/") and filt == "NoFilter":
            full = tech.replace("HalfResFiltered/", "", 1) + "/CrossBilateralFilter"
        elif lab.startswith("HalfRes/"):
            full = lab.replace("HalfRes/", "", 1)
        else:
            full = None
        if base_label != lab:                # a --variant-set chain: over the chain as it is
            full = base_label
        rows.append({"chain": lab, "frame_ms": round(med[lab], 2),
                     "over_plain": round(med[lab] / plain, 3),
                     "over_full_resolution": (round(med[lab] / med[full], 3)
                                              if full in med else None)})
    if args.json:
        print_json({"scene": scene.name, "size": [w, h], "frames": args.frames,
                    "load_average": [load_before, load_after], "rows": rows})
        return 0
    print(f"{scene.name} {w}x{h}: medians of {args.frames} interleaved rounds, whole frames "
          f"(finished, wall clock); load average {load_before:.1f} -> {load_after:.1f}")
    print(f"{'chain':45s} {'frame ms':>9s} {'/ plain':>8s} {'/ full res':>10s}")
    for row in rows:
        fr = row["over_full_resolution"]
        print(f"{row['chain']:45s} {row['frame_ms']:9.2f} {row['over_plain']:8.2f} "
              f"{(f'{fr:10.2f}' if fr is not None else ' ' * 10)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
