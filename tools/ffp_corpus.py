"""How many of OGRE's corpus materials (../shared/ogre-scripts) whose first
technique is fixed-function (no pass has programs) generate programs here,
and what the others lack: the figure README's fixed-function paragraph gives.

    python tools/ffp_corpus.py [--list]
"""
from __future__ import annotations

import argparse
import collections
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from compositor.ffp import Unsupported, generate  # noqa: E402
from compositor.library.load import load_config  # noqa: E402
from compositor.resource_groups import ResourceConfig  # noqa: E402

SHARED = next((p / "shared" for p in (ROOT.parent, ROOT.parent.parent)
               if (p / "shared").is_dir()), ROOT.parent / "shared")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--list", action="store_true", help="name each material that fails")
    args = ap.parse_args(argv)
    cfg = ResourceConfig.from_paths([SHARED / "ogre-scripts"])
    libs = load_config(cfg)
    total, ok, reasons = 0, 0, collections.Counter()
    for lib in libs.values():
        for m in lib.materials.values():
            if not m.techniques:
                continue
            passes = m.techniques[0].passes
            if not passes or any(p.programs for p in passes):
                continue
            total += 1
            try:
                for p in passes:
                    generate(m, p)
            except Unsupported as exc:
                what = exc.message.split(" in a pass without programs")[0]
                reasons[what] += 1
                if args.list:
                    loc = f"{Path(exc.loc.file).name}:{exc.loc.line}" if exc.loc else "?"
                    print(f"  {m.name} ({loc}): {what}")
                continue
            ok += 1
    print(f"{ok} of {total} fixed-function materials generate")
    for what, n in reasons.most_common():
        print(f"{n:4d}  {what}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
