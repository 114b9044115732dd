"""Fixtures of the reference-AO, metrics and report tests."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

# The helpers (eval_analytic) sit beside the tests.
sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture(autouse=True)
def _private_cache(tmp_path, monkeypatch):
    """Every test bakes into its own cache folder, never the user's."""
    root = tmp_path / "cache"
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(root))
    return root


@pytest.fixture
def cache_root(_private_cache) -> Path:
    return _private_cache
