"""Dear ImGui (imgui-bundle) on the browser's window: events in, draw lists out.

Input: the browser's own glfw callbacks feed ImGui through
:class:`~compositor.viewer.input.InputHandler`, which calls the ``*_event``
methods here (glfw key codes are mapped to ImGui keys). imgui-bundle's glfw
platform backend is not used: the handler must decide, per event, whether
the UI or the camera gets it, and tests drive the UI through the same path
with synthetic events.

Output: imgui-bundle's OpenGL 3 renderer (``imgui.backends.opengl3_*``). It
saves and restores every piece of GL state it touches (program, textures,
samplers, buffers, vertex array, blend, cull, depth, scissor, viewport), so
it does not disturb moderngl's objects; ``tests/viewer`` checks that a frame
drawn with the UI on top leaves the graph's output bit-identical. It runs
after the graph, into the window's framebuffer, and owns its few GL objects
(font atlas texture, one program, two buffers), which :meth:`Gui.shutdown`
deletes.

No ``imgui.ini`` is written: the panel's layout is the program's.
"""
from __future__ import annotations

from typing import Callable

from compositor.errors import CompositorError
from compositor.viewer.input import (MOD_ALT, MOD_CONTROL, MOD_SHIFT, MOD_SUPER,
                                     MOUSE_LEFT, MOUSE_MIDDLE, MOUSE_RIGHT)


#: glfw's modifier keys (left and right) -> their modifier bit.
_MODIFIER_KEYS = {340: MOD_SHIFT, 344: MOD_SHIFT, 341: MOD_CONTROL, 345: MOD_CONTROL,
                  342: MOD_ALT, 346: MOD_ALT, 343: MOD_SUPER, 347: MOD_SUPER}


class GuiError(CompositorError):
    """Dear ImGui could not be set up (imgui-bundle missing or its renderer failed)."""


def _imgui():
    try:
        from imgui_bundle import imgui
    except ImportError as exc:  # pragma: no cover - imgui-bundle is a dependency
        raise GuiError(f"imgui-bundle is not installed ({exc}); run without the UI "
                       f"(--no-ui) or install it") from None
    return imgui


def _key_map(imgui) -> dict[int, object]:
    """glfw key code -> ImGui key."""
    K = imgui.Key
    m: dict[int, object] = {}
    for i, ch in enumerate("abcdefghijklmnopqrstuvwxyz"):
        m[65 + i] = getattr(K, ch)
    for i in range(10):
        m[48 + i] = getattr(K, f"_{i}")
        m[320 + i] = getattr(K, f"keypad{i}")
    named = {32: "space", 39: "apostrophe", 44: "comma", 45: "minus", 46: "period",
             47: "slash", 59: "semicolon", 61: "equal", 91: "left_bracket", 92: "backslash",
             93: "right_bracket", 96: "grave_accent", 256: "escape", 257: "enter", 258: "tab",
             259: "backspace", 260: "insert", 261: "delete", 262: "right_arrow",
             263: "left_arrow", 264: "down_arrow", 265: "up_arrow", 266: "page_up",
             267: "page_down", 268: "home", 269: "end", 280: "caps_lock", 281: "scroll_lock",
             282: "num_lock", 283: "print_screen", 284: "pause", 330: "keypad_decimal",
             331: "keypad_divide", 332: "keypad_multiply", 333: "keypad_subtract",
             334: "keypad_add", 335: "keypad_enter", 336: "keypad_equal", 340: "left_shift",
             341: "left_ctrl", 342: "left_alt", 343: "left_super", 344: "right_shift",
             345: "right_ctrl", 346: "right_alt", 347: "right_super", 348: "menu"}
    for code, name in named.items():
        m[code] = getattr(K, name)
    for i in range(12):
        m[290 + i] = getattr(K, f"f{i + 1}")
    return m


