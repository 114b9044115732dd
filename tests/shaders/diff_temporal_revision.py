"""The temporal chains' frames at this tree against a revision's, value for value.

    .venv/bin/python tests/shaders/diff_temporal_revision.py [--rev HEAD] [--sample cornell]
        [--size 200x150]

The scripts and shaders of ``--rev`` (read with git show, as
tests/ssao/compare_revisions.py does) are compiled beside this tree's on one GL
context; each temporal chain renders the same frames with both (three of a
still camera, then five of a sideways drift, so that history taps are read
between texels and off the screen's edge), and the script prints, per chain,
the largest difference of the output and of the kept accumulation over all
frames and how many values differ: 0 for a change meant to keep the picture
bit for bit (a cheaper read of the same texels). Keeping the accumulation for
readback keeps its copy too (no elision: tests/gl/test_gl_copy_elision.py
compares that). A check script, not a test: the revision is the user's choice.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests" / "ssao"))

CHAINS = {"SSAO/GTAO/Temporal/EdgeAwareFilter/Separable/RatioOfSums":
          "SSAO/Post/Temporal/RatioOfSums:accum",
          "SSAO/GTAO/Temporal/EdgeAwareFilter/RatioOfSums": "SSAO/Post/Temporal/RatioOfSums:accum",
          "SSAO/GBuffer,SSAO/GTAO,SSAO/Post/Temporal,SSAO/Post/EdgeAwareFilter":
          "SSAO/Post/Temporal:accum",
          "SSAO/GTAO/HalfRes/Temporal/Fill/RatioOfSums": "SSAO/Post/Temporal/HalfRes/RatioOfSums:accum",
          "SSAO/VisibilityBitmask/HalfRes/Temporal/Fill/RatioOfSums":
          "SSAO/Post/Temporal/HalfRes/Bitmask/RatioOfSums:accum"}
#: the plain chain's spatio-temporal noise, as README's command
PLAIN_PARAMS = {"cSequence": 1.0, "cTemporalNoise": 1.0}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rev", default="HEAD")
    ap.add_argument("--sample", default="cornell")
    ap.add_argument("--size", default="200x150")
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))

    from compare_revisions import export_revision

    from compositor.api import Resources
    from compositor.scene.presets import load_sample

    scene = load_sample(args.sample)
    cam = scene.camera
    right, _, _ = cam.basis()
    cams = [cam] * 3 + [cam.with_(position=tuple(np.add(cam.position, right * 0.05 * k)),
                                  target=tuple(np.add(cam.target, right * 0.02 * k)))
                        for k in range(1, 6)]
    with tempfile.TemporaryDirectory() as tmp:
        export_revision(args.rev, Path(tmp))
        new = Resources.from_cfg()
        old = Resources.from_cfg(Path(tmp) / "resources.cfg", context=new.context)
        for chain, accum in CHAINS.items():
            graphs = [r.compile(chain, (w, h), timing="off", keep=[accum]) for r in (new, old)]
            if "," in chain:
                for g in graphs:
                    for k, v in PLAIN_PARAMS.items():
                        g.set_param(k, v)
            worst, differ = 0.0, 0
            for c in cams:
                a, b = (g.render(scene, c) for g in graphs)
                for x, y in ((a.image, b.image), (a.texture(accum), b.texture(accum))):
                    worst = max(worst, float(np.max(np.abs(x - y))))
                    differ += int(np.sum(x != y))
            for g in graphs:
                g.release()
            print(f"{chain}: max |difference| {worst:.3g}, {differ} values differ "
                  f"({len(cams)} frames, output and {accum})")
        old.release()
        new.release()
    return 0


if __name__ == "__main__":
    sys.exit(main())
