"""``compositor_logic Temporal``: the per-frame state of temporal techniques.

Spatio-temporal sampling (GTAO's slices turned a little further every frame)
and temporal accumulation (SSAO/Post/Temporal: a history reprojected by last
frame's camera) need what OGRE keeps outside scripts: the frame number, last
frame's camera, and whether the history means anything. A compositor whose
technique says ``compositor_logic Temporal`` gets a listener that sets, in
each of its ``render_quad`` passes whose programs have them, every frame:

- ``cFrameIndex`` (float): the graph's frame number (0 on its first frame).
- ``cHistoryValid`` (float): 0 on the graph's first frame and on a camera cut
  (the history is last frame's, or nothing, and must not be blended), else 1.
- ``cPreviousFromCurrent`` (mat4): this frame's view space to last frame's,
  ``view_prev @ inverse(view_now)``; the identity when the history is not valid.

A cut is a change of projection (field of view, aspect, clip planes: pixels no
longer map to the same rays) or a view direction turned by more than
:data:`CUT_DEGREES` in one frame (reprojection would find next to nothing of
the history on screen, and what it finds at grazing angles is least trustworthy).
Moves short of that are the reprojection's to handle (its disocclusion test).

OGRE has no auto constant for last frame's matrices or the frame number
(``Root::getNextFrameNumber`` is C++); a listener is how OGRE's own samples
feed such values to a compositor's materials, so this is written as one.
"""
from __future__ import annotations

import math

import numpy as np

from compositor.logic.registry import (CompositorInstance, FrameInfo, Listener, PassMaterial,
                                       register)

#: A view direction turned by more than this in one frame is a cut (degrees).
CUT_DEGREES = 30.0

FRAME_INDEX = "cFrameIndex"
HISTORY_VALID = "cHistoryValid"
PREVIOUS_FROM_CURRENT = "cPreviousFromCurrent"
_UNIFORMS = (FRAME_INDEX, HISTORY_VALID, PREVIOUS_FROM_CURRENT)


def is_cut(view_prev: np.ndarray, proj_prev: np.ndarray, view_now: np.ndarray,
           proj_now: np.ndarray, cut_degrees: float = CUT_DEGREES) -> bool:
    """Whether last frame's history cannot be reprojected into this frame."""
    if not np.allclose(proj_prev, proj_now, rtol=1e-6, atol=1e-9):
        return True
    if not (np.isfinite(view_prev).all() and np.isfinite(view_now).all()):
        return True
    # row 2 of a view matrix is the camera's backward axis in world space
    fwd_prev = view_prev[2, :3] / max(float(np.linalg.norm(view_prev[2, :3])), 1e-30)
    fwd_now = view_now[2, :3] / max(float(np.linalg.norm(view_now[2, :3])), 1e-30)
    cos = float(np.clip(np.dot(fwd_prev, fwd_now), -1.0, 1.0))
    return math.degrees(math.acos(cos)) > cut_degrees


class TemporalListener(Listener):
    """Sets ``cFrameIndex``, ``cHistoryValid`` and ``cPreviousFromCurrent``."""

    def __init__(self, instance: CompositorInstance) -> None:
        self.instance = instance
        self._prev: tuple[np.ndarray, np.ndarray] | None = None
        self.frame_index = 0
        self.history_valid = 0.0
        self.previous_from_current = np.eye(4)
        self._cut_requested = False
        self._have: dict[int, set[str]] = {}
        #: Frames this listener restarted the history on (first frame, cuts).
        self.resets: list[int] = []

    def cut(self) -> None:
        """Treat the next frame as a cut (an application that knows it
        teleported the camera says so)."""
        self._cut_requested = True

    def notify_frame_started(self, frame: FrameInfo) -> None:
        view = np.asarray(frame.view_matrix, dtype=np.float64)
        proj = np.asarray(frame.projection_matrix, dtype=np.float64)
        prev = self._prev
        restart = prev is None or frame.number == 0 or self._cut_requested \
            or is_cut(prev[0], prev[1], view, proj)
        self._cut_requested = False
        self.frame_index = frame.number
        if restart:
            self.history_valid = 0.0
            self.previous_from_current = np.eye(4)
            self.resets.append(frame.number)
        else:
            self.history_valid = 1.0
            self.previous_from_current = prev[0] @ np.linalg.inv(view)
        self._prev = (view, proj)

    def notify_material_render(self, pass_id: int, material: PassMaterial) -> None:
        have = self._have.get(id(material))
        if have is None:
            have = self._have[id(material)] = set(material.uniforms())
        values = {FRAME_INDEX: float(self.frame_index), HISTORY_VALID: self.history_valid,
                  PREVIOUS_FROM_CURRENT: self.previous_from_current}
        for name in _UNIFORMS:
            if name in have:
                material.set(name, values[name])


register("Temporal", TemporalListener)
