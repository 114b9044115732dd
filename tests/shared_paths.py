"""Where ../shared is: beside the checkout, or one further up for a git
worktree under wt/ (read-only reference material; tests skip without it)."""
from __future__ import annotations

from pathlib import Path


def _shared() -> Path:
    repo = Path(__file__).resolve().parents[1]
    for base in (repo.parent, repo.parent.parent):
        if (base / "shared").is_dir():
            # resolved as the resource loader resolves its locations: a
            # ../shared that is a symlink must name the same files
            return (base / "shared").resolve()
    return repo.parent / "shared"


SHARED = _shared()
