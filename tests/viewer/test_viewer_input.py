"""Raw key and mouse events to state changes and camera moves."""
from __future__ import annotations

import pytest

from compositor.scene.camera import Camera
from compositor.viewer.camera import FlyCamera
from compositor.viewer.input import (BINDINGS, MOD_ALT, MOD_SHIFT, MOUSE_LEFT, MOUSE_RIGHT,
                                     MOVEMENT, PRESS, RELEASE, REPEAT, InputHandler, Key,
                                     help_lines)
from compositor.ssao.choices import SampleChoices
from compositor.viewer.ssao_preset import SsaoPicks
from compositor.viewer.state import ViewerState


class FakeUI:
    """Records what the handler forwards; captures when told to."""

    def __init__(self) -> None:
        self.keyboard = False
        self.mouse = False
        self.events: list[tuple] = []

    def key_event(self, key, down, mods):
        self.events.append(("key", key, down))

    def char_event(self, c):
        self.events.append(("char", c))

    def mouse_pos_event(self, x, y):
        self.events.append(("pos", x, y))

    def mouse_button_event(self, b, down):
        self.events.append(("button", b, down))

    def scroll_event(self, dx, dy):
        self.events.append(("scroll", dx, dy))

    def focus_event(self, f):
        self.events.append(("focus", f))

    def wants_keyboard(self):
        return self.keyboard

    def wants_mouse(self):
        return self.mouse


@pytest.fixture
def handler():
    choices = SampleChoices(["HemisphereMC", "Crytek"], ["NoFilter", "BoxFilter"],
                            ["ShowDepth"], True, True)
    state = ViewerState.initial(SsaoPicks.initial(choices), ["cornell", "nave"], "cornell")
    return InputHandler(state, FlyCamera(Camera(), speed=1.0), FakeUI())


def tap(h, key, mods=0):
    h.key(key, 0, PRESS, mods)
    h.key(key, 0, RELEASE, mods)


def test_key_codes_are_glfws():
    from compositor.viewer.window import glfw_module
    glfw = glfw_module()
    for name in ("T", "F", "M", "G", "N", "R", "P", "V", "W", "A", "S", "D", "Q", "E", "ESCAPE",
                 "TAB", "BACKSPACE", "F1", "F5", "F12", "LEFT_BRACKET", "RIGHT_BRACKET",
                 "KP_ADD", "KP_SUBTRACT", "LEFT_SHIFT", "RIGHT_CONTROL", "UP", "PAGE_DOWN",
                 "MINUS", "EQUAL"):
        assert getattr(Key, name) == getattr(glfw, f"KEY_{name}"), name
    assert (PRESS, RELEASE, REPEAT) == (glfw.PRESS, glfw.RELEASE, glfw.REPEAT)
    assert (MOD_SHIFT, MOD_ALT) == (glfw.MOD_SHIFT, glfw.MOD_ALT)
    assert (MOUSE_LEFT, MOUSE_RIGHT) == (glfw.MOUSE_BUTTON_LEFT, glfw.MOUSE_BUTTON_RIGHT)


def test_keys_drive_the_state(handler):
    s = handler.state
    tap(handler, Key.T)
    assert s.picks.technique == "Crytek"
    tap(handler, Key.T, MOD_SHIFT)
    assert s.picks.technique == "HemisphereMC"
    tap(handler, Key.F)
    tap(handler, Key.M)
    tap(handler, Key.G)
    p = s.picks
    assert (p.filter, p.modulate, p.debug_view) == ("BoxFilter", True, "ShowDepth")
    tap(handler, Key.N)
    assert s.scene == "nave" and s.camera_reset_requested
    for key in (Key.P, Key.F12):
        tap(handler, key)
    assert s.screenshot_requests == 2
    tap(handler, Key.V)
    tap(handler, Key.TAB)
    tap(handler, Key.F1)
    assert (s.vsync, s.show_ui, s.show_help) == (False, False, True)
    tap(handler, Key.BACKSPACE)
    tap(handler, Key.F5)
    tap(handler, Key.R)
    assert s.params_reset_requested and s.reload_requested
    speed = handler.camera.speed
    tap(handler, Key.RIGHT_BRACKET)
    assert handler.camera.speed > speed
    tap(handler, Key.LEFT_BRACKET)
    assert handler.camera.speed == pytest.approx(speed)
    tap(handler, Key.ESCAPE)
    assert s.quit_requested


