"""What a process keeps between tasks: its GL contexts, compiled scripts and Embree scenes.

A Dask worker runs many tasks; making an EGL context, compiling the scripts
and building an Embree scene for each would cost more than many of the
tasks themselves. So each process keeps:

* one :class:`~compositor.api.Resources` (GL context, compiled scripts,
  programs) per :class:`ResourceSpec` **per thread**: a GL context is current
  in one thread only, and a worker with several threads runs tasks in each;
* one :class:`~compositor.eval.raycast.RayScene` per scene, keyed by the
  scene's geometry digest, shared by the threads (Embree queries of a
  committed scene are thread-safe; the scene is committed when built).

:func:`made` counts what was built, so tests can check reuse.
"""
from __future__ import annotations

import os
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable

if TYPE_CHECKING:
    import argparse

    from compositor.api import Resources
    from compositor.eval.raycast import RayScene
    from compositor.scene.model import Scene

_lock = threading.Lock()
_local = threading.local()
_ray_scenes: dict[str, "RayScene"] = {}
_made = {"resources": 0, "ray_scenes": 0, "variants": 0}
#: Embree scenes kept per process (a set of many large scenes would otherwise
#: hold every one of them).
MAX_RAY_SCENES = 8


@dataclass(frozen=True)
class ResourceSpec:
    """How to open the scripts on any machine: the resources.cfg and extra
    locations, as paths that must exist there (the default is the installed
    package's own ``resources.cfg``)."""

    cfg: str = ""
    locations: tuple[str, ...] = ()

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> "ResourceSpec":
        cfg = getattr(args, "resources", None)
        locs = getattr(args, "location", None) or []
        return cls(str(Path(cfg).resolve()) if cfg else "",
                   tuple(str(Path(p).resolve()) for p in locs))

    def open(self) -> "Resources":
        """A new :class:`~compositor.api.Resources` (the caller releases it)."""
        from compositor.api import Resources
        from compositor.errors import UsageError
        from compositor.resource_groups import default_resources_cfg

        cfg = self.cfg or str(default_resources_cfg())
        if not Path(cfg).is_file():
            raise UsageError(f"resource config '{cfg}' does not exist on worker "
                             f"{os.uname().nodename} (the scripts must be at the same path "
                             f"on every machine)")
        res = Resources.from_cfg(cfg)
        for loc in self.locations:
            res.add_location(loc)
        return res


def resources(spec: ResourceSpec) -> "Resources":
    """This thread's :class:`~compositor.api.Resources` for ``spec``, made once."""
    cache = getattr(_local, "resources", None)
    if cache is None:
        cache = _local.resources = {}
    res = cache.get(spec)
    if res is None:
        res = cache[spec] = spec.open()
        with _lock:
            _made["resources"] += 1
    return res


def variant(spec: ResourceSpec, key: str, make: Callable[["Resources"], "Resources"]
            ) -> "Resources":
    """This thread's variant of ``spec``'s resources (a transformed copy of the
    scripts, :mod:`compositor.eval.variants`), made once by ``make(res)``."""
    if not key:
        return resources(spec)
    cache = getattr(_local, "variants", None)
    if cache is None:
        cache = _local.variants = {}
    v = cache.get((spec, key))
    if v is None:
        v = cache[(spec, key)] = make(resources(spec))
        with _lock:
            _made["variants"] += 1
    return v


def ray_scene(scene: "Scene", key: str, robust: bool = True) -> "RayScene":
    """The process's Embree scene of ``scene`` (``key``: its geometry digest)."""
    from compositor.eval.raycast import RayScene

    k = f"{key}:{int(robust)}"
    with _lock:
        rs = _ray_scenes.get(k)
        if rs is not None:
            return rs
    rs = RayScene(scene, robust=robust)
    with _lock:
        if k not in _ray_scenes:
            while len(_ray_scenes) >= MAX_RAY_SCENES:
                _ray_scenes.pop(next(iter(_ray_scenes)))
            _ray_scenes[k] = rs
            _made["ray_scenes"] += 1
        return _ray_scenes[k]


def made() -> dict[str, int]:
    """How many of each this process built, and its pid (for tests and logs)."""
    with _lock:
        return {**_made, "pid": os.getpid()}


def where() -> str:
    """``host:pid`` of this process: which worker timed a chain."""
    return f"{os.uname().nodename}:{os.getpid()}"
