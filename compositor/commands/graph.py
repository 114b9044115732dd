"""``compositor graph CHAIN``: show the render graph of a chain.

    compositor graph SSAO/Crytek/NoFilter --size 800x600
    compositor graph "SSAO/GBuffer,SSAO/Crytek,SSAO/Post/NoFilter" --json
    compositor graph SSAO/Crytek/NoFilter --dot | dot -Tsvg > graph.svg

Every pass and texture surface, culled ones marked with the reason; the
memory line compares the bytes of GPU textures the graph allocates (after
culling and sharing) with what allocating every declared texture would
cost. A pass whose program compiles uniforms in (``#pragma compositor
specialize``: GTAO's cSliceCount and cStepsPerSide) says which and at which
values (``compiled in:``; in ``--json`` each pass's ``specialised`` list:
``uniform``, ``type``, ``program``, ``stages``, ``compiled_in``, ``value``,
the literal, ``values``, ``defines``, ``why``), as the executor compiles it
at the scripts' values. No GL context is needed (limits default to
16384-texel textures and 8 render targets).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from compositor.commands._common import resources_from_args, size_from_args
from compositor.commands._output import check, refuse_inputs, resource_files, write_text
from compositor.commands._common import add_resource_arguments


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "graph", help="show a chain's render graph (passes, textures, culling, memory)",
        description="Compile a chain into its render graph and print every pass and texture, "
                    "with culled ones marked and why.")
    p.add_argument("chain", metavar="CHAIN",
                   help="compositors separated by commas, or a script chain's name")
    add_resource_arguments(p)
    p.add_argument("--size", metavar="WxH", default="800x600", help="viewport size (800x600)")
    p.add_argument("--allow-ignored", action="store_true",
                   help="plan even when the scripts use what is ignored here (a compositor "
                        "logic no one registered, a texture unit with no texture); they "
                        "become warnings")
    p.add_argument("--keep", metavar="TEX", action="append", default=[],
                   help="keep a texture for readback, as render --texture does")
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true", help="print the graph as JSON")
    fmt.add_argument("--dot", action="store_true", help="print the graph as Graphviz DOT")
    p.add_argument("-o", "--output", metavar="FILE", type=Path, default=None,
                   help="write to FILE instead of standard output")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from compositor.graph.describe import describe, to_dot
    if args.output is not None:
        check(args.output)
    res = resources_from_args(args)
    refuse_inputs(args.output, [res.config.path, *resource_files(res.groups.values())])
    graph = res.plan(args.chain, size_from_args(args), keep=args.keep,
                     allow_ignored=args.allow_ignored)
    if args.dot:
        text = to_dot(graph)
    else:
        d = with_compiled_in(describe(graph), graph, res.catalog)
        text = json.dumps(d, indent=2) + "\n" if args.json else format_graph(d)
    if args.output is not None:
        write_text(args.output, text)
    else:
        sys.stdout.write(text)
    return 0


def with_compiled_in(d: dict, graph, catalog) -> dict:
    """:func:`describe`'s dict with each pass's specialisation constants
    (:mod:`compositor.gl.compiled_in`); passes without any get an empty list."""
    from compositor.gl.compiled_in import graph_compiled_in

    found, problems = graph_compiled_in(graph, catalog)
    for p in d["passes"]:
        p["specialised"] = found.get(p["name"], [])
    d["warnings"] = list(d["warnings"]) + problems
    return d


def _size(n: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    return str(n)


def format_graph(d: dict) -> str:
    lines = [f"chain {d['chain_name'] or ','.join(d['chain']) or '(plain scene)'}: "
             f"{' -> '.join(d['chain']) or '(no compositor)'}, {d['size'][0]}x{d['size'][1]}",
             "", "passes:"]
    for p in d["passes"]:
        mark = "elided" if p.get("elided") else "culled" if p["culled"] else "run"
        what = f" [{p['material']}]" if p.get("material") else ""
        if p.get("mrt_mask") is not None and p["type"] == "render_scene" and not p["culled"]:
            what += f" [scheme {p['scheme']}, MRT mask {p['mrt_mask']:#x}]"
        lines.append(f"  {mark:<6} {p['name']}{what}")
        if p["culled"]:
            lines.append(f"         why: {p['reason']}")
        by_program: dict[str, list[str]] = {}
        for c in p.get("specialised", []):
            text = (f"{c['uniform']} = {c['value']}" if c["compiled_in"]
                    else f"{c['uniform']} uniform ({c['why']})")
            by_program.setdefault(f"{c['program']}", []).append(text)
        for program, consts in by_program.items():
            lines.append(f"         compiled in ({program}): {', '.join(consts)}")
    lines += ["", "textures:"]
    for t in d["textures"]:
        if t["scope"] == "output":
            continue
        state = "allocated" if t["allocated"] else "not allocated"
        extra = f" ({t['reason']})" if not t["allocated"] and t["reason"] else ""
        if t["persistent"]:
            extra += f" [persistent: {t['persistent_reason']}]"
        slots = sorted({s["slot"] for s in t["segments"]})
        where = f" in texture {','.join(map(str, slots))}" if t["allocated"] else ""
        lines.append(f"  {t['name']:<40} {t['size'][0]}x{t['size'][1]} {t['format']:<18} "
                     f"{_size(t['bytes']):>10}  {state}{where}{extra}")
    m = d["memory"]
    lines += ["", f"memory: {_size(m['allocated_bytes'])} allocated in "
                  f"{m['physical_textures']} textures for {m['allocated_surfaces']} of "
                  f"{m['declared_surfaces']} surfaces; allocating every declared texture: "
                  f"{_size(m['declared_bytes'])}; output {_size(m['output_bytes'])}"]
    for w in d["warnings"]:
        lines.append(w)
    return "\n".join(lines) + "\n"
