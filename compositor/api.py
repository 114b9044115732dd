"""The Python API: resources, compiled graphs, frames.

    from compositor import Resources
    from compositor.scene.presets import load_sample

    res = Resources.from_cfg()                        # the project's resources.cfg
    graph = res.compile("SSAO/GBuffer,SSAO/Crytek,SSAO/Post/NoFilter", (800, 600),
                        keep=["mrt"])
    frame = graph.render(load_sample("cornell"))
    frame.image                   # H x W x 4 float32, top row first
    frame.texture("mrt", 1)       # a kept surface of the graph (see Frame.texture)
    frame.stats                   # per-pass gpu_ms/cpu_ms, culled passes, bytes
    graph.set_param("cSampleLengthScreenSpace", 0.1)
    graph.release()               # or ``with res.compile(...) as graph:``

:class:`Resources` owns the resource groups, the compiled scripts (loaded on
first use through the script compiler and reloaded by :meth:`Resources.reload`)
and, lazily, a GL context with the caches every graph shares (programs,
images, the texture pool). :class:`Graph` is one chain compiled for one size
and made ready to run; :meth:`Graph.rebuild` replaces it in place and keeps
the old one running when the new one fails.
"""
from __future__ import annotations

import weakref
from pathlib import Path
from typing import Any, Mapping, Sequence

import moderngl

from compositor.errors import CompositorError, GraphError, ScriptErrors, UsageError
from compositor.gl.caches import GLCaches
from compositor.gl.context import GLContext, shared_context
from compositor.gl.executor import Executor
from compositor.gl.frame import Frame
from compositor.frontend.build import BuildOptions, build_graph
from compositor.frontend.catalog import Catalog
from compositor.frontend.chain import ChainLike, ChainSpec, chain_spec
from compositor.graph.describe import describe, to_dot
from compositor.graph.model import RenderGraph
from compositor.graph.textures import Limits
from compositor.library import Library
from compositor.resource_groups import ResourceConfig, ResourceGroup, default_resources_cfg
from compositor.scene.camera import Camera
from compositor.scene.model import Scene


