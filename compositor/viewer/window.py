"""The glfw window and its OpenGL context, wrapped for the executor.

The window asks for an OpenGL 3.3+ core, forward-compatible context, made
through EGL when the platform offers it and through the native API (GLX)
otherwise. EGL first because headless rendering uses EGL too: a process that
has made an EGL context current (a test session, a notebook) cannot then
make a GLX context current (Mesa's GLX answers BadAccess and Xlib exits the
process), while two EGL contexts coexist; the EGL context that was current
before the window opened is made current again when it closes.

moderngl wraps the window's context through a loader that asks glfw for GL
entry points (``glfwGetProcAddress``), which works for either API; the
:class:`~compositor.gl.context.GLContext` made from it is what the executor
runs on, with the window's default framebuffer as ``screen``.

glfw is imported after imgui-bundle, which points the ``glfw`` package at
its own copy of the glfw library, so that one glfw lives in the process.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys
from typing import Any

from compositor.errors import CompositorError
from compositor.gl.context import GLContext


class WindowError(CompositorError):
    """No window: no display, glfw failed, or no OpenGL 3.3 core context."""


def glfw_module() -> Any:
    """The ``glfw`` package, loaded so that it shares imgui-bundle's library."""
    try:
        import imgui_bundle  # noqa: F401 - sets PYGLFW_LIBRARY before glfw loads
    except ImportError:
        pass
    try:
        import glfw
    except ImportError as exc:
        raise WindowError(f"the glfw package is not installed ({exc})") from None
    return glfw


class _Loader:
    """moderngl's loader interface (and RawGL's ``load``) over glfwGetProcAddress."""

    def __init__(self, glfw: Any) -> None:
        self._glfw = glfw

    def load_opengl_function(self, name: str) -> int:
        addr = self._glfw.get_proc_address(name)
        if not addr:
            return 0
        if isinstance(addr, int):
            return addr
        return ctypes.cast(addr, ctypes.c_void_p).value or 0

    load = load_opengl_function

    def release(self) -> None:
        pass


class _EglCurrent:
    """The EGL context current on this thread when the window opened (a
    headless one, say), made current again when the window closes, so that
    headless rendering in the same process goes on working."""

    _DRAW, _READ = 0x3059, 0x305A

    def __init__(self) -> None:
        self.saved = None
        name = ctypes.util.find_library("EGL")
        if not name:
            return
        try:
            egl = ctypes.CDLL(name)
            for fn in ("eglGetCurrentDisplay", "eglGetCurrentContext", "eglGetCurrentSurface"):
                getattr(egl, fn).restype = ctypes.c_void_p
            egl.eglGetCurrentSurface.argtypes = [ctypes.c_int]
            egl.eglMakeCurrent.argtypes = [ctypes.c_void_p] * 4
            egl.eglMakeCurrent.restype = ctypes.c_uint
        except (OSError, AttributeError):
            return
        self.egl = egl
        context = egl.eglGetCurrentContext()
        if context:
            self.saved = (egl.eglGetCurrentDisplay(), egl.eglGetCurrentSurface(self._DRAW),
                          egl.eglGetCurrentSurface(self._READ), context)

    def restore(self) -> None:
        if self.saved is not None:
            self.egl.eglMakeCurrent(*self.saved)
            self.saved = None


def _check_display() -> None:
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                 or os.environ.get("WAYLAND_DISPLAY")):
        raise WindowError("no display (DISPLAY is not set): run on a desktop, or under a "
                          "virtual X server, e.g. xvfb-run -a compositor view ...")


