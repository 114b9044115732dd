"""Benchmark: our plain scene (no compositor) against OGRE 1.12's, interleaved.

    .venv/bin/python tools/bench_plain.py --sample cathedral [--rounds 5] \\
        [--frames 15] [--size 800x600] [--present finish] [--baseline FILE] [--json]

Each round times ``--frames`` frames of ours (after warm-up), then runs
``tools/ogre_bench.py`` once (a fresh OGRE process, the plain scene only,
``--frames`` frames after its warm-up), then the next round starts with ours
again: ours / OGRE / ours / OGRE, so that a change in the shared machine's
load falls on both. Printed: each side's median frame of each round, the
median over rounds, the median of the rounds' ours / OGRE ratios, and each
side's fastest frame of all rounds (on a loaded machine the medians move with
the other jobs; the fastest frame is the one they left alone).

What a frame is, on each side (the same work, ended the same way):

- ours: ``Graph.render`` of the empty chain, 8-bit RGBA output as a window's,
  wall-clock timed around the call: the frame's auto constants, the clear,
  the scene's draws (one per mesh and material pass), then ``ctx.finish()``;
  nothing is read back (``Frame.image`` is not touched).
- OGRE's: ``--present finish`` (the default) the viewport rendered without the
  swap, then ``glFinish``; ``--present swap`` ``renderOneFrame``, whose swap to
  the Xvfb window also copies the frame to the X server (see ogre_bench.py).

The scene's materials are the same on both sides: BaseWhite, back faces
culled (ours where the mesh's winding agrees with its normals,
:mod:`compositor.scene.winding`), and the cathedral floor's stone texture.

``--baseline FILE`` also writes OGRE's figures of this run (the median of its
rounds) as a baseline file ``compositor bench --baseline`` reads.

``--pieces`` times ours only, in variants that each take one piece away or
put one back, interleaved frame by frame (``--frames`` rounds, forward then
backward), each over the frame as it is:

- ``both faces``: every draw without face culling (as before BaseWhite culled)
- ``lit per fragment``: BaseWhite and the stone lit per fragment, as before
  they lit per vertex (tools/bench_plain_materials, shaders/Bench)
- ``untextured``: every mesh BaseWhite (no texture sampled)
- ``unlit``: every mesh BaseWhiteNoLighting (position only, no varyings)
- ``no meshes``: the clear, the finish and the frame's Python
- ``issue only``: no finish: the Python and what llvmpipe does in the calling
  thread (vertex shading, clipping, binning); rasterisation runs on its threads
- ``read back``: the frame and ``Frame.image`` (float32 read-back)
"""
from __future__ import annotations

import argparse
import datetime
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def ours_round(graph, scene, frames: int) -> tuple[float, float]:
    """The median and the fastest of ``frames`` frames, in ms."""
    # the wall clock around the whole call, as OGRE's frame is timed: the
    # per-frame auto constants and the scene check are part of a frame too
    # (Frame.frame_ms starts after them)
    times = []
    for _ in range(frames):
        t = time.perf_counter()
        graph.render(scene)
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times), min(times)


