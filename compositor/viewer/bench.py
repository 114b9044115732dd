"""What the window costs: the browser's frame against a headless frame.

    python -m compositor.viewer.bench [--size 800x600] [--frames 30] [--technique Crytek]

Runs the same chain (timing ``off``, so no fences) three ways in one process
and prints median milliseconds per frame:

- ``window+ui``: :meth:`ViewerApp.step` with the panel and overlay (poll,
  hot-reload poll, render into the window, ImGui, swap);
- ``window``: the same with the UI hidden;
- ``headless``: ``Graph.render(..., finish=True)`` into an offscreen 8-bit
  target on a standalone EGL context, after the window is closed.

Medians of many frames, side by side in one run: the machine is shared and
noisy, so compare the ratios, not the absolute numbers. Needs a display
(``xvfb-run -a python -m compositor.viewer.bench``).
"""
from __future__ import annotations

import argparse

from compositor.argtypes import parse_size
from compositor.bench.clock import elapsed_ms
from compositor.bench.runs import median


def main(argv: list[str] | None = None) -> int:
    from compositor.viewer.app import ViewerApp, ViewerOptions

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--size", default="800x600")
    p.add_argument("--frames", type=int, default=30)
    p.add_argument("--technique", default="Crytek")
    p.add_argument("--filter", default="NoFilter")
    p.add_argument("--sample", default="cornell")
    a = p.parse_args(argv)
    size = parse_size(a.size)
    app = ViewerApp(ViewerOptions(size=size, picks={"technique": a.technique,
                                                    "filter": a.filter},
                                  sample=a.sample, timing="off", vsync=False))
    try:
        for _ in range(3):
            app.step()
        results = {}
        for label, ui in (("window+ui", True), ("window", False)):
            app.state.show_ui = ui
            app.step()
            # from the previous step's end, as a window's frame runs: no
            # finish before, the step's own work finished after
            times = [elapsed_ms(lambda: (app.step(), app.glctx.ctx.finish()))
                     for _ in range(a.frames)]
            results[label] = median(times)
        chain = list(app.graph.chain)
        scene = app.scene
        real_size = app.graph_size
    finally:
        app.close()

    from compositor.api import Resources
    with Resources.from_cfg() as res:
        with res.compile(chain, real_size, output_format="PF_BYTE_RGBA", timing="off") as g:
            for _ in range(3):
                g.render(scene)
            times = [elapsed_ms(lambda: g.render(scene, finish=True)) for _ in range(a.frames)]
            results["headless"] = median(times)
    print(f"{','.join(chain)} on {a.sample}, {real_size[0]}x{real_size[1]}, "
          f"median of {a.frames} frames:")
    for label, ms in results.items():
        print(f"  {label:<10} {ms:8.2f} ms  ({ms / results['headless']:.2f}x headless)")
    print(f"  UI (panel + overlay): {results['window+ui'] - results['window']:.2f} ms per frame")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
