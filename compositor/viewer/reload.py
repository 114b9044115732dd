"""Hot reload: from edited files to "rebuild the graph" or "show this error".

Each poll of the :class:`~compositor.viewer.watch.FileWatcher` that reports
changes is turned into a :class:`ReloadDecision`:

- A script (``.material``, ``.compositor``, ``.program``, ``.chain``) changed,
  or files were added or removed: the resources forget their compiled scripts
  and the group is compiled again at once. Only the changed scripts are
  really compiled (and the ones that import them): the others come from the
  script compiler's content-keyed cache.
- A script error in a changed script, or in a script the running graph uses,
  blocks the rebuild: the error (``FILE:LINE:COL``) is shown and the last
  good graph keeps running. Errors stay listed until their file compiles.
- Otherwise the graph is rebuilt when it uses a changed file (a script, a
  GLSL file or one it includes, an image) or when one of its definitions
  differs in the new scripts; a change to anything else leaves it alone. A
  graph that failed to build (a broken shader) is retried on any change.

The rebuild itself is :meth:`compositor.api.Graph.rebuild`: unchanged
programs come from the executor's program cache (keyed by source text),
unchanged images from the image cache (keyed by content) and render targets
from the pool, so a shader edit compiles one program.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from compositor.errors import ScriptError
from compositor.resource_groups import SCRIPT_EXTENSIONS
from compositor.viewer.deps import Dependencies
from compositor.viewer.watch import Changes, FileWatcher

if TYPE_CHECKING:
    from compositor.api import Resources


def is_script(path: str) -> bool:
    return Path(path).suffix.lower() in SCRIPT_EXTENSIONS


@dataclass
class ReloadDecision:
    changes: Changes
    #: The scripts were compiled again (the catalog is new).
    scripts_reloaded: bool = False
    #: Errors that keep the last good graph running.
    blocking: list[ScriptError] = field(default_factory=list)
    rebuild: bool = False
    #: Why the graph is (or is not) rebuilt, for the console and the overlay.
    reasons: list[str] = field(default_factory=list)
    #: The scene's mesh file changed.
    scene_changed: bool = False
    #: Milliseconds spent compiling scripts.
    scripts_ms: float = 0.0


class HotReload:
    def __init__(self, resources: "Resources", interval: float = 0.1) -> None:
        self.resources = resources
        self.watcher = FileWatcher.for_groups(resources.groups.values(), interval)
        self.deps = Dependencies()
        #: Script errors of files edited since they last compiled, by file.
        self.script_errors: dict[str, list[ScriptError]] = {}

    @property
    def errors(self) -> list[ScriptError]:
        return [e for errs in self.script_errors.values() for e in errs]

    def poll(self, now: float | None = None) -> Changes:
        return self.watcher.poll(now)

    def everything(self) -> Changes:
        """Every watched file, as if all had changed (the reload key)."""
        self.watcher.settle()
        return Changes(modified=set(self.watcher.files))

    def _expand_zips(self, paths: set[str]) -> set[str]:
        """A changed zip location stands for every file in it (``zip!member``)."""
        out = set(paths)
        for group in self.resources.groups.values():
            for loc in group.locations:
                if loc.kind == "Zip" and str(loc.path) in paths:
                    out |= {loc.display_member(m) for m in loc.members()}
        return out

    def decide(self, changes: Changes, *, failing: bool = False) -> ReloadDecision:
        """What to do about ``changes``; ``failing``: the wanted graph is not
        the running one (its last build failed)."""
        d = ReloadDecision(changes)
        changed = self._expand_zips(changes.all)
        scripts = {p for p in changed if is_script(p)}
        if scripts or changes.added or changes.removed:
            t0 = time.perf_counter()
            self.resources.reload()
            libraries = self.resources.libraries          # compiles now, through the cache
            d.scripts_ms = (time.perf_counter() - t0) * 1e3
            d.scripts_reloaded = True
            watched = scripts | set(self.script_errors)
            errors: dict[str, list[ScriptError]] = {}
            for lib in libraries.values():
                for e in lib.errors:
                    if e.loc.file in watched or self.deps.uses(e.loc.file):
                        errors.setdefault(e.loc.file, []).append(e)
            self.script_errors = errors
        # Errors outstanding in a script the graph uses block every rebuild
        # (a shader edit too): the compiled scripts are the broken ones now.
        blocking_files = set(self.script_errors) & (scripts | set(self.deps.files))
        d.blocking = [e for f in sorted(blocking_files) for e in self.script_errors[f]]
        if d.blocking:
            d.reasons.append(f"{len(d.blocking)} script error"
                             f"{'s' if len(d.blocking) > 1 else ''}: the last good graph "
                             f"keeps running")
            return d
        hit = {p for p in changed if self.deps.uses(p)}
        scene_files = {p for p in hit if any(u.startswith("scene ") for u in self.deps.files[p])}
        d.scene_changed = bool(scene_files)
        hit -= scene_files
        if hit:
            d.rebuild = True
            d.reasons.append("used by the graph: " + ", ".join(self.deps.users(hit)))
        if d.scripts_reloaded:
            moved = self.deps.changed_definitions(self.resources.catalog)
            if moved:
                d.rebuild = True
                d.reasons.append("changed definitions: " + ", ".join(moved))
        if failing and changed:
            d.rebuild = True
            d.reasons.append("retrying the chain that failed")
        if not d.rebuild and not d.scene_changed:
            d.reasons.append("nothing the graph uses changed")
        return d