def ogre_round(sample: str, size: str, frames: int, present: str, untextured: bool) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "ogre.json"
        r = subprocess.run([sys.executable, str(ROOT / "tools" / "ogre_bench.py"),
                            "--sample", sample, "--size", size, "--techniques", "",
                            "--frames", str(frames), "--present", present, "-o", str(out)]
                           + (["--untextured"] if untextured else []),
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if not out.is_file():
            raise SystemExit(f"tools/ogre_bench.py failed (exit {r.returncode}):\n"
                             + r.stderr[-2000:])
        return json.loads(out.read_text())


PIECES = ["as is", "both faces", "lit per fragment", "untextured", "unlit", "no meshes",
          "issue only", "read back"]
PER_FRAGMENT = {"BaseWhite": "Bench/LitPerFragment",
                "Cathedral/Stone": "Bench/TexturedLitPerFragment"}


def pieces(sample: str, size: tuple[int, int], frames: int) -> dict:
    """Medians of each variant of ``PIECES`` and their ratio to ``as is``."""
    import dataclasses

    from compositor.api import Resources
    from compositor.bench.runs import interleave, medians
    from compositor.gl import renderstate
    from compositor.resource_groups import ResourceConfig, default_resources_cfg
    from compositor.scene.presets import load_sample

    scene = load_sample(sample)

    def materials(pick) -> object:
        return dataclasses.replace(scene, meshes=[dataclasses.replace(m, material=pick(m))
                                                  for m in scene.meshes])

    scenes = {"lit per fragment": materials(lambda m: PER_FRAGMENT.get(m.material, m.material)),
              "untextured": materials(lambda m: "BaseWhite"),
              "unlit": materials(lambda m: "BaseWhiteNoLighting"),
              "no meshes": dataclasses.replace(scene, meshes=[])}
    cfg = ResourceConfig.parse(default_resources_cfg())
    cfg.groups["General"].add_location("FileSystem", ROOT / "tools" / "bench_plain_materials")
    with Resources(cfg) as res:
        graphs, subjects = [], {}
        draws = 0
        for name in PIECES:
            g = res.compile("", size, timing="off", output_format="PF_BYTE_RGBA")
            graphs.append(g)
            sc = scenes.get(name, scene)
            g.render(sc)
            if name == "as is":
                draws = sum(len(r.draws) for r in g.executor.records)
            if name == "both faces":
                for r in g.executor.records:
                    r.draws = [dataclasses.replace(d, state=renderstate.without_culling(d.state))
                               for d in r.draws]

            def run(g=g, sc=sc, name=name) -> float:
                t = time.perf_counter()
                frame = g.render(sc, finish=name != "issue only")
                if name == "read back":
                    frame.image
                return (time.perf_counter() - t) * 1e3
            subjects[name] = run
        try:
            times = interleave(subjects, frames, warmup=2)
        finally:
            for g in graphs:
                g.release()
    med = medians(times)
    return {"scene": scene.name, "triangles": scene.triangle_count, "meshes": len(scene.meshes),
            "draws": draws, "frames": frames,
            "pieces": {k: {"frame_ms": round(v, 2), "over_as_is": round(v / med["as is"], 3)}
                       for k, v in med.items()}}


def main(argv: list[str] | None = None) -> int:
    from compositor.api import Resources
    from compositor.argtypes import parse_size
    from compositor.bench.output import load_average, print_json
    from compositor.scene.presets import load_sample

    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sample", default="cornell")
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--frames", type=int, default=15)
    ap.add_argument("--present", choices=["finish", "swap"], default="finish")
    ap.add_argument("--baseline", type=Path, default=None,
                    help="write OGRE's medians of this run here as a baseline file")
    ap.add_argument("--untextured", action="store_true",
                    help="both sides draw every mesh with BaseWhite: no texture sampled")
    ap.add_argument("--pieces", action="store_true",
                    help="time ours only, piece by piece (see above); no OGRE")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    w, h = parse_size(args.size)
    if args.pieces:
        load_before = load_average()
        result = pieces(args.sample, (w, h), args.frames)
        result["load_average"] = [round(load_before, 1), round(load_average(), 1)]
        if args.json:
            print_json(result)
            return 0
        print(f"{result['scene']} ({result['triangles']} triangles, {result['meshes']} meshes, "
              f"{result['draws']} draws) {w}x{h}, ours piece by piece: medians of "
              f"{args.frames} interleaved rounds; load average {result['load_average'][0]} -> "
              f"{result['load_average'][1]}")
        for k, v in result["pieces"].items():
            print(f"{k:18s} {v['frame_ms']:8.2f} ms {v['over_as_is']:6.2f}")
        return 0
    scene = load_sample(args.sample)
    if args.untextured:
        import dataclasses

        scene = dataclasses.replace(scene, meshes=[dataclasses.replace(m, material="BaseWhite")
                                                   for m in scene.meshes])
    load_before = load_average()
    ours, ogre, ours_fast, ogre_fast = [], [], [], []
    ogre_doc: dict = {}
    with Resources.from_cfg() as res:
        graph = res.compile("", (w, h), timing="off", output_format="PF_BYTE_RGBA")
        try:
            for _ in range(5):               # warm-up: first draws compile, upload
                graph.render(scene)
            for _ in range(args.rounds):
                med, fast = ours_round(graph, scene, args.frames)
                ours.append(med)
                ours_fast.append(fast)
                ogre_doc = ogre_round(args.sample, args.size, args.frames, args.present,
                                      args.untextured)
                ogre.append(ogre_doc["baseline"]["frame_ms"])
                ogre_fast.append(ogre_doc["fastest_frame_ms"])
        finally:
            graph.release()
    load_after = load_average()
    ratios = [a / b for a, b in zip(ours, ogre)]
    result = {"scene": scene.name, "triangles": scene.triangle_count, "size": [w, h],
              "frames": args.frames, "rounds": args.rounds, "present": args.present,
              "untextured": args.untextured,
              "load_average": [round(load_before, 1), round(load_after, 1)],
              "ours_ms": [round(x, 2) for x in ours], "ogre_ms": [round(x, 2) for x in ogre],
              "ours_median_ms": round(statistics.median(ours), 2),
              "ogre_median_ms": round(statistics.median(ogre), 2),
              "ratio_median": round(statistics.median(ratios), 3),
              "ratios": [round(x, 3) for x in ratios],
              # the fastest frame of all rounds: what a frame costs when the
              # shared machine's other jobs leave both cores free
              "ours_fastest_ms": round(min(ours_fast), 2),
              "ogre_fastest_ms": round(min(ogre_fast), 2),
              "fastest_ratio": round(min(ours_fast) / min(ogre_fast), 3)}
    if args.baseline is not None:
        doc = dict(ogre_doc)
        doc["measured"] = datetime.datetime.now().isoformat(timespec="minutes")
        doc["how"] = (f"python tools/bench_plain.py --sample {args.sample} --size {args.size} "
                      f"--rounds {args.rounds} --frames {args.frames} --present {args.present}"
                      f"{' --untextured' if args.untextured else ''}"
                      f": the median of {args.rounds} OGRE runs of {args.frames} frames each, "
                      f"alternating with ours (ours {result['ours_median_ms']} ms, ratio "
                      f"{result['ratio_median']}); load average {load_before:.1f} -> "
                      f"{load_after:.1f}")
        doc["label"] = doc["label"].replace(
            f"medians of {args.frames}",
            f"the median of {args.rounds} runs' medians of {args.frames} frames")
        if args.baseline.is_file():
            # a note a person wrote on the file (what OGRE cannot run) stays
            old = json.loads(args.baseline.read_text())
            if "note" in old:
                doc["note"] = old["note"]
        doc["baseline"] = {"frame_ms": result["ogre_median_ms"]}
        doc["fastest_frame_ms"] = result["ogre_fastest_ms"]
        doc["rounds_ms"] = result["ogre_ms"]
        args.baseline.parent.mkdir(parents=True, exist_ok=True)
        args.baseline.write_text(json.dumps(doc, indent=1) + "\n")
    if args.json:
        print_json(result)
        return 0
    print(f"{scene.name} ({scene.triangle_count} triangles) {w}x{h}, plain scene"
          f"{' (every mesh BaseWhite, untextured)' if args.untextured else ''}: "
          f"{args.rounds} rounds ours / OGRE ({args.present}), medians of {args.frames} "
          f"frames each; load average {load_before:.1f} -> {load_after:.1f}")
    print(f"{'round':>5s} {'ours ms':>8s} {'OGRE ms':>8s} {'ratio':>6s}")
    for i, (a, b) in enumerate(zip(ours, ogre)):
        print(f"{i:5d} {a:8.2f} {b:8.2f} {a / b:6.2f}")
    print(f"{'med':>5s} {result['ours_median_ms']:8.2f} {result['ogre_median_ms']:8.2f} "
          f"{result['ratio_median']:6.2f}  (median of the rounds' ratios)")
    print(f"{'min':>5s} {result['ours_fastest_ms']:8.2f} {result['ogre_fastest_ms']:8.2f} "
          f"{result['fastest_ratio']:6.2f}  (the fastest frame of all rounds)")
    if args.baseline is not None:
        print(f"wrote {args.baseline}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