class Resources:
    """Resource groups, their compiled scripts, and the GL state graphs share."""

    def __init__(self, config: ResourceConfig | None = None, *,
                 libraries: Mapping[str, Library] | None = None,
                 context: GLContext | None = None,
                 scheme_materials: Mapping[str, str] | None = None) -> None:
        self.config = config
        self._libraries = dict(libraries) if libraries is not None else None
        self._context = context
        self._caches: GLCaches | None = None
        self._catalog: Catalog | None = None
        self.scheme_materials = dict(scheme_materials or {})
        # Weak: a graph nobody holds is garbage collected, and its finalizer
        # hands its GL objects to the context to release (Graph.__init__).
        self._graphs: weakref.WeakSet[Graph] = weakref.WeakSet()

    # -- construction ------------------------------------------------------
    @classmethod
    def from_cfg(cls, path: str | Path | None = None, **kw: Any) -> "Resources":
        """From a ``resources.cfg`` (the project's own by default)."""
        return cls(ResourceConfig.parse(path or default_resources_cfg()), **kw)

    @classmethod
    def from_paths(cls, *paths: str | Path, group: str = "General", **kw: Any) -> "Resources":
        """One group of folders (recursive) and zip files."""
        return cls(ResourceConfig.from_paths(list(paths), group), **kw)

    @classmethod
    def from_library(cls, library: Library, locations: Sequence[str | Path] = (),
                     **kw: Any) -> "Resources":
        """Definitions made in Python, with files (shaders, images) found in
        ``locations`` (folders, searched recursively)."""
        cfg = ResourceConfig.from_paths(list(locations), library.group) if locations else \
            ResourceConfig({library.group: ResourceGroup(library.group)})
        return cls(cfg, libraries={library.group: library}, **kw)

    def add_location(self, path: str | Path, group: str = "General",
                     recursive: bool = True) -> None:
        """Add a folder (or ``.zip``) of your own scripts, shaders and images to
        a group (made if needed), as a ``FileSystem=`` line of resources.cfg
        would; scripts are recompiled on next use."""
        if "\0" in str(path):
            raise UsageError("a resource location's path contains a NUL character")
        path = Path(path).resolve()
        if not path.exists():
            raise UsageError(f"resource location '{path}' does not exist")
        is_zip = path.is_file() and path.suffix.lower() == ".zip"
        if not is_zip and not path.is_dir():
            raise UsageError(f"resource location '{path}' is a file; a location is a folder "
                             f"or a .zip file (to use one script, add its folder)")
        if self.config is None:
            self.config = ResourceConfig({})
        rg = self.config.groups.setdefault(group, ResourceGroup(group))
        if is_zip:
            rg.add_location("Zip", path)
        else:
            rg.add_location("FileSystem", path, recursive=recursive)
        self.reload()

    # -- scripts -----------------------------------------------------------
    @property
    def groups(self) -> dict[str, ResourceGroup]:
        return dict(self.config.groups) if self.config is not None else {}

    @property
    def libraries(self) -> dict[str, Library]:
        if self._libraries is None:
            if self.config is None:
                raise UsageError("no resource configuration to load scripts from")
            try:
                from compositor.library.load import load_config
            except ImportError as exc:
                raise UsageError(f"the script compiler is not available ({exc})") from None
            self._libraries = load_config(self.config)
        return self._libraries

    @property
    def catalog(self) -> Catalog:
        if self._catalog is None:
            from compositor.builtin import with_builtins
            libraries, groups = with_builtins(self.libraries, self.groups)
            self._catalog = Catalog(libraries, groups, self.scheme_materials)
        return self._catalog

    def reload(self) -> None:
        """Forget compiled scripts and file indexes (after files changed);
        graphs keep running until rebuilt."""
        for g in self.groups.values():
            g.rescan()
        if self.config is not None:
            self._libraries = None
        self._catalog = None

    def diagnostics(self) -> list:
        return [d for lib in self.libraries.values() for d in lib.diagnostics]

    # -- GL ------------------------------------------------------------------
    @property
    def context(self) -> GLContext:
        if self._context is None:
            self._context = shared_context()
        return self._context

    @property
    def caches(self) -> GLCaches:
        if self._caches is None:
            self._caches = GLCaches(self.context)
        return self._caches

    # -- graphs ----------------------------------------------------------
    def chain(self, spec: ChainLike) -> ChainSpec:
        return chain_spec(spec, self.catalog)

    def plan(self, chain: ChainLike, size: tuple[int, int], *, keep: Sequence[str] = (),
             output_format: str = "PF_FLOAT32_RGBA", limits: Limits | None = None,
             allow_ignored: bool = False) -> RenderGraph:
        """The render graph of ``chain`` without any GL (for inspection); the
        limits checked are the context's if one exists, else generous defaults.
        ``allow_ignored``: build even when the scripts ask for what is ignored
        here (compositor logic, a texture unit with no texture), with warnings."""
        if limits is None:
            limits = self._context.limits if self._context is not None else Limits()
        try:
            plan = build_graph(self.catalog, chain, size,
                               BuildOptions(output_format=output_format, keep=tuple(keep),
                                            limits=limits, allow_ignored=allow_ignored))
        except GraphError as exc:
            raise self._with_script_errors(exc, chain) from None
        # What the graph uses must have compiled cleanly: a dropped line of a
        # material renders wrong or black, which must not pass in silence.
        from compositor.frontend.used import errors_of_used
        errors = errors_of_used(plan, self.catalog, self.libraries)
        if errors:
            raise ScriptErrors(errors)
        return plan

    def compile(self, chain: ChainLike, size: tuple[int, int], *, keep: Sequence[str] = (),
                output_format: str = "PF_FLOAT32_RGBA", timing: str = "auto",
                target: moderngl.Framebuffer | None = None,
                allow_ignored: bool = False) -> "Graph":
        """``chain`` compiled for ``size`` and made ready to render.

        ``keep``: textures to read back after a frame (not shared with
        others); ``output_format``: the offscreen output's pixel format;
        ``timing``: auto|query|fenced|off; ``target``: render the output into
        this framebuffer (a window's ``ctx.screen``) instead of a texture;
        ``allow_ignored``: see :meth:`plan`.
        """
        self.context.collect()
        graph = Graph(self, chain, tuple(size), keep=tuple(keep), output_format=output_format,
                      timing=timing, target=target, allow_ignored=allow_ignored)
        self._graphs.add(graph)
        return graph

    def render(self, chain: ChainLike, size: tuple[int, int], scene: Scene | None = None,
               camera: Camera | None = None, **kw: Any):
        """One frame's image (H x W x C float32); the graph is released."""
        with self.compile(chain, size, **kw) as graph:
            return graph.render(scene, camera).image

    def _with_script_errors(self, exc: GraphError, chain: ChainLike | None = None
                            ) -> CompositorError:
        errors = [d for lib in (self._libraries or {}).values() for d in lib.errors]
        if not errors:
            return exc
        if chain is not None:
            # An error inside a compositor of the chain (a texture with a bad
            # size or format, a negative MRT index) is the cause: say it first,
            # not "target 'rt' is not a texture" with the cause in a note.
            from compositor.frontend.used import errors_of_chain
            try:
                names = self.chain(chain).enabled
            except CompositorError:
                names = []
            own = errors_of_chain(names, self.catalog, self._libraries)
            if own:
                return ScriptErrors(own)
        n = len(errors)
        note = (f" (note: the resource group has {n} script error{'s' if n > 1 else ''}, "
                f"which may be why; first: {errors[0].headline()})")
        return GraphError(exc.message + note, exc.loc)

    def release(self) -> None:
        if self._context is not None:
            self._context.collect()
        for g in list(self._graphs):
            g.release()
        if self._caches is not None:
            self._caches.release()
            self._caches = None

    def __enter__(self) -> "Resources":
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


