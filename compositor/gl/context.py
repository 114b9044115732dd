"""GL contexts: a standalone EGL one (headless, the default) or a window's.

Headless rendering uses ``moderngl.create_standalone_context(backend="egl")``:
Mesa's llvmpipe on a machine without a GPU, the GPU's driver elsewhere. A
glfw window's context (GL 3.3+ core, made current by the caller) is wrapped
with :meth:`GLContext.from_current`; its default framebuffer is then
:attr:`GLContext.screen`, and a graph compiled with ``target=ctx.screen``
renders its output there instead of to an offscreen texture. Both paths run
the same executor.

:attr:`GLContext.is_software` is True for Mesa's software rasterisers
(llvmpipe, softpipe, swrast) and SwiftShader, whose GL timer queries do not
measure the work: the executor then times passes by fencing (see
:mod:`compositor.gl.timing`).
"""
from __future__ import annotations

import threading
from typing import Any

import moderngl

from compositor.errors import CompositorError
from compositor.gl.rawgl import RawGL
from compositor.gl.tracker import ObjectTracker
from compositor.graph.textures import Limits

_SOFTWARE = ("llvmpipe", "softpipe", "swrast", "swiftshader", "software rasterizer")


def is_software_renderer(renderer: str) -> bool:
    """True for a ``GL_RENDERER`` string of a software rasteriser (see above)."""
    return any(s in renderer.lower() for s in _SOFTWARE)


class GLContextError(CompositorError):
    """No GL context could be made (no EGL, no display, too old a GL)."""


class GLContext:
    def __init__(self, ctx: moderngl.Context, *, standalone: bool) -> None:
        self.ctx = ctx
        self.standalone = standalone
        info = ctx.info
        self.renderer: str = str(info.get("GL_RENDERER", "?"))
        self.version: str = str(info.get("GL_VERSION", "?"))
        self.is_software = is_software_renderer(self.renderer)
        self.limits = Limits(
            max_texture_size=int(info.get("GL_MAX_TEXTURE_SIZE", 4096)),
            max_color_attachments=min(int(info.get("GL_MAX_COLOR_ATTACHMENTS", 4)),
                                      int(info.get("GL_MAX_DRAW_BUFFERS", 4))),
            max_texture_units=int(info.get("GL_MAX_TEXTURE_IMAGE_UNITS", 16)))
        self.raw = RawGL(ctx)
        self.tracker = ObjectTracker()
        self.screen: moderngl.Framebuffer | None = None if standalone else ctx.screen
        # moderngl restores "the bound framebuffer" after making objects; when
        # that one has been released the restore is a GL error. So after every
        # frame and before releasing framebuffers, this long-lived one is bound.
        if self.screen is not None:
            self.home = self.screen
        else:
            self._home_rb = ctx.renderbuffer((1, 1), 4)
            self.home = ctx.framebuffer([self._home_rb])
        self.home.use()
        self._released = False
        # Objects whose owner was garbage collected, released by collect().
        self._orphans: list[Any] = []

    # -- construction ------------------------------------------------------
    @classmethod
    def standalone(cls, backend: str = "egl") -> "GLContext":
        try:
            ctx = moderngl.create_standalone_context(backend=backend, require=330)
        except Exception as exc:   # noqa: BLE001 - any failure here is the environment's
            raise GLContextError(f"cannot create a standalone OpenGL 3.3 context through "
                                 f"{backend}: {exc}") from None
        return cls(ctx, standalone=True)

    @classmethod
    def from_current(cls) -> "GLContext":
        """Wrap the context current on this thread (a glfw window's)."""
        try:
            ctx = moderngl.create_context(require=330)
        except Exception as exc:   # noqa: BLE001
            raise GLContextError(f"no usable current OpenGL 3.3 context: {exc}") from None
        return cls(ctx, standalone=False)

    # -- checks ------------------------------------------------------------
    @property
    def error(self) -> str:
        return self.ctx.error

    def check(self, where: str) -> None:
        """Raise if GL recorded an error (a bug in this package, not the user's)."""
        err = self.ctx.error
        if err != "GL_NO_ERROR":
            raise RuntimeError(f"GL error {err} after {where}")

    def describe(self) -> dict:
        return {"renderer": self.renderer, "version": self.version,
                "software": self.is_software, "limits": self.limits.__dict__}

    def go_home(self) -> None:
        """Bind the context's long-lived framebuffer (see ``home``) and no
        program: a released program that is still current stays alive in GL
        (moderngl binds its program before every draw, so this is safe)."""
        self.home.use()
        if self.raw.available:
            self.raw.use_program(0)

    def defer_release(self, obj: Any) -> None:
        """Release ``obj`` (anything with ``release()``) at the next :meth:`collect`.

        For finalizers: the garbage collector runs them at any point on any
        thread, in the middle of another graph's frame too, where GL calls
        would disturb the bound state; list.append is atomic, GL waits.
        """
        self._orphans.append(obj)

    def collect(self) -> int:
        """Release what :meth:`defer_release` was given; the number released.
        Called where GL state is ours: before compiling and rendering."""
        n = 0
        while self._orphans:
            self._orphans.pop().release()
            n += 1
        return n

    def release(self) -> None:
        if not self._released:
            self._released = True
            if self.standalone:
                self.home.release()
                self._home_rb.release()
                self.ctx.release()


_shared: GLContext | None = None
_lock = threading.Lock()


def shared_context() -> GLContext:
    """One standalone context per process, made on first use.

    Making and destroying EGL contexts is slow and some drivers leak a little
    each time; tests, the CLI and :class:`compositor.Resources` share this one.
    """
    global _shared
    with _lock:
        if _shared is None or _shared._released:
            _shared = GLContext.standalone()
        return _shared
