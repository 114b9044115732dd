"""Polling the resource locations for edits."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from compositor.resource_groups import Location
from compositor.viewer.watch import Changes, FileWatcher


@pytest.fixture
def tree(tmp_path) -> Path:
    (tmp_path / "sub").mkdir()
    (tmp_path / "a.material").write_text("material A {}\n")
    (tmp_path / "sub" / "b.glsl").write_text("void main() {}\n")
    return tmp_path


def watcher(root: Path, recursive: bool = True) -> FileWatcher:
    return FileWatcher([Location("FileSystem", root, recursive)], interval=0.1)


def settle(w: FileWatcher, t: float) -> tuple[Changes, float]:
    """Two polls: a change is reported once it held still for one."""
    first = w.poll(now=t)
    assert not first, "reported before the file held still"
    return w.poll(now=t + 0.15), t + 0.3


def bump(path: Path, text: str) -> None:
    st = path.stat()
    path.write_text(text)
    # Make sure the time differs even on coarse file-system clocks.
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))


def test_a_content_change_is_reported_once(tree):
    w = watcher(tree)
    assert sorted(Path(f).name for f in w.files) == ["a.material", "b.glsl"]
    bump(tree / "sub" / "b.glsl", "void main() { }\n")
    changes, t = settle(w, 10.0)
    assert changes.modified == {str(tree / "sub" / "b.glsl")}
    assert not changes.added and not changes.removed
    assert not w.poll(now=t) and not w.poll(now=t + 0.15)
    assert "modified: b.glsl" in str(changes)


def test_saving_without_a_change_is_not_a_change(tree):
    w = watcher(tree)
    bump(tree / "a.material", "material A {}\n")
    changes, _ = settle(w, 10.0)
    assert not changes


def test_files_added_and_removed(tree):
    w = watcher(tree)
    (tree / "new.compositor").write_text("compositor C {}\n")
    (tree / "a.material").unlink()
    changes, _ = settle(w, 10.0)
    assert changes.added == {str(tree / "new.compositor")}
    assert changes.removed == {str(tree / "a.material")}


def test_editor_droppings_and_documents_are_ignored(tree):
    w = watcher(tree)
    for name in (".a.material.swp", "a.material~", "#a.material#", "notes.md", "x.tmp"):
        (tree / name).write_text("junk")
    changes, _ = settle(w, 10.0)
    assert not changes


def test_a_non_recursive_location_ignores_subfolders(tree):
    w = watcher(tree, recursive=False)
    assert [Path(f).name for f in w.files] == ["a.material"]
    bump(tree / "sub" / "b.glsl", "changed\n")
    changes, _ = settle(w, 10.0)
    assert not changes


def test_a_file_still_being_written_waits(tree):
    w = watcher(tree)
    path = tree / "a.material"
    bump(path, "material A {")                  # first half of a save
    assert not w.poll(now=10.0)
    bump(path, "material A { technique {} }\n")  # second half, before the next poll
    assert not w.poll(now=10.15)                # moved again: wait once more
    changes = w.poll(now=10.3)
    assert changes.modified == {str(path)}


def test_polls_between_intervals_do_nothing(tree):
    w = watcher(tree)
    w.poll(now=10.0)
    bump(tree / "a.material", "material A { }\n")
    assert not w.poll(now=10.05)                # inside the interval: not even looked at
    assert not w.poll(now=10.15)                # seen; reported once it held still
    assert not w.poll(now=10.2)                 # inside the interval again
    assert w.poll(now=10.3).modified


def test_settle_forgets_pending_changes(tree):
    w = watcher(tree)
    bump(tree / "a.material", "material B {}\n")
    w.poll(now=10.0)
    w.settle()
    assert not w.poll(now=10.15) and not w.poll(now=10.3)


def test_a_zip_location_is_one_file(tmp_path):
    import zipfile
    z = tmp_path / "pack.zip"
    with zipfile.ZipFile(z, "w") as f:
        f.writestr("a.material", "material A {}\n")
    w = FileWatcher([Location("Zip", z)])
    assert w.files == [str(z)]
    with zipfile.ZipFile(z, "w") as f:
        f.writestr("a.material", "material A { }\n")
    os.utime(z, ns=(0, z.stat().st_mtime_ns + 1_000_000))
    changes, _ = settle(w, 10.0)
    assert changes.modified == {str(z)}
