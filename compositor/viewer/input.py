"""Keyboard and mouse: raw window events to state changes and camera moves.

:class:`InputHandler` takes events with glfw's meaning (key codes, actions,
modifier bits, pixel positions with y down) and is called by the window's
callbacks and, unchanged, by tests. Every event goes to the UI first (when
one is attached); what the UI captures (typing in a field, dragging a slider,
the mouse over a panel) does not also move the camera. Releases of movement
keys always reach the camera, so a key released over the panel never sticks.

Key codes are glfw's (``glfw.KEY_*``), spelled out here so that the state
machine needs no window library; ``tests/viewer`` checks they agree.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Protocol

from compositor.viewer.camera import FlyCamera
from compositor.viewer.state import ViewerState


class Key:
    SPACE = 32
    C = 67
    MINUS = 45
    EQUAL = 61
    LEFT_BRACKET, RIGHT_BRACKET = 91, 93
    A, D, E, F, G, H, M, N, P, Q, R, S, T, V, W = (65, 68, 69, 70, 71, 72, 77, 78, 80, 81, 82,
                                                   83, 84, 86, 87)
    ESCAPE, ENTER, TAB, BACKSPACE = 256, 257, 258, 259
    RIGHT, LEFT, DOWN, UP, PAGE_UP, PAGE_DOWN = 262, 263, 264, 265, 266, 267
    F1, F5, F12 = 290, 294, 301
    KP_SUBTRACT, KP_ADD = 333, 334
    LEFT_SHIFT, LEFT_CONTROL, RIGHT_SHIFT, RIGHT_CONTROL = 340, 341, 344, 345


RELEASE, PRESS, REPEAT = 0, 1, 2
MOD_SHIFT, MOD_CONTROL, MOD_ALT, MOD_SUPER = 1, 2, 4, 8
MOUSE_LEFT, MOUSE_RIGHT, MOUSE_MIDDLE = 0, 1, 2


@dataclass(frozen=True)
class Binding:
    key: int
    shift: bool | None          # None: either
    action: str
    help: str


#: Discrete actions (on press and on auto-repeat for cycling keys).
BINDINGS: tuple[Binding, ...] = (
    Binding(Key.C, False, "next_chain", "C / Shift+C: next / previous chain or compositor of "
                                        "the scripts"),
    Binding(Key.C, True, "previous_chain", ""),
    Binding(Key.T, False, "next_technique", "T / Shift+T: next / previous technique"),
    Binding(Key.T, True, "previous_technique", ""),
    Binding(Key.F, False, "next_filter", "F / Shift+F: next / previous filter"),
    Binding(Key.F, True, "previous_filter", ""),
    Binding(Key.M, None, "toggle_modulate", "M: modulate the lit scene by the AO on/off"),
    Binding(Key.G, False, "next_debug_view", "G / Shift+G: G-buffer views (depth, normals, "
                                             "positions, off)"),
    Binding(Key.G, True, "previous_debug_view", ""),
    Binding(Key.N, False, "next_scene", "N / Shift+N: next / previous scene"),
    Binding(Key.N, True, "previous_scene", ""),
    Binding(Key.R, None, "reset_camera", "R: camera back to the scene's"),
    Binding(Key.BACKSPACE, None, "reset_params", "Backspace: parameters back to their defaults"),
    Binding(Key.P, None, "screenshot", "P or F12: screenshot (PNG)"),
    Binding(Key.F12, None, "screenshot", ""),
    Binding(Key.V, None, "toggle_vsync", "V: vsync on/off"),
    Binding(Key.TAB, None, "toggle_ui", "Tab: hide/show panel and overlay"),
    Binding(Key.F1, None, "toggle_help", "F1: this help"),
    Binding(Key.F5, None, "reload", "F5: reload every script and shader"),
    Binding(Key.RIGHT_BRACKET, None, "faster", "] / [ or mouse wheel: fly faster / slower"),
    Binding(Key.KP_ADD, None, "faster", ""),
    Binding(Key.EQUAL, None, "faster", ""),
    Binding(Key.LEFT_BRACKET, None, "slower", ""),
    Binding(Key.KP_SUBTRACT, None, "slower", ""),
    Binding(Key.MINUS, None, "slower", ""),
    Binding(Key.ESCAPE, None, "quit", "Esc: quit"),
)

#: Held keys that fly the camera.
MOVEMENT: dict[int, str] = {
    Key.W: "forward", Key.UP: "forward", Key.S: "back", Key.DOWN: "back",
    Key.A: "left", Key.LEFT: "left", Key.D: "right", Key.RIGHT: "right",
    Key.Q: "down", Key.PAGE_DOWN: "down", Key.E: "up", Key.PAGE_UP: "up",
}
MOVEMENT_HELP = ("W A S D (or arrows): fly; Q / E (PgDn / PgUp): down / up; "
                 "hold Shift: 4x, Ctrl: 1/4",
                 "drag with the left or right mouse button: look around")

#: Actions that repeat while their key is held (cycling through lists).
_REPEATING = {"next_chain", "previous_chain", "next_technique", "previous_technique", "next_filter", "previous_filter",
              "next_debug_view", "previous_debug_view", "next_scene", "previous_scene",
              "faster", "slower"}


def help_lines() -> list[str]:
    return [b.help for b in BINDINGS if b.help] + list(MOVEMENT_HELP)


class UIEvents(Protocol):
    """What the handler tells a UI layer (Dear ImGui) and asks it."""

    def key_event(self, key: int, down: bool, mods: int) -> None: ...
    def char_event(self, codepoint: int) -> None: ...
    def mouse_pos_event(self, x: float, y: float) -> None: ...
    def mouse_button_event(self, button: int, down: bool) -> None: ...
    def scroll_event(self, dx: float, dy: float) -> None: ...
    def focus_event(self, focused: bool) -> None: ...
    def wants_keyboard(self) -> bool: ...
    def wants_mouse(self) -> bool: ...


class InputHandler:
    def __init__(self, state: ViewerState, camera: FlyCamera, ui: UIEvents | None = None
                 ) -> None:
        self.state = state
        self.camera = camera
        self.ui = ui
        self.dragging: int | None = None        # mouse button held for looking
        self.cursor_pos: tuple[float, float] | None = None
        self._actions: dict[str, Callable[[], None]] = {
            "next_chain": lambda: state.cycle_chain(1),
            "previous_chain": lambda: state.cycle_chain(-1),
            # the preset's keys (the SSAO sample's picks answer them)
            "next_technique": lambda: state.pick("cycle_technique", 1),
            "previous_technique": lambda: state.pick("cycle_technique", -1),
            "next_filter": lambda: state.pick("cycle_filter", 1),
            "previous_filter": lambda: state.pick("cycle_filter", -1),
            "toggle_modulate": lambda: state.pick("toggle_modulate"),
            "next_debug_view": lambda: state.pick("cycle_debug_view", 1),
            "previous_debug_view": lambda: state.pick("cycle_debug_view", -1),
            "next_scene": lambda: state.cycle_scene(1),
            "previous_scene": lambda: state.cycle_scene(-1),
            "reset_camera": state.request_camera_reset,
            "reset_params": state.request_params_reset,
            "screenshot": state.request_screenshot,
            "toggle_vsync": state.toggle_vsync,
            "toggle_ui": state.toggle_ui,
            "toggle_help": state.toggle_help,
            "reload": state.request_reload,
            "faster": lambda: camera.change_speed(1),
            "slower": lambda: camera.change_speed(-1),
            "quit": state.request_quit,
        }

    # -- keyboard ----------------------------------------------------------
    def action_for(self, key: int, mods: int) -> str | None:
        shift = bool(mods & MOD_SHIFT)
        for b in BINDINGS:
            if b.key == key and (b.shift is None or b.shift == shift):
                return b.action
        return None

    def key(self, key: int, scancode: int, action: int, mods: int) -> None:
        """A glfw key event (``action``: RELEASE, PRESS or REPEAT)."""
        if self.ui is not None:
            self.ui.key_event(key, action != RELEASE, mods)
        if key in (Key.LEFT_SHIFT, Key.RIGHT_SHIFT):
            self.camera.fast = action != RELEASE
        elif key in (Key.LEFT_CONTROL, Key.RIGHT_CONTROL):
            self.camera.slow = action != RELEASE
        direction = MOVEMENT.get(key)
        if action == RELEASE:
            if direction is not None:
                self.camera.hold(direction, False)
            return
        if self.ui is not None and self.ui.wants_keyboard():
            return
        if mods & (MOD_ALT | MOD_SUPER):
            return          # leave window-manager and system shortcuts alone
        if direction is not None:
            if action == PRESS:
                self.camera.hold(direction, True)
            return
        name = self.action_for(key, mods)
        if name is None or (action == REPEAT and name not in _REPEATING):
            return
        self._actions[name]()

    def char(self, codepoint: int) -> None:
        if self.ui is not None:
            self.ui.char_event(codepoint)

    # -- mouse ---------------------------------------------------------------
    def mouse_button(self, button: int, action: int, mods: int) -> None:
        if self.ui is not None:
            self.ui.mouse_button_event(button, action == PRESS)
        if action == PRESS:
            if self.dragging is None and button in (MOUSE_LEFT, MOUSE_RIGHT) and not (
                    self.ui is not None and self.ui.wants_mouse()):
                self.dragging = button
        elif button == self.dragging:
            self.dragging = None

    def cursor(self, x: float, y: float) -> None:
        if self.ui is not None:
            self.ui.mouse_pos_event(x, y)
        last, self.cursor_pos = self.cursor_pos, (x, y)
        if self.dragging is not None and last is not None:
            self.camera.look(x - last[0], y - last[1])

    def scroll(self, dx: float, dy: float) -> None:
        if self.ui is not None:
            self.ui.scroll_event(dx, dy)
            if self.ui.wants_mouse():
                return
        if dy:
            self.camera.change_speed(dy)

    # -- window ----------------------------------------------------------------
    def focus(self, focused: bool) -> None:
        if self.ui is not None:
            self.ui.focus_event(focused)
        if not focused:
            self.camera.release_all()
            self.dragging = None

    def framebuffer_size(self, width: int, height: int) -> None:
        self.state.resize(width, height)
