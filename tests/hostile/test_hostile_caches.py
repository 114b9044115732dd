"""Damaged, misplaced and overgrown caches: a bad entry is discarded and
rebuilt, a bad cache folder is one clean error, and the cache stays under its
size limit (least recently used entries go first)."""
from __future__ import annotations

import json
import os
import pickle
import time
from pathlib import Path

import numpy as np

from compositor import cachedir
from compositor.eval.cache import ArrayCache

MATERIAL = "material M{i} {{ technique {{ pass {{ ambient 0.{i} 0 0 }} }} }}\n"


def _scripts(tmp_path: Path, n: int = 3) -> Path:
    d = tmp_path / "scripts"
    d.mkdir()
    for i in range(n):
        (d / f"m{i}.material").write_text(MATERIAL.format(i=i))
    return d


def _pickles(cache: Path) -> list[Path]:
    return sorted(cache.glob("scripts-v*/*/*.pickle"))


def test_random_bytes_in_script_cache_entries_are_rebuilt(hostile, tmp_path):
    cache = tmp_path / "cache"
    env = {"COMPOSITOR_CACHE_DIR": str(cache)}
    scripts = _scripts(tmp_path)
    hostile("check", scripts, env=env).assert_ok()
    entries = _pickles(cache)
    assert len(entries) == 3
    rng = np.random.default_rng(7)
    # bytes that made ScriptCache.load raise OverflowError, and others
    entries[0].write_bytes(b"\x80\x05\x95\xff\xff\xff\xff\xff\xff\xff\xff" + rng.bytes(64))
    entries[1].write_bytes(rng.bytes(4096))
    entries[2].write_bytes(pickle.dumps({"not": "an entry"}))
    for _ in range(2):                  # the first run repairs, the second reads the repair
        out = hostile("check", scripts, env=env)
        out.assert_ok()
        assert "3 materials" in out.stdout and "0 errors" in out.stdout
    for e in _pickles(cache):
        entry = pickle.loads(e.read_bytes())
        assert type(entry).__name__ == "Entry"


def test_random_bytes_in_a_reference_entry_are_a_miss(tmp_path):
    store = ArrayCache(tmp_path)
    fields = {"scene": "x", "rays": 4}
    npy = store.store(fields, np.arange(6, dtype=np.float32).reshape(2, 3))
    side = npy.with_suffix(".json")
    for damage in (os.urandom(300), b"[1, 2, 3]", b"\xff\xfe\x00garbage"):
        side.write_bytes(damage)
        assert store.load(fields) is None
    store.store(fields, np.ones((2, 3), np.float32))
    npy.write_bytes(os.urandom(512))
    assert store.load(fields) is None
    store.store(fields, np.ones((2, 3), np.float32))
    array, meta = store.load(fields)
    assert array.shape == (2, 3) and meta["fields"] == {"rays": 4, "scene": "x"}


def test_a_cache_folder_in_an_unknown_home_is_a_clean_error(hostile, tmp_path):
    out = hostile("check", _scripts(tmp_path), env={"COMPOSITOR_CACHE_DIR": "~nouser-x9q/x"})
    out.assert_clean_error("COMPOSITOR_CACHE_DIR='~nouser-x9q/x'", "no such user")
    assert out.output.count("\n") <= 2


def test_the_cache_stays_under_its_size_limit(hostile, tmp_path):
    cache = tmp_path / "cache"
    scripts = _scripts(tmp_path, n=40)
    env = {"COMPOSITOR_CACHE_DIR": str(cache), "COMPOSITOR_CACHE_MAX_MB": "0.02"}
    hostile("check", scripts, env=env).assert_ok()
    hostile("check", scripts, env=env).assert_ok()
    size = sum(p.stat().st_size for p in _pickles(cache))
    assert 0 < size <= 0.02 * 1024 * 1024
    assert len(_pickles(cache)) < 40


def test_pruning_deletes_least_recently_used_first_and_only_our_folders(tmp_path):
    ns = tmp_path / "reference"
    cachedir.prepare_namespace(ns)
    now = time.time()
    for i in range(10):
        p = ns / f"e{i}.npy"
        p.write_bytes(b"x" * 1000)
        os.utime(p, (now - 1000 + i, now - 1000 + i))     # e0 oldest, e9 newest
    mine = tmp_path / "notes"
    mine.mkdir()
    (mine / "keep.txt").write_bytes(b"y" * 100_000)        # a user's folder beside the cache
    freed = cachedir.prune(tmp_path, limit=5000)
    left = sorted(p.name for p in ns.glob("*.npy"))
    assert freed == 6000 and left == ["e6.npy", "e7.npy", "e8.npy", "e9.npy"]
    assert (mine / "keep.txt").stat().st_size == 100_000


