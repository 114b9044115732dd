"""tools/bench_parse.py runs and prints its figures."""
from __future__ import annotations

import os

from tools import bench_parse


def test_bench_parse_prints_every_figure(tmp_path, capsys, monkeypatch):
    folder = tmp_path / "scripts"
    folder.mkdir()
    (folder / "a.program").write_text("vertex_program V glsl { source v.glsl }\n")
    (folder / "b.material").write_text("material M { technique { pass {\n"
                                       " vertex_program_ref V { } } } }\n")
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path / "cache"))
    assert bench_parse.main([str(folder), "--runs", "2", "--no-process"]) == 0
    out = capsys.readouterr().out
    assert "files: 2  lines: 3" in out
    for label in ("cold (no cache):", "warm (cache):", "one changed (b.material):",
                  "ratio cold / warm:"):
        assert label in out
    assert "definitions: 1 materials, 0 compositors, 1 programs; 0 errors" in out
    assert os.environ["COMPOSITOR_CACHE_DIR"] == str(tmp_path / "cache")