class Window:
    def __init__(self, size: tuple[int, int], title: str = "compositor view", *,
                 vsync: bool = True, visible: bool = True, api: str = "auto") -> None:
        _check_display()
        glfw = self.glfw = glfw_module()
        self._errors: list[str] = []
        glfw.set_error_callback(lambda code, text: self._errors.append(
            text.decode(errors="replace") if isinstance(text, bytes) else str(text)))
        if not glfw.init():
            raise WindowError("glfw could not start: " + ("; ".join(self._errors) or
                                                          "no reason given"))
        self._terminated = False
        self.handle = None
        self._previous = _EglCurrent()
        try:
            self.handle, self.api = self._create(size, title, visible, api)
            glfw.make_context_current(self.handle)
            self.vsync = vsync
            glfw.swap_interval(1 if vsync else 0)
            self.glctx = self._context()
        except BaseException:
            self.close()
            raise

    def _create(self, size: tuple[int, int], title: str, visible: bool, api: str):
        glfw = self.glfw
        apis = {"auto": [("egl", glfw.EGL_CONTEXT_API), ("native", glfw.NATIVE_CONTEXT_API)],
                "egl": [("egl", glfw.EGL_CONTEXT_API)],
                "native": [("native", glfw.NATIVE_CONTEXT_API)]}.get(api)
        if apis is None:
            raise WindowError(f"context API must be auto, egl or native, got '{api}'")
        w, h = size
        for name, value in apis:
            glfw.default_window_hints()
            for k, v in ((glfw.CONTEXT_VERSION_MAJOR, 3), (glfw.CONTEXT_VERSION_MINOR, 3),
                         (glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE),
                         (glfw.OPENGL_FORWARD_COMPAT, True), (glfw.CONTEXT_CREATION_API, value),
                         (glfw.VISIBLE, bool(visible)), (glfw.DEPTH_BITS, 24),
                         (glfw.SRGB_CAPABLE, False)):
                glfw.window_hint(k, v)
            handle = glfw.create_window(int(w), int(h), title, None, None)
            if handle:
                return handle, name
        raise WindowError("no window with an OpenGL 3.3 core context: "
                          + ("; ".join(self._errors[-len(apis):]) or "glfw gave no reason"))

    def _context(self) -> GLContext:
        import moderngl
        try:
            moderngl.init_context(_Loader(self.glfw))
            ctx = moderngl.get_context()
        except Exception as exc:   # noqa: BLE001 - the driver's own failure
            raise WindowError(f"moderngl cannot use the window's context: {exc}") from None
        if ctx.version_code < 330:
            raise WindowError(f"the window's OpenGL is {ctx.version_code // 100}."
                              f"{ctx.version_code % 100 // 10}; 3.3 core is needed")
        return GLContext(ctx, standalone=False)

    # -- events ------------------------------------------------------------
    def install(self, handler: Any) -> None:
        """Route the window's events to ``handler`` (an InputHandler)."""
        glfw, h = self.glfw, self.handle
        # pyglfw keeps a reference to each callable it is given.
        glfw.set_key_callback(h, lambda _w, k, sc, a, m: handler.key(k, sc, a, m))
        glfw.set_char_callback(h, lambda _w, c: handler.char(c))
        glfw.set_mouse_button_callback(h, lambda _w, b, a, m: handler.mouse_button(b, a, m))
        glfw.set_cursor_pos_callback(h, lambda _w, x, y: handler.cursor(x, y))
        glfw.set_scroll_callback(h, lambda _w, dx, dy: handler.scroll(dx, dy))
        glfw.set_window_focus_callback(h, lambda _w, f: handler.focus(bool(f)))
        glfw.set_framebuffer_size_callback(
            h, lambda _w, width, height: handler.framebuffer_size(width, height))

    def poll(self) -> None:
        self.glfw.poll_events()

    def wait(self, seconds: float) -> None:
        self.glfw.wait_events_timeout(seconds)

    # -- properties --------------------------------------------------------
    @property
    def size(self) -> tuple[int, int]:
        return tuple(self.glfw.get_window_size(self.handle))

    @property
    def framebuffer_size(self) -> tuple[int, int]:
        return tuple(self.glfw.get_framebuffer_size(self.handle))

    def should_close(self) -> bool:
        return bool(self.glfw.window_should_close(self.handle))

    def set_size(self, width: int, height: int) -> None:
        self.glfw.set_window_size(self.handle, int(width), int(height))

    def set_title(self, title: str) -> None:
        self.glfw.set_window_title(self.handle, title)

    def set_vsync(self, on: bool) -> None:
        self.glfw.swap_interval(1 if on else 0)
        self.vsync = on

    def swap(self) -> None:
        self.glfw.swap_buffers(self.handle)

    # -- end -----------------------------------------------------------------
    def close(self) -> None:
        """Destroy the window (its context with it) and stop glfw."""
        if self._terminated:
            return
        self._terminated = True
        glfw = self.glfw
        if self.handle is not None:
            glfw.make_context_current(None)
            glfw.destroy_window(self.handle)
            self.handle = None
        glfw.terminate()
        self._previous.restore()