def test_a_hit_makes_an_entry_recent(tmp_path):
    store = ArrayCache(tmp_path)
    fields = {"k": 1}
    npy = store.store(fields, np.zeros(3, np.float32))
    old = time.time() - 10 * 86400
    os.utime(npy, (old, old))
    assert store.load(fields) is not None
    assert npy.stat().st_mtime > old + 86400


def test_cache_info_and_clear(hostile, tmp_path):
    cache = tmp_path / "cache"
    env = {"COMPOSITOR_CACHE_DIR": str(cache)}
    hostile("check", _scripts(tmp_path), env=env).assert_ok()
    (cache / "mine.txt").write_text("a file of the user's that is not a cache entry")
    info = hostile("cache", "info", "--json", env=env)
    info.assert_ok()
    data = json.loads(info.stdout)
    assert data["folder"] == str(cache)
    scripts_ns = [v for k, v in data["namespaces"].items() if k.startswith("scripts-v")]
    assert scripts_ns and scripts_ns[0]["files"] == 3 and data["total_bytes"] > 0
    assert data["limit_bytes"] == cachedir.DEFAULT_MAX_MB * 1024 * 1024
    text = hostile("cache", "info", env=env)
    text.assert_ok()
    assert str(cache) in text.stdout and "limit" in text.stdout
    cleared = hostile("cache", "clear", env=env)
    cleared.assert_ok()
    assert "removed 3 files" in cleared.stdout
    assert _pickles(cache) == [] and (cache / "mine.txt").is_file()
    again = json.loads(hostile("cache", "info", "--json", env=env).stdout)
    assert again["total_bytes"] == 0


def test_a_bad_size_limit_is_a_clean_error(hostile, tmp_path):
    out = hostile("cache", "info", env={"COMPOSITOR_CACHE_MAX_MB": "lots"})
    out.assert_clean_error("COMPOSITOR_CACHE_MAX_MB expects a number")


def test_random_bytes_in_the_grammar_cache_are_rebuilt(hostile, tmp_path):
    cache = tmp_path / "cache"
    env = {"COMPOSITOR_CACHE_DIR": str(cache)}
    scripts = _scripts(tmp_path)
    hostile("check", scripts, env=env).assert_ok()
    grammar = cache / "grammar.lark-cache"
    good = grammar.read_bytes()
    head = good.split(b"\n", 1)[0] + b"\n"         # a right digest before the damage
    for damage in (os.urandom(3000), head + os.urandom(3000)):
        grammar.write_bytes(damage)
        out = hostile("check", "--no-cache", scripts, env=env)
        out.assert_ok()
        assert "Failed to load" not in out.output
        rebuilt = grammar.read_bytes()          # (pickles differ run to run in set order)
        assert rebuilt.startswith(head) and abs(len(rebuilt) - len(good)) < len(good) // 10


def test_a_users_folder_named_like_a_namespace_is_never_pruned(tmp_path):
    theirs = tmp_path / "reference"          # the cache pointed at a folder of the user's
    theirs.mkdir()
    (theirs / "thesis.json").write_bytes(b"z" * 50_000)
    ours = tmp_path / "scripts-v1" / "ab"
    ours.mkdir(parents=True)
    (ours / ("ab" + "0" * 38 + ".pickle")).write_bytes(b"p" * 50_000)   # an old, unmarked cache
    assert cachedir.prune(tmp_path, limit=1000) == 50_000
    assert (theirs / "thesis.json").is_file() and not any(ours.iterdir())
    cachedir.clear(tmp_path)
    assert (theirs / "thesis.json").is_file() and not (tmp_path / "scripts-v1").exists()


def test_a_recent_prune_by_another_process_spares_the_first_walk(tmp_path, monkeypatch):
    ns = tmp_path / "reference"
    cachedir.prepare_namespace(ns)
    for i in range(10):
        (ns / f"{i:032x}.npy").write_bytes(b"x" * 1000)
    monkeypatch.setenv("COMPOSITOR_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("COMPOSITOR_CACHE_MAX_MB", str(50_000 / 2**20))     # 50 kB, limit/10 = 5 kB
    monkeypatch.setattr(cachedir, "_pruned_once", False)
    monkeypatch.setattr(cachedir, "_written_since_prune", 0)
    monkeypatch.setattr(cachedir, "prune", lambda root, limit: walks.append(root) or 0)
    walks: list[Path] = []
    (tmp_path / cachedir._PRUNE_STAMP).touch()          # pruned a moment ago
    cachedir.note_written(100)
    assert walks == []
    cachedir.note_written(6000)                         # past a tenth of the limit: checks
    assert walks == [tmp_path]
    monkeypatch.setattr(cachedir, "_pruned_once", False)
    old = time.time() - 3600
    os.utime(tmp_path / cachedir._PRUNE_STAMP, (old, old))
    cachedir.note_written(100)                          # stale stamp: the first write checks
    assert walks == [tmp_path, tmp_path]
