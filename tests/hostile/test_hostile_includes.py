"""GLSL ``#include`` DAGs: each file is expanded once per program, and what
the includes add up to is capped with a located error (8 files including the
next one 12 times each used to expand 12^7 copies, for minutes)."""
from __future__ import annotations

import multiprocessing
import time

import pytest

from compositor.errors import ShaderError
from compositor.frontend.catalog import Catalog
from compositor.frontend.payloads import ResolvedProgram
from compositor.library.load import load_group

PROGRAM = "fragment_program FP glsl { source main.glsl }\n"
LEAF = "float leaf_value() { return 1.0; }  // a line of ordinary length, padded out\n"


def _program(make_group, repeat: int):
    files = {"p.program": PROGRAM, "main.glsl": '#version 330\n#include "inc0.glsl"\n'
             "void main() {}\n", "inc7.glsl": LEAF}
    for i in range(7):
        files[f"inc{i}.glsl"] = f'#include "inc{i + 1}.glsl"\n' * repeat
    group = make_group(files)
    lib = load_group(group, cache=False)
    rp = ResolvedProgram("fragment", lib.programs["FP"], "FP", "main.glsl", "General")
    return Catalog(lib, group), rp


def _expand_in_child(catalog, rp, conn) -> None:
    from compositor.gl.programs import load_source
    try:
        load_source(catalog, rp)
        conn.send(None)
    except ShaderError as exc:
        conn.send((str(exc), exc.program, exc.source_file, exc.source_line, exc.loc))


def test_an_include_dag_is_capped_quickly(make_group):
    catalog, rp = _program(make_group, repeat=12)
    # in a child process, so that a hang fails this test instead of the suite
    ctx = multiprocessing.get_context("fork")
    ours, theirs = ctx.Pipe()
    child = ctx.Process(target=_expand_in_child, args=(catalog, rp, theirs))
    start = time.perf_counter()
    child.start()
    child.join(30)
    if child.is_alive():
        child.kill()
        pytest.fail("hang: expanding the include DAG ran past 30 s")
    assert ours.poll(), "the child died without an answer"
    got = ours.recv()
    assert got is not None, "no error: the expansion was not capped"
    assert time.perf_counter() - start < 30
    message, program, source_file, source_line, loc = got
    assert "makes the source larger than 4 MiB once includes are expanded" in message
    assert program == "FP" and source_file.endswith(".glsl") and source_line >= 1
    assert loc is not None and loc.line == source_line


def test_a_small_include_dag_expands_every_copy(make_group):
    from compositor.gl.programs import load_source
    catalog, rp = _program(make_group, repeat=2)
    src = load_source(catalog, rp)
    assert src.text.count("leaf_value") == 2 ** 7
    # origins still map every line back to its file and line
    assert sum(1 for f, _ in src.origin if f.endswith("inc7.glsl")) == 2 ** 7