def test_only_cycling_keys_repeat(handler):
    s = handler.state
    handler.key(Key.T, 0, PRESS, 0)
    handler.key(Key.T, 0, REPEAT, 0)
    assert s.picks.technique == "HemisphereMC"     # two steps through two techniques
    handler.key(Key.M, 0, PRESS, 0)
    handler.key(Key.M, 0, REPEAT, 0)
    handler.key(Key.M, 0, REPEAT, 0)
    assert s.picks.modulate is True                 # a toggle does not repeat


def test_system_shortcuts_are_left_alone(handler):
    tap(handler, Key.T, MOD_ALT)
    assert handler.state.picks.technique == "HemisphereMC"


def test_movement_keys_hold_and_release(handler):
    cam = handler.camera
    handler.key(Key.W, 0, PRESS, 0)
    handler.key(Key.LEFT_SHIFT, 0, PRESS, MOD_SHIFT)
    assert cam.held == {"forward"} and cam.fast
    handler.key(Key.W, 0, RELEASE, MOD_SHIFT)
    handler.key(Key.LEFT_SHIFT, 0, RELEASE, 0)
    assert cam.held == set() and not cam.fast
    assert set(MOVEMENT.values()) == {"forward", "back", "left", "right", "up", "down"}


def test_the_ui_gets_every_event_and_keeps_what_it_captures(handler):
    ui, s, cam = handler.ui, handler.state, handler.camera
    ui.keyboard = True                              # typing into a field
    handler.key(Key.W, 0, PRESS, 0)
    tap(handler, Key.T)
    handler.char(ord("t"))
    assert s.picks.technique == "HemisphereMC" and cam.held == set()
    assert ("key", Key.T, True) in ui.events and ("char", ord("t")) in ui.events
    # A movement key held before the UI took the keyboard is still released.
    ui.keyboard = False
    handler.key(Key.W, 0, PRESS, 0)
    ui.keyboard = True
    handler.key(Key.W, 0, RELEASE, 0)
    assert cam.held == set()


def test_dragging_looks_unless_over_the_ui(handler):
    ui, cam = handler.ui, handler.camera
    ui.mouse = True
    handler.cursor(10, 10)
    handler.mouse_button(MOUSE_LEFT, PRESS, 0)
    handler.cursor(50, 10)
    handler.mouse_button(MOUSE_LEFT, RELEASE, 0)
    assert not cam.moved and ("button", MOUSE_LEFT, True) in ui.events
    ui.mouse = False
    handler.mouse_button(MOUSE_RIGHT, PRESS, 0)
    handler.cursor(60, 20)
    assert cam.moved and cam.yaw < 0 and cam.pitch < 0
    yaw = cam.yaw
    handler.mouse_button(MOUSE_RIGHT, RELEASE, 0)
    handler.cursor(200, 20)
    assert cam.yaw == yaw                           # released: moving no longer looks


def test_scroll_changes_speed_unless_over_the_ui(handler):
    cam, ui = handler.camera, handler.ui
    handler.scroll(0, 1)
    assert cam.speed == pytest.approx(1.25)
    ui.mouse = True
    handler.scroll(0, 1)
    assert cam.speed == pytest.approx(1.25) and ("scroll", 0, 1) in ui.events


def test_focus_loss_and_resize(handler):
    handler.key(Key.D, 0, PRESS, 0)
    handler.mouse_button(MOUSE_LEFT, PRESS, 0)
    handler.focus(False)
    assert handler.camera.held == set() and handler.dragging is None
    handler.framebuffer_size(640, 360)
    assert handler.state.size == (640, 360)


def test_without_a_ui():
    state = ViewerState.initial(SampleChoices(["A"], ["F"], [], True, False), ["x"], "x")
    h = InputHandler(state, FlyCamera(Camera()))
    tap(h, Key.TAB)
    h.scroll(0, -1)
    h.char(65)
    h.focus(True)
    assert state.show_ui is False and h.camera.speed < 1.0


def test_help_lists_every_documented_key():
    lines = help_lines()
    assert len(lines) == sum(1 for b in BINDINGS if b.help) + 2
    text = "\n".join(lines)
    for word in ("chain", "technique", "filter", "modulate", "G-buffer", "scene", "screenshot", "vsync",
                 "reload", "quit", "W A S D"):
        assert word in text


def test_c_cycles_the_chains():
    state = ViewerState.initial(SampleChoices(["A"], ["F"], [], True, False), ["x"], "x",
                                chains=["One", "Two"])
    h = InputHandler(state, FlyCamera(Camera()))
    tap(h, Key.C)
    assert state.custom_chain == "One"
    tap(h, Key.C, MOD_SHIFT)
    assert state.custom_chain == "Two"
