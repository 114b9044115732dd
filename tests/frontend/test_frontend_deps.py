"""What the build records of a pass's files (compositor.frontend.deps and
.sources): the GLSL #include closure, kept current across edits without a
script reload, and tolerant of an include the executor will report."""
from __future__ import annotations

import os
from pathlib import Path

from compositor.api import Resources

FILES = {
    "t_fp.glsl": '#version 330\n#include "a.glsl"\nout vec4 c;\nvoid main() { c = f(); }\n',
    "a.glsl": "vec4 f() { return vec4(0.5); }\n",
    "b.glsl": "vec4 g() { return vec4(0.25); }\n",
    "quad_vp.glsl": "#version 330\nin vec4 vertex;\nvoid main() { gl_Position = vertex; }\n",
    "t.program": "vertex_program T/vp glsl { source quad_vp.glsl }\n"
                 "fragment_program T/fp glsl { source t_fp.glsl }\n",
    "m.material": "material M { technique { pass { vertex_program_ref T/vp {}\n"
                  "  fragment_program_ref T/fp {} } } }\n",
    "c.compositor": "compositor C { technique { target_output {\n"
                    "  pass render_quad { material M } } } }\n",
}


def _group(root: Path) -> Resources:
    root.mkdir()
    for name, text in FILES.items():
        (root / name).write_text(text)
    return Resources.from_paths(root)


def _rewrite(path: Path, text: str) -> None:
    path.write_text(text)
    st = path.stat()
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))


def _files(res: Resources) -> list[str]:
    quad = next(p for p in res.plan("C", (8, 8)).live_passes if p.kind == "render_quad")
    return [Path(f).name for f in quad.deps.files]


def test_the_include_closure_follows_edits_without_a_script_reload(tmp_path):
    res = _group(tmp_path / "g")
    files = _files(res)
    assert {"t_fp.glsl", "a.glsl", "quad_vp.glsl", "m.material", "c.compositor"} <= set(files)
    assert "b.glsl" not in files
    fp = tmp_path / "g" / "t_fp.glsl"
    # A new #include: the next build records it (the shader's scripts did not change).
    _rewrite(fp, FILES["t_fp.glsl"].replace('#include "a.glsl"',
                                            '#include "a.glsl"\n#include "b.glsl"'))
    assert {"a.glsl", "b.glsl"} <= set(_files(res))
    # An include dropped: no longer a dependency.
    _rewrite(fp, FILES["t_fp.glsl"].replace('#include "a.glsl"', '#include "b.glsl"'))
    files = _files(res)
    assert "b.glsl" in files and "a.glsl" not in files


def test_a_missing_include_keeps_the_files_found_before_it(tmp_path):
    res = _group(tmp_path / "g")
    _rewrite(tmp_path / "g" / "t_fp.glsl",
             FILES["t_fp.glsl"].replace('#include "a.glsl"',
                                        '#include "a.glsl"\n#include "nowhere.glsl"'))
    # The build does not compile GLSL: the executor reports the include with its line.
    files = _files(res)
    assert {"t_fp.glsl", "a.glsl"} <= set(files) and "nowhere.glsl" not in files
