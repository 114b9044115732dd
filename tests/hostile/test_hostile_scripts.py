"""Tiny scripts that used to hang the compiler: each file is under 2 KB, and
each must end within its time and memory limit, with a located error where a
cap on an expanded size is reached."""
from __future__ import annotations

import time
from pathlib import Path

from compositor.resource_groups import ResourceConfig
from compositor.library.load import load_group


def _write(d: Path, files: dict[str, str]) -> Path:
    d.mkdir(exist_ok=True)
    for name, text in files.items():
        (d / name).write_text(text)
    return d


def test_variables_doubling_29_levels(hostile, tmp_path):
    lines = ['set $v0 "0.5"']
    lines += [f'set $v{i} "$v{i - 1} $v{i - 1}"' for i in range(1, 29)]
    lines.append("material M { technique { pass { ambient $v28 } } }")
    lines.append("material Fine { technique { pass { ambient $v1 $v0 } } }")
    text = "\n".join(lines) + "\n"
    assert len(text) < 2048
    d = _write(tmp_path / "s", {"v.material": text})
    out = hostile("check", d, seconds=30, memory_mb=1024)
    out.assert_clean_error("v.material:30:41: error: variable '$v28' expands to more than "
                           "10,000 words; it is left out")
    assert "2 materials" in out.stdout


def test_inheritance_diamond_40_levels(hostile, tmp_path):
    lines = ["material M0 { technique { pass { ambient 1 0 0 } } }"]
    lines += [f"material M{i} : M{i - 1} M{i - 1} {{}}" for i in range(1, 41)]
    text = "\n".join(lines) + "\n"
    assert len(text) < 2048
    d = _write(tmp_path / "s", {"d.material": text})
    out = hostile("check", d, seconds=30, memory_mb=1024)
    out.assert_clean_error("grows to more than 50,000 objects and properties through "
                           "inheritance; it is not built",
                           "was not built (inheritance made it too large)")
    assert "41 materials" in out.stdout
    assert out.output.count("error:") == 2


def test_import_dag_of_48_files(hostile, tmp_path):
    files = {}
    for level in range(24):
        for side in "ab":
            head = "" if level == 23 else (f"import * from a{level + 1}.material\n"
                                           f"import * from b{level + 1}.material\n")
            base = "" if level == 23 else f" : A{level + 1}"
            files[f"{side}{level}.material"] = (
                head + f"material {side.upper()}{level}{base} "
                f"{{ technique {{ pass {{ ambient 1 0 0 }} }} }}\n")
    d = _write(tmp_path / "s", files)
    out = hostile("check", d, seconds=60, memory_mb=1536)
    out.assert_ok()
    assert "48 materials" in out.stdout


def test_import_chain_of_1000_files(hostile, tmp_path):
    files = {}
    for i in range(1000):
        head = f"import * from f{i + 1:04d}.material\n" if i < 999 else ""
        base = f" : M{i + 1}" if i < 999 else ""
        files[f"f{i:04d}.material"] = (head + f"material M{i}{base} "
                                       f"{{ technique {{ pass {{ ambient 1 0 0 }} }} }}\n")
    d = _write(tmp_path / "s", files)
    out = hostile("check", d, seconds=90, memory_mb=2048)
    out.assert_ok()
    assert "1000 materials" in out.stdout


def test_each_imported_file_is_compiled_once_per_load(tmp_path, monkeypatch):
    from compositor.library import load as loader
    parsed: list[str] = []
    real = loader.parse

    def spy(text, src):
        parsed.append(src.name)
        return real(text, src)
    monkeypatch.setattr(loader, "parse", spy)
    files = {f"f{i}.material": (f"import * from f{i + 1}.material\n" if i < 9 else "")
             + f"material M{i} {{ technique {{ }} }}\n" for i in range(10)}
    group = ResourceConfig.from_paths([_write(tmp_path / "s", files)]).groups["General"]
    start = time.perf_counter()
    lib = load_group(group, cache=False)
    assert time.perf_counter() - start < 30
    assert len(lib.materials) == 10 and not lib.errors
    # each file once as a script of the group, and once more at most as an import
    assert all(parsed.count(f"f{i}.material") <= 2 for i in range(10))
    assert len(parsed) == 19


def test_a_3000_deep_inheritance_chain_is_a_located_error(hostile, tmp_path):
    # defined from the top down, so resolving M2999 walks every base before it
    lines = [f"material M{i} : M{i - 1} {{}}" for i in range(2999, 0, -1)]
    lines.append("material M0 { technique { pass { ambient 1 0 0 } } }")
    d = _write(tmp_path / "s", {"deep.material": "\n".join(lines) + "\n"})
    out = hostile("check", d, seconds=30, memory_mb=1024)
    out.assert_clean_error("deep.material:2800:17: error: inheritance nests more than 200 "
                           "levels deep at base object 'M199' of material 'M200'")
    assert "3000 materials" in out.stdout


def test_a_wildcard_name_of_many_stars_does_not_backtrack(hostile, tmp_path):
    text = ("material B { technique " + "a" * 40 + " { pass { lighting off } } }\n"
            "material D : B { technique " + "*" * 25 + "x { } }\n"
            "material E : B { technique a*a*a*a*a*a*a*a*a*a*a*a*a*a*a*a*a*a*a*a*a*a*b { } }\n"
            "material F : B { technique *a**a { pass { ambient 1 0 0 } } }\n")
    assert len(text) < 2048
    d = _write(tmp_path / "s", {"w.material": text})
    out = hostile("check", d, "--no-excerpt", seconds=20, memory_mb=1024)
    out.assert_ok()
    from compositor.script.compiler import wildcard_match
    assert wildcard_match("*a**a", "a" * 40) and not wildcard_match("*" * 25 + "x", "a" * 40)
    assert wildcard_match("*", "") and wildcard_match("a*b*", "aXbY") and \
        not wildcard_match("a*b", "aXbY")
