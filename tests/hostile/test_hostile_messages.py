"""Messages stay short and precise whatever the input: an excerpt is cut
around the column, a flood of diagnostics is capped and counted, a file in
another encoding is one error, and a missing file is reported at the line
naming it."""
from __future__ import annotations

from pathlib import Path

import pytest

from compositor.errors import EXCERPT_WIDTH, SourceLoc


def _dir(tmp_path: Path, files: dict[str, str | bytes]) -> Path:
    d = tmp_path / "s"
    d.mkdir(exist_ok=True)
    for name, content in files.items():
        p = d / name
        p.write_bytes(content if isinstance(content, bytes) else content.encode())
    return d


def test_an_excerpt_of_a_10_mb_line_is_cut_around_the_column(hostile, tmp_path):
    pad = " " * 10_000_000
    head = "material M { technique { pass { ambient 1 0 0 } } }"
    text = head + pad + "oops\n"
    out = hostile("check", _dir(tmp_path, {"long.material": text}), seconds=60)
    out.assert_clean_error(f"long.material:1:{len(head) + len(pad) + 1}: error: unexpected "
                           f"property 'oops'")
    assert len(out.output) < 5000
    lines = out.stdout.splitlines()
    excerpt, caret = lines[1], lines[2]
    assert excerpt.startswith("    ...") and "oops" in excerpt
    assert excerpt[caret.index("^"):].startswith("oops")


def test_excerpt_window_keeps_the_caret_under_the_column():
    line = "a" * 500 + "XYZ" + "b" * 500
    text, caret = SourceLoc("f", 1, 501, line).excerpt().split("\n")
    assert text[caret.index("^"):].startswith("XYZ")
    assert len(text) <= EXCERPT_WIDTH + 4 + 6 and text.endswith("...")
    start = SourceLoc("f", 1, 2, "x\x1b[31mred").excerpt()
    assert "\x1b" not in start and start.split("\n")[1] == "     ^"


def test_a_flood_of_duplicates_is_capped_and_counted(hostile, tmp_path):
    n = 100_000                  # 99,999 duplicate-definition errors, as in the issue
    d = _dir(tmp_path, {"dup.material": "material M { }\n" * n})
    out = hostile("check", d, seconds=120)
    out.assert_clean_error(f"dup.material: note: {n - 1 - 50:,} more errors not shown")
    assert out.stdout.count(": error: material 'M' already defined") == 50
    assert len(out.output) < 50_000
    assert f"; {n - 1} errors" in out.stdout
    every = hostile("check", d, "--max-per-file", "0", "--max-total", "0", "--no-excerpt",
                    seconds=120)
    assert every.stdout.count(": error: material 'M' already defined") == n - 1


TEXT = "material M { technique { pass { ambient 1 0 0 } } }\n// a comment\n"


@pytest.mark.parametrize("data,expected", [
    (TEXT.encode("utf-16"), "this file is UTF-16 (little-endian), with a byte order mark"),
    (TEXT.encode("utf-16-be"), "this file is UTF-16 (big-endian), without a byte order mark"),
    (TEXT.encode("utf-16-le"), "this file is UTF-16 (little-endian), without a byte order mark"),
    (TEXT.encode("utf-32"), "this file is UTF-32 (little-endian), with a byte order mark"),
    (b"\x2b\x2f\x76\x38" + TEXT.encode("utf-7"), "this file is UTF-7, with a byte order mark"),
])
def test_a_file_in_another_encoding_is_one_error(hostile, tmp_path, data, expected):
    out = hostile("check", _dir(tmp_path, {"wide.material": data}))
    out.assert_clean_error(f"wide.material:1:1: error: {expected}; scripts are read as UTF-8")
    assert out.output.count("error:") == 1


def test_a_utf8_bom_is_still_fine(hostile, tmp_path):
    out = hostile("check", _dir(tmp_path, {"bom.material": b"\xef\xbb\xbf" + TEXT.encode()}))
    out.assert_ok()


def test_check_reports_missing_program_sources_and_textures(hostile, tmp_path):
    d = _dir(tmp_path, {
        "p.program": "fragment_program FP glsl\n{\n    source nothere.glsl\n}\n"
                     "fragment_program Here glsl { source here.glsl }\n"
                     "fragment_program H hlsl { source notneeded.hlsl }\n",
        "here.glsl": "void main() {}\n",
        "m.material": "material M\n{\n  technique { pass {\n    texture_unit\n    {\n"
                      "      texture missing.png\n    }\n  } }\n}\n",
    })
    out = hostile("check", d)
    out.assert_clean_error(
        "p.program:3:12: error: program source 'nothere.glsl' not found in resource group "
        "'General'; searched: ",
        "m.material:6:15: error: texture 'missing.png' not found in resource group 'General'")
    assert "here.glsl'" not in out.output.replace("nothere.glsl'", "")
    assert "notneeded.hlsl" not in out.output       # OGRE on GL never opens an HLSL source
    assert out.output.count("error:") == 2
    assert hostile("check", d, "--no-file-check").returncode == 0


def test_a_huge_word_is_never_echoed_whole(hostile, tmp_path):
    word = "$" + "v" * 100_000
    d = _dir(tmp_path, {"w.material": "material M { technique { pass { ambient " + word
                        + " } } }\n" + "material N : " + "B" * 100_000 + " { }\n"})
    out = hostile("check", d)
    out.assert_clean_error("w.material:1:41: error: undefined variable '$vvvv",
                           "w.material:2:14: error: base object 'BBBB")
    assert len(out.output) < 10_000


def test_diagnostics_of_many_files_are_capped_in_all(hostile, tmp_path):
    d = _dir(tmp_path, {f"f{i:03d}.material": "material M { }\n" for i in range(600)})
    out = hostile("check", d, "--no-excerpt")
    out.assert_clean_error("note: 99 more errors in 99 files not shown (the first 500 are; "
                           "--max-total 0 shows all)", "; 599 errors")
    assert out.stdout.count("already defined") == 500
    every = hostile("check", d, "--no-excerpt", "--max-total", "0")
    assert every.stdout.count("already defined") == 599


def test_a_clipped_message_is_the_same_from_the_cache(hostile, tmp_path):
    d = _dir(tmp_path, {"w.material": "material N : " + "B" * 100_000 + " { }\n"})
    cache = {"COMPOSITOR_CACHE_DIR": str(tmp_path / "cache")}
    cold = hostile("check", d, env=cache)
    warm = hostile("check", d, env=cache)
    assert "more characters" in cold.stdout and cold.stdout == warm.stdout


def test_check_looks_up_cube_faces_as_the_graph_does(hostile, tmp_path):
    files = {"m.material": "material Sky { technique { pass { texture_unit {\n"
                           "  cubic_texture sky.png combinedUVW\n} } } }\n"}
    for suffix in ("_fr", "_bk", "_lf", "_rt", "_up"):            # _dn is missing
        files[f"sky{suffix}.png"] = b"\x89PNG"
    out = hostile("check", _dir(tmp_path, files), "--no-excerpt")
    out.assert_clean_error("m.material:2:17: error: cube map face 'sky_dn.png' not found")
    assert out.output.count("error:") == 1
