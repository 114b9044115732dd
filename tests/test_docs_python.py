"""Every Python example of README.md, docs/*.md and the package docstrings, run.

docs/tutorial.md has its own test (tests/test_tutorial.py: its blocks are
files of one project). Here each block runs on its own in a scratch folder,
as a user pasting it would run it: a script with ``python``, a block that
defines ``test_`` functions with ``pytest`` (twice: a golden-image test fails
on its first run, by design, and passes on the second).
"""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_BLOCK = re.compile(r"```python\n(.*?)\n```", re.S)
PAGES = [ROOT / "README.md"] + sorted(p for p in (ROOT / "docs").glob("*.md")
                                      if p.name != "tutorial.md")


def _blocks():
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for i, m in enumerate(_BLOCK.finditer(text)):
            line = text.count("\n", 0, m.start()) + 1
            yield pytest.param(m.group(1), id=f"{page.name}:{line}")


def _docstring_examples():
    import compositor
    import compositor.api
    for module in (compositor, compositor.api):
        text = module.__doc__ or ""
        m = re.search(r"\n\n((?:    .*\n|\n)+)", text)
        assert m, f"{module.__name__}: no example block"
        code = "\n".join(line[4:] for line in m.group(1).splitlines())
        yield pytest.param(code, id=module.__name__)


def _run(argv: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *argv], cwd=cwd, capture_output=True, text=True,
                          timeout=600)


def test_the_pages_have_python_examples():
    assert len(list(_blocks())) >= 3


@pytest.mark.parametrize("code", list(_blocks()) + list(_docstring_examples()))
def test_example_runs(code, tmp_path):
    if re.search(r"^def test_", code, re.M):
        (tmp_path / "test_example.py").write_text(code + "\n", encoding="utf-8")
        first = _run(["-m", "pytest", "-q", "-p", "no:cacheprovider", "test_example.py"],
                     tmp_path)
        second = _run(["-m", "pytest", "-q", "-p", "no:cacheprovider", "test_example.py"],
                      tmp_path)
        assert "1 failed" in first.stdout, first.stdout + first.stderr
        assert "1 passed" in second.stdout, second.stdout + second.stderr
        return
    (tmp_path / "example.py").write_text(code + "\n", encoding="utf-8")
    done = _run(["example.py"], tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
