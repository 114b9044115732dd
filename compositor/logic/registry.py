"""Compositor logic: OGRE's ``CompositorLogic`` and
``CompositorInstance::Listener``, in Python.

A script's ``compositor_logic NAME`` names a logic registered here. For each
compositor instance of a compiled graph whose technique names it, the logic's
:meth:`CompositorLogic.create_listener` is called once with the instance (its
name, the viewport size, its textures' sizes); the listener then hears, for
every ``render_quad`` pass of that instance:

- :meth:`Listener.notify_material_setup` once, before the pass first draws;
- :meth:`Listener.notify_material_render` every frame, just before it draws.

Before the first of those calls in each frame, :meth:`Listener.notify_frame_started`
hears the frame (:class:`FrameInfo`: its number and camera), what an OGRE listener
reads from ``Root::getNextFrameNumber`` and its viewport's camera.

Both get the pass's ``identifier`` (``identifier N`` in the script, 0 if
none) and a :class:`PassMaterial`, the pass's own copy of its material's
parameters (OGRE clones a quad's material per pass, so two passes of one
material can be given different values). What is set stays set for the
following frames.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Protocol

from compositor.errors import CompositorError


@dataclass(frozen=True)
class TextureInfo:
    """One of a compositor instance's textures, as compiled (pixels)."""

    name: str
    width: int
    height: int
    formats: tuple[str, ...]


@dataclass(frozen=True)
class CompositorInstance:
    """What a listener is made for: one compositor of a chain, compiled."""

    #: The compositor's name in the chain (``Name#2`` for its second use).
    name: str
    #: The logic's name, as the script gives it.
    logic: str
    viewport: tuple[int, int]
    textures: dict[str, TextureInfo] = field(default_factory=dict)


@dataclass(frozen=True)
class FrameInfo:
    """The frame a listener is about to draw passes of."""

    #: Frames the graph rendered before this one (0: its first frame).
    number: int
    #: The camera's world-to-view matrix, 4x4, row-major (OpenGL's view space).
    view_matrix: Any
    #: The camera's projection at the viewport's aspect ratio, 4x4, row-major.
    projection_matrix: Any


class PassMaterial(Protocol):
    """The parameters of one pass's copy of its material."""

    #: The material's name.
    name: str

    def set(self, uniform: str, value: Any, pass_index: int | None = None) -> None:
        """Set ``uniform`` (any value uniform of its programs, set in the
        script or not) in every pass of the material, or in pass
        ``pass_index`` only (OGRE's ``getPass(i)->getFragmentProgramParameters()``)."""
        ...

    def uniforms(self) -> list[str]:
        """The value uniforms that can be set."""
        ...


class Listener:
    """OGRE's ``CompositorInstance::Listener``; override what you need."""

    def notify_resources_created(self, instance: CompositorInstance) -> None:
        """The instance's textures exist (after every build, resizes included)."""

    def notify_frame_started(self, frame: FrameInfo) -> None:
        """Once per frame, before this instance's first pass of the frame draws."""

    def notify_material_setup(self, pass_id: int, material: PassMaterial) -> None:
        """Once per pass, before it first draws."""

    def notify_material_render(self, pass_id: int, material: PassMaterial) -> None:
        """Every frame, just before the pass draws."""


class CompositorLogic:
    """OGRE's ``CompositorLogic``: makes a listener per compositor instance."""

    def create_listener(self, instance: CompositorInstance) -> Listener:
        raise NotImplementedError


class _FactoryLogic(CompositorLogic):
    def __init__(self, factory: Callable[[CompositorInstance], Listener]) -> None:
        self.factory = factory

    def create_listener(self, instance: CompositorInstance) -> Listener:
        return self.factory(instance)


_LOGICS: dict[str, CompositorLogic] = {}


class LogicError(CompositorError):
    """A compositor logic raised, or is not one."""


def register(name: str, logic: CompositorLogic | Callable[[CompositorInstance], Listener],
             *, replace: bool = False) -> None:
    """Register ``logic`` as ``compositor_logic name`` (OGRE's
    ``CompositorManager::registerCompositorLogic``). ``logic`` is a
    :class:`CompositorLogic` or a callable taking a :class:`CompositorInstance`
    and returning a :class:`Listener` (a Listener subclass whose constructor
    takes the instance is one). A second registration of a name is refused
    unless ``replace``."""
    if not name or any(c.isspace() for c in name):
        raise ValueError(f"a compositor logic needs a name without spaces, got {name!r}")
    if not isinstance(logic, CompositorLogic):
        if not callable(logic):
            raise TypeError(f"compositor logic '{name}' is neither a CompositorLogic nor "
                            f"callable: {logic!r}")
        logic = _FactoryLogic(logic)
    old = _LOGICS.get(name)
    if old is not None and not replace:
        raise ValueError(f"compositor logic '{name}' is already registered "
                         f"(pass replace=True)")
    _LOGICS[name] = logic


def unregister(name: str) -> None:
    _LOGICS.pop(name, None)


def get(name: str) -> CompositorLogic | None:
    return _LOGICS.get(name)


def names() -> list[str]:
    """The registered logics' names, sorted."""
    return sorted(_LOGICS)
