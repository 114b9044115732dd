"""Compositor logic on a compiled graph: a listener per compositor instance
whose technique names a registered logic, heard before each of its
``render_quad`` passes draws (the executor's ``before_pass`` hook)."""
from __future__ import annotations

from typing import Any, Callable

from compositor.gl.executor import Executor
from compositor.frontend.payloads import Instance, QuadPass
from compositor.gl.prepare import PreparedPass
from compositor.graph.model import PassNode, RenderGraph
from compositor.logic.registry import (CompositorInstance, FrameInfo, Listener, LogicError,
                                       TextureInfo, get, names)


class _PassMaterial:
    """One pass's material parameters (the passes of its chosen technique)."""

    def __init__(self, name: str, prepared: list[PreparedPass]) -> None:
        self.name = name
        self._prepared = prepared
        #: The same passes recorded again for odd frames (a graph whose copies
        #: became swaps: Executor._swapped_records); set alike, so whichever
        #: runs has the listener's values.
        self._others: list[list[PreparedPass]] = []

    def holds(self, prepared: list[PreparedPass]) -> bool:
        return any(lst[0] is prepared[0] for lst in [self._prepared, *self._others])

    def also(self, prepared: list[PreparedPass]) -> None:
        self._others.append(prepared)

    def set(self, uniform: str, value: Any, pass_index: int | None = None) -> None:
        for lst in (self._prepared, *self._others):
            targets = lst if pass_index is None else [lst[pass_index]]
            for pp in targets:
                pp.set_uniform(uniform, value)

    def uniforms(self) -> list[str]:
        from compositor.gl.uniforms import is_sampler
        return sorted({n for pp in self._prepared for n, u in pp.cp.uniforms.items()
                       if not is_sampler(u)})


class LogicRun:
    """The listeners of one executor, called from its ``before_pass`` hook."""

    def __init__(self, listeners: dict[str, tuple[str, Listener]],
                 executor: Executor | None = None) -> None:
        self.listeners = listeners
        self.executor = executor
        self._materials: dict[int, _PassMaterial] = {}
        #: Per instance, the number of the last frame its listener was told of.
        self._told: dict[str, int] = {}
        self._frame: FrameInfo | None = None

    def frame(self) -> FrameInfo | None:
        """The frame being drawn (None without an executor)."""
        ex = self.executor
        if ex is None:
            return None
        number = ex.frame_number          # the current frame's, until it ends
        if self._frame is None or self._frame.number != number:
            camera = ex.camera
            w, h = ex.graph.size
            self._frame = FrameInfo(number, camera.view_matrix(),
                                    camera.projection_matrix(w / max(h, 1)))
        return self._frame

    def before_pass(self, node: PassNode, prepared: list[PreparedPass]) -> None:
        entry = self.listeners.get(node.compositor)
        quad = node.payload
        if entry is None or node.kind != "render_quad" or not isinstance(quad, QuadPass) \
                or not prepared:
            return
        logic, listener = entry
        frame = self.frame()
        if frame is not None and self._told.get(node.compositor) != frame.number:
            self._told[node.compositor] = frame.number
            _call(logic, node, "notify_frame_started", listener.notify_frame_started, frame)
        mat = self._materials.get(node.index)
        if mat is not None and not mat.holds(prepared):
            mat.also(prepared)
        if mat is None:
            mat = self._materials[node.index] = _PassMaterial(quad.material, prepared)
            _call(logic, node, "notify_material_setup", listener.notify_material_setup,
                  quad.identifier, mat)
        _call(logic, node, "notify_material_render", listener.notify_material_render,
              quad.identifier, mat)


def _call(logic: str, node: PassNode, what: str, fn: Callable[..., None], *args: Any) -> None:
    try:
        fn(*args)
    except LogicError:
        raise
    except Exception as exc:        # the user's code: its name, the pass, the message
        raise LogicError(f"compositor logic '{logic}' raised {type(exc).__name__} in {what} "
                         f"of pass '{node.name}' (identifier {node.payload.identifier}): {exc}",
                         node.loc) from None


def instance_info(graph: RenderGraph, inst: Instance) -> CompositorInstance:
    """What a listener of ``inst`` is told about it: names, viewport, textures."""
    textures = {}
    for name, t in inst.textures.items():
        textures[name] = TextureInfo(name, int(t.width), int(t.height),
                                     tuple(s.format.name for s in t.surfaces))
    return CompositorInstance(inst.name, inst.technique.compositor_logic, tuple(graph.size),
                              textures)


def attach(executor: Executor, graph: RenderGraph) -> LogicRun | None:
    """Make the listeners of ``graph``'s instances that name a registered
    logic and hook them to ``executor``; None when no instance names one."""
    listeners: dict[str, tuple[str, Listener]] = {}
    for inst in graph.instances:
        tech = inst.technique
        name = getattr(tech, "compositor_logic", "") if tech is not None else ""
        logic = get(name) if name else None
        if logic is None:
            continue        # unknown: the build refused it, or the caller allowed it
        info = instance_info(graph, inst)
        loc = getattr(tech, "compositor_logic_loc", None) or tech.loc
        try:
            listener = logic.create_listener(info)
            if not isinstance(listener, Listener):
                raise TypeError(f"create_listener returned {type(listener).__name__}, "
                                f"not a compositor.logic.Listener")
            listener.notify_resources_created(info)
        except Exception as exc:
            raise LogicError(f"compositor logic '{name}' (compositor '{inst.name}') raised "
                             f"{type(exc).__name__} making its listener: {exc}", loc) from None
        listeners[inst.name] = (name, listener)
    if not listeners:
        return None
    run = LogicRun(listeners, executor)
    executor.before_pass = run.before_pass
    return run


__all__ = ["LogicRun", "attach", "instance_info", "names"]