class Graph:
    """A chain compiled for one size, ready to render frames."""

    def __init__(self, resources: Resources, chain: ChainLike, size: tuple[int, int], *,
                 keep: tuple[str, ...], output_format: str, timing: str,
                 target: moderngl.Framebuffer | None, allow_ignored: bool = False) -> None:
        self.resources = resources
        self._chain = chain
        self._keep = keep
        self._output_format = output_format
        self._timing = timing
        self._target = target
        self._allow_ignored = allow_ignored
        self._overrides: dict[str, Any] = {}
        self.warnings: list[str] = []
        self.plan, self._executor = self._make(chain, size, None)
        # The executor of the moment, for the finalizer, which must not hold the graph.
        self._current: list[Executor] = [self._executor]
        self._finalizer = weakref.finalize(self, _release_current,
                                           resources.context, self._current)

    def _make(self, chain: ChainLike, size: tuple[int, int], old: Executor | None
              ) -> tuple[RenderGraph, Executor]:
        res = self.resources
        plan = res.plan(chain, size, keep=self._keep, output_format=self._output_format,
                        limits=res.context.limits, allow_ignored=self._allow_ignored)
        _check_memory(plan, res.context.is_software)
        try:
            ex = Executor(res.context, plan, res.catalog, res.caches, target=self._target,
                          timing=self._timing, borrow_from=old)
        except GraphError as exc:
            raise res._with_script_errors(exc) from None
        plan.warnings.extend(w for w in ex.preparer.warnings if w not in plan.warnings)
        for name, value in self._overrides.items():
            try:
                ex.set_param(name, value)
            except CompositorError as exc:
                self.warnings.append(f"parameter '{name}' not applied after rebuild: {exc}")
        return plan, ex

    # -- properties ------------------------------------------------------
    @property
    def size(self) -> tuple[int, int]:
        return self.plan.size

    @property
    def chain(self) -> list[str]:
        return list(self.plan.chain)

    @property
    def executor(self) -> Executor:
        return self._executor

    @property
    def timing(self) -> str:
        return self._executor.timing

    @property
    def params(self) -> list[str]:
        """Names :meth:`set_param` accepts (``name`` and ``material:name``)."""
        return self._executor.param_names()

    # -- running -----------------------------------------------------------
    def render(self, scene: Scene | None = None, camera: Camera | None = None, *,
               time: float | None = None, finish: bool = True) -> Frame:
        """Render one frame of ``scene`` (its own camera unless ``camera``)."""
        self.resources.context.collect()
        frame = self._executor.render(scene, camera, time_s=time, finish=finish)
        # A frame reads its textures from this graph: it keeps the graph alive.
        frame._graph = self
        return frame

    def set_param(self, name: str, value: Any) -> None:
        """Set a ``param_named`` uniform for the following frames (no rebuild);
        NaN and infinities are refused (shaders turn them into a blank image)."""
        import numpy as np
        try:
            finite = bool(np.isfinite(np.asarray(value, dtype=np.float64)).all())
        except (TypeError, ValueError):
            finite = True          # not numbers: the executor says what it takes
        if not finite:
            raise UsageError(f"set_param {name}: the value must be finite, got {value!r}")
        self._executor.set_param(name, value)
        self._overrides[name] = value

    def rebuild(self, chain: ChainLike | None = None, size: tuple[int, int] | None = None
                ) -> None:
        """Recompile (after :meth:`Resources.reload`, or for another chain or
        size), keeping parameter overrides. If it fails, the error is raised
        and this graph keeps its previous, working state."""
        chain = self._chain if chain is None else chain
        size = self.size if size is None else tuple(size)
        old = self._executor
        plan, ex = self._make(chain, size, old)
        self.resources.caches.pool.commit(ex)
        old.release()
        self.plan, self._executor, self._chain = plan, ex, chain
        self._current[0] = ex

    def resize(self, size: tuple[int, int]) -> None:
        self.rebuild(size=size)

    def set_target(self, target: moderngl.Framebuffer | None,
                   size: tuple[int, int] | None = None) -> None:
        """Render into another framebuffer, rebuilding (``size``: for a window's
        default framebuffer, its new size; others have their own)."""
        self._target = target
        if size is None and target is not None and target.glo != 0:
            size = tuple(target.size)
        self.rebuild(size=size)

    # -- inspection ------------------------------------------------------
    def describe(self) -> dict[str, Any]:
        return describe(self.plan)

    def to_dot(self) -> str:
        return to_dot(self.plan)

    def release(self) -> None:
        self._finalizer.detach()
        if self._executor is not None:
            self._executor.release()
        self.resources._graphs.discard(self)

    def __enter__(self) -> "Graph":
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


def _check_memory(plan: RenderGraph, software: bool) -> None:
    """Refuse a graph whose textures (in system memory on a software
    rasteriser) and output read-back cannot fit, before GL fails part way."""
    from compositor.memory import check_fits
    out = plan.output.surfaces[0].desc
    depth = plan.output.depth.desc.nbytes if plan.output.depth is not None else 0
    readback = out.width * out.height * 4 * 4          # float32 RGBA
    textures = plan.allocated_bytes() + out.nbytes + depth if software else 0
    w, h = plan.size
    check_fits(textures + readback,
               f"the render graph at {w}x{h} ({len(plan.slots)} textures"
               + (f" + the output {out.width}x{out.height} {out.storage}" if software else "")
               + ", and the read-back)")


def _release_current(context: GLContext, current: list[Executor]) -> None:
    """A garbage-collected graph's executor goes to its context's next collect()."""
    context.defer_release(current[0])
