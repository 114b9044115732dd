"""GLSL ``#include`` DAGs: each file is expanded once per program, and what
the includes add up to is capped with a located error (8 files including the
next one 12 times each used to expand 12^7 copies, for minutes)."""
from __future__ import annotations

import time

import pytest

from compositor.errors import ShaderError
from compositor.graph.catalog import Catalog
from compositor.graph.model import ResolvedProgram
from compositor.script.load import load_group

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


def test_an_include_dag_is_capped_quickly(make_group):
    from compositor.gl.programs import load_source
    catalog, rp = _program(make_group, repeat=12)
    start = time.perf_counter()
    with pytest.raises(ShaderError) as err:
        load_source(catalog, rp)
    assert time.perf_counter() - start < 10
    e = err.value
    assert "makes the source larger than 4 MiB once includes are expanded" in str(e)
    assert e.program == "FP" and e.source_file.endswith(".glsl") and e.source_line >= 1
    assert e.loc is not None and e.loc.line == e.source_line


def test_a_small_include_dag_expands_every_copy(make_group):
    from compositor.gl.programs import load_source
    catalog, rp = _program(make_group, repeat=2)
    src = load_source(catalog, rp)
    assert src.text.count("leaf_value") == 2 ** 7
    # origins still map every line back to its file and line
    assert sum(1 for f, _ in src.origin if f.endswith("inc7.glsl")) == 2 ** 7