class Gui:
    """One ImGui context and its renderer on the current GL context."""

    def __init__(self) -> None:
        imgui = _imgui()
        self.imgui = imgui
        self.context = imgui.create_context()
        io = imgui.get_io()
        io.set_ini_filename(None)
        # No keyboard navigation: with it ImGui claims the keyboard whenever
        # its window has focus, and the browser's keys would stop working.
        # Typing into a field (Ctrl+click on a slider) still claims it.
        io.config_flags &= ~imgui.ConfigFlags_.nav_enable_keyboard
        self._keys = _key_map(imgui)
        self._mods = {MOD_CONTROL: imgui.Key.mod_ctrl, MOD_SHIFT: imgui.Key.mod_shift,
                      MOD_ALT: imgui.Key.mod_alt, MOD_SUPER: imgui.Key.mod_super}
        self._buttons = {MOUSE_LEFT: 0, MOUSE_RIGHT: 1, MOUSE_MIDDLE: 2}
        self._held: set[int] = set()
        try:
            ok = imgui.backends.opengl3_init("#version 330")
        except Exception as exc:   # noqa: BLE001 - the renderer's own failure
            ok = False
            reason = str(exc)
        else:
            reason = "opengl3_init returned false"
        if not ok:
            imgui.destroy_context(self.context)
            raise GuiError(f"Dear ImGui's OpenGL 3 renderer could not start: {reason}")
        self._released = False
        self._in_frame = False

    # -- UIEvents ------------------------------------------------------------
    def key_event(self, key: int, down: bool, mods: int) -> None:
        io = self.imgui.get_io()
        bit = _MODIFIER_KEYS.get(key)
        if bit is not None:
            # Track modifier keys themselves: on X11 a modifier's own release
            # still reports it in ``mods``.
            if down:
                self._held.add(key)
            else:
                self._held.discard(key)
        held = 0
        for k in self._held:
            held |= _MODIFIER_KEYS[k]
        current = held if bit is not None else (held | mods)
        for b, k in self._mods.items():
            io.add_key_event(k, bool(current & b))
        k = self._keys.get(key)
        if k is not None:
            io.add_key_event(k, down)

    def char_event(self, codepoint: int) -> None:
        self.imgui.get_io().add_input_character(codepoint)

    def mouse_pos_event(self, x: float, y: float) -> None:
        self.imgui.get_io().add_mouse_pos_event(float(x), float(y))

    def mouse_button_event(self, button: int, down: bool) -> None:
        b = self._buttons.get(button)
        if b is not None:
            self.imgui.get_io().add_mouse_button_event(b, down)

    def scroll_event(self, dx: float, dy: float) -> None:
        self.imgui.get_io().add_mouse_wheel_event(float(dx), float(dy))

    def focus_event(self, focused: bool) -> None:
        self.imgui.get_io().add_focus_event(focused)

    def wants_keyboard(self) -> bool:
        return bool(self.imgui.get_io().want_capture_keyboard)

    def wants_mouse(self) -> bool:
        return bool(self.imgui.get_io().want_capture_mouse)

    # -- frames --------------------------------------------------------------
    def frame(self, dt: float, window_size: tuple[int, int], framebuffer_size: tuple[int, int],
              build: Callable[[], None]) -> None:
        """One UI frame: ``build`` makes the widgets, then they are drawn
        into the framebuffer that is bound (the window's)."""
        imgui = self.imgui
        io = imgui.get_io()
        w, h = window_size
        fw, fh = framebuffer_size
        io.display_size = imgui.ImVec2(float(max(w, 1)), float(max(h, 1)))
        io.display_framebuffer_scale = imgui.ImVec2(fw / max(w, 1), fh / max(h, 1))
        io.delta_time = max(float(dt), 1e-4)
        imgui.backends.opengl3_new_frame()
        imgui.new_frame()
        self._in_frame = True
        try:
            build()
        finally:
            imgui.render()
            self._in_frame = False
        imgui.backends.opengl3_render_draw_data(imgui.get_draw_data())

    def shutdown(self) -> None:
        if self._released:
            return
        self._released = True
        self.imgui.backends.opengl3_shutdown()
        self.imgui.destroy_context(self.context)
