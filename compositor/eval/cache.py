"""A cache on disk for baked arrays (the AO reference): ``.npy`` + a ``.json`` sidecar.

Root: the project's cache folder, ``$COMPOSITOR_CACHE_DIR`` if set (``off``
disables caching), else ``$XDG_CACHE_HOME/ogre-compositor``, else
``~/.cache/ogre-compositor``; each user of the cache takes a namespace folder
under it (the reference uses ``reference/``).

An entry is keyed by a hash of everything its content depends on (the
caller's ``fields``: for the reference, the scene's geometry digest, the
camera, the size, the radius, the ray count, the falloff, the seed and the
sampler version). The sidecar repeats the fields in clear; a load checks them
and the array's shape and dtype, so a truncated, corrupt or colliding entry is
a miss, never a wrong answer. Writes go to a temporary file and are renamed
into place (atomic on POSIX), the sidecar last: a crash leaves a miss.
A cache that cannot be written (read-only disk) is not an error: the result
is still returned, and ``last_error`` says why it was not kept.
"""
from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from compositor.cachedir import atomic_write, cache_dir, note_written, prepare_namespace, touch
from compositor.scene.model import Scene

#: Version of the entry layout (sidecar schema), part of every key.
CACHE_FORMAT = 1


def cache_root() -> Path | None:
    """The project's cache folder (not created here), None when caching is off.

    One definition for the whole project: the script cache's
    (:func:`compositor.cachedir.cache_dir`), so ``COMPOSITOR_CACHE_DIR=off``
    turns both off.
    """
    return cache_dir()


def scene_digest(scene: Scene) -> str:
    """SHA-256 of the geometry that AO depends on: vertices, normals, faces, in mesh order.

    Names, materials, UVs and the background do not change AO and are left
    out, so renaming a scene or changing its materials keeps the cache.
    """
    h = hashlib.sha256()
    for mesh in scene.meshes:
        for array, dtype in ((mesh.vertices, np.float32), (mesh.normals, np.float32),
                             (mesh.faces, np.uint32)):
            a = np.ascontiguousarray(array, dtype=dtype)
            h.update(repr(a.shape).encode())
            h.update(a.tobytes())
    return h.hexdigest()


def fields_key(fields: dict[str, Any]) -> str:
    """A stable hash of JSON-able fields (sorted keys, exact float reprs)."""
    text = json.dumps({"cache_format": CACHE_FORMAT, **fields}, sort_keys=True,
                      allow_nan=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _jsonable(fields: dict[str, Any]) -> Any:
    # Round-trip through JSON so tuples compare equal to the lists read back.
    return json.loads(json.dumps(fields, sort_keys=True, allow_nan=True, default=str))


class ArrayCache:
    """Arrays under ``root/namespace``, one ``KEY.npy`` + ``KEY.json`` per entry."""

    def __init__(self, root: Path | str, namespace: str = "reference") -> None:
        self.root = Path(root)
        self.folder = self.root / namespace
        self.last_error: str | None = None

    @classmethod
    def default(cls, namespace: str = "reference") -> "ArrayCache | None":
        """The cache under the project's cache root, None when caching is off."""
        root = cache_root()
        return cls(root, namespace) if root is not None else None

    def paths(self, key: str) -> tuple[Path, Path]:
        return self.folder / f"{key}.npy", self.folder / f"{key}.json"

    def load(self, fields: dict[str, Any], shape: tuple[int, ...] | None = None,
             dtype: np.dtype | type | None = None) -> tuple[np.ndarray, dict] | None:
        """(array, sidecar) for ``fields``, or None on a miss of any kind."""
        key = fields_key(fields)
        npy, side = self.paths(key)
        try:
            meta = json.loads(side.read_text(encoding="utf-8"))
            if not isinstance(meta, dict) or meta.get("fields") != _jsonable(fields):
                return None
            array = np.load(npy, allow_pickle=False)
        except Exception:   # noqa: BLE001 - a damaged entry of any kind is a miss
            return None
        if not isinstance(array, np.ndarray):
            return None
        if shape is not None and array.shape != tuple(shape):
            return None
        if dtype is not None and array.dtype != np.dtype(dtype):
            return None
        touch(npy)
        touch(side)
        return array, meta

    def store(self, fields: dict[str, Any], array: np.ndarray,
              info: dict[str, Any] | None = None) -> Path | None:
        """Write an entry; its ``.npy`` path, or None (with ``last_error``) if it failed."""
        key = fields_key(fields)
        npy, side = self.paths(key)
        meta = {"key": key, "fields": _jsonable(fields), "created": time.time(),
                "shape": list(array.shape), "dtype": str(array.dtype), **(info or {})}
        try:
            prepare_namespace(self.folder)
            atomic_write(npy, lambda f: np.save(f, array, allow_pickle=False))
            atomic_write(side, lambda f: f.write(
                json.dumps(meta, indent=2, sort_keys=True, allow_nan=True).encode()))
            note_written(npy.stat().st_size + side.stat().st_size)
        except OSError as exc:
            self.last_error = f"cannot write cache entry in {self.folder}: {exc.strerror or exc}"
            return None
        self.last_error = None
        return npy
