"""Fixtures shared by the whole suite.

Every test gets its own empty cache folder (compiled scripts, reference
bakes), so no test reads what another wrote and none writes to the user's
~/.cache.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable

import pytest

from compositor.library import Library
from compositor.resource_groups import ResourceConfig, ResourceGroup
from compositor.library.load import compile_text

from shared_paths import SHARED  # noqa: E402  (tests/ is on sys.path)

#: OGRE's sample scripts (read-only, outside the repository).
CORPUS = SHARED / "ogre-scripts"


@pytest.fixture(autouse=True)
def script_cache(tmp_path_factory, monkeypatch) -> Path:
    """Every test gets its own, empty cache folder."""
    d = tmp_path_factory.mktemp("cache")
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(d))
    return d


@pytest.fixture
def corpus() -> Path:
    if not CORPUS.is_dir():
        pytest.skip(f"OGRE's sample scripts are not at {CORPUS} (../shared is absent)")
    return CORPUS


@pytest.fixture
def make_group(tmp_path) -> Callable[..., ResourceGroup]:
    """``make_group({"a.material": "...", "sub/b.program": "..."})``: the files
    written under a fresh folder, as one (recursive) resource group."""
    counter = [0]

    def make(files: dict[str, str | bytes], name: str = "General") -> ResourceGroup:
        counter[0] += 1
        root = tmp_path / f"group{counter[0]}"
        for rel, content in files.items():
            p = root / rel
            p.parent.mkdir(parents=True, exist_ok=True)
            if isinstance(content, bytes):
                p.write_bytes(content)
            else:
                p.write_text(content, encoding="utf-8")
        root.mkdir(parents=True, exist_ok=True)
        return ResourceConfig.from_paths([root], group=name).groups[name]
    return make


def _messages(lib: Library, severity: str | None = "error") -> list[str]:
    return [d.message for d in lib.diagnostics if severity is None or d.severity == severity]


@pytest.fixture
def messages() -> Callable[..., list[str]]:
    """``messages(lib)``: the error messages; ``messages(lib, "warning")``,
    ``messages(lib, None)`` for warnings or both."""
    return _messages


@pytest.fixture
def compile_script() -> Callable[..., Library]:
    def run(text: str, name: str = "test.material", **kw) -> Library:
        return compile_text(text, name, **kw)
    return run
