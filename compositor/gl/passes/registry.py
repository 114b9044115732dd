"""The registry of pass recorders, keyed by the pass kind.

A recorder turns one live pass of the graph into a :class:`Record`: a
closure that runs the pass each frame, made once when the graph is made
ready, with everything it can look up looked up then. The executor knows no
pass kind: it asks :func:`recorder_for` for each live pass and runs the
records in order. A new pass type is one module that calls
:func:`register` (``tests/gl/test_gl_pass_plugins.py`` registers a toy one
from the test and sees it run).

Built in, one module each: :mod:`.clear`, :mod:`.render_scene`,
:mod:`.render_quad`, :mod:`.compute`, :mod:`.stencil`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable, Protocol

import moderngl

from compositor.errors import GraphError
from compositor.gl.prepare import PreparedPass
from compositor.gl.renderstate import RenderState
from compositor.graph.model import PassNode

if TYPE_CHECKING:
    from compositor.gl.passes.context import PassContext


@dataclass(eq=False)
class Draw:
    """One draw call of a pass: a prepared material pass and its geometry."""

    pp: PreparedPass
    vao: moderngl.VertexArray
    state: RenderState
    masks: tuple
    mode: int = moderngl.TRIANGLES


@dataclass(eq=False)
class Record:
    """A live pass made ready: ``run`` does its GL work for one frame."""

    node: PassNode
    run: Callable[[], None]
    #: The draws ``run`` issues (render passes); empty for others.
    draws: list[Draw] = field(default_factory=list)


class Recorder(Protocol):
    def __call__(self, p: PassNode, pc: "PassContext") -> Record: ...


_RECORDERS: dict[str, Recorder] = {}


def register(kind: str, recorder: Recorder, *, replace: bool = False) -> None:
    """Make ``recorder`` the one that records passes of ``kind``. Registering
    a kind twice is an error unless ``replace`` (two modules claiming one
    kind is a bug, not a preference)."""
    if kind in _RECORDERS and not replace and _RECORDERS[kind] is not recorder:
        raise ValueError(f"pass kind '{kind}' already has a recorder "
                         f"({_RECORDERS[kind].__module__})")
    _RECORDERS[kind] = recorder


def unregister(kind: str) -> None:
    _RECORDERS.pop(kind, None)


def kinds() -> list[str]:
    return sorted(_RECORDERS)


def recorder_for(p: PassNode) -> Recorder:
    """The recorder of ``p``'s kind; an unknown kind is an error at the pass."""
    kind = pass_kind(p)
    rec = _RECORDERS.get(kind)
    if rec is None:
        raise GraphError(f"pass '{p.name}': no recorder for pass type '{kind}' (this executor "
                         f"runs {', '.join(kinds())})", p.loc)
    return rec


def pass_kind(p: PassNode) -> str:
    return p.kind
