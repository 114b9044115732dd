"""docs/tutorial.md, run: every titled code block is written to a scratch
folder, every console command is run there, in the order of the page, with
the exit status the page expects (0 unless an ``<!-- expect exit N -->``
comment precedes the block); top-level Python files are run as scripts."""
from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np

TUTORIAL = Path(__file__).resolve().parents[1] / "docs" / "tutorial.md"
_BLOCK = re.compile(r"(?:<!--\s*expect exit (\d+)\s*-->\n)?```(\w+)([^\n]*)\n(.*?)\n```", re.S)


def steps(text: str):
    for m in _BLOCK.finditer(text):
        expect, lang, info, body = m.groups()
        title = re.search(r'title="([^"]+)"', info)
        yield lang, title.group(1) if title else None, body, int(expect or 0)


def run(argv: list[str], cwd: Path) -> subprocess.CompletedProcess:
    if argv[0] == "compositor":
        argv = [sys.executable, "-m", "compositor", *argv[1:]]
    elif argv[0] == "python":
        argv = [sys.executable, *argv[1:]]
    return subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=600)


def test_the_tutorial_runs(tmp_path):
    outputs: dict[str, list[subprocess.CompletedProcess]] = {}
    blocks = list(steps(TUTORIAL.read_text(encoding="utf-8")))
    assert sum(1 for _, title, _, _ in blocks if title) >= 7
    for lang, title, body, expect in blocks:
        if title is not None:
            path = tmp_path / title
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(body + "\n", encoding="utf-8")
            if lang == "python" and "/" not in title:
                done = run(["python", title], tmp_path)
                assert done.returncode == expect, done.stdout + done.stderr
                outputs.setdefault(title, []).append(done)
        elif lang == "console":
            for line in body.splitlines():
                if line.startswith("$ "):
                    argv = shlex.split(line[2:])
                    done = run(argv, tmp_path)
                    assert done.returncode == expect, f"{line}\n{done.stdout}\n{done.stderr}"
                    outputs.setdefault(" ".join(argv[:2]), []).append(done)

    graph = outputs["compositor graph"][0].stdout
    assert "culled Ogre/Scene:output#1:render_scene->SSAO/GBuffer:scene" in graph
    assert "MRT mask 0x5" in graph and "SSAO/GBuffer:mrt.1" in graph
    render = outputs["compositor render"][0].stdout
    assert "Tutorial/Edges:output#0:render_quad" in render

    from PIL import Image
    edges = np.asarray(Image.open(tmp_path / "edges.png"))
    assert edges.shape == (300, 400, 4)
    black = (edges[..., 0] == 0).mean()
    assert 0.005 < black < 0.2, black          # outlines, not an empty or a black image
    assert "of the pixels are edges" in outputs["render_edges.py"][0].stdout
    assert (tmp_path / "edges_outlines.png").is_file()

    first, second = outputs["python -m"]
    assert "File not found" in first.stdout
    assert "2 passed" in second.stdout, second.stdout + second.stderr
    golden = tmp_path / "tests" / "test_edges" / "test_edges_on_the_cornell_box.npz"
    assert golden.is_file() and golden.with_suffix(".png").is_file()

    # The page's tolerance says no pixel may flip: one flipped pixel must fail.
    data = dict(np.load(golden))
    data["image"][75, 100, 0] = 1.0 - data["image"][75, 100, 0]
    np.savez(golden, **data)
    flipped = run(["python", "-m", "pytest", "-q", "tests", "-k", "cornell_box"], tmp_path)
    assert flipped.returncode == 1 and "1 pixels over" in flipped.stdout, flipped.stdout
