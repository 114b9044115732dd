"""The few raw GL entry points moderngl does not wrap.

moderngl keeps no list of live objects and has no call to detach one
attachment of a framebuffer; both are needed here: ``glIs*`` to cross-check
the executor's object accounting against the driver (the leak test), and
``glFramebufferTexture2D`` to leave an MRT slot empty when that surface is
not allocated. Function pointers come from the loader moderngl's context was
made with (glcontext's ``load``), else from glfw or EGL.
"""
from __future__ import annotations

import ctypes
import ctypes.util
from typing import Callable

GL_FRAMEBUFFER = 0x8D40
GL_COLOR_ATTACHMENT0 = 0x8CE0
GL_TEXTURE_2D = 0x0DE1
GL_FRAMEBUFFER_BINDING = 0x8CA6
GL_FRAMEBUFFER_COMPLETE = 0x8CD5
GL_READ_FRAMEBUFFER = 0x8CA8
GL_DRAW_FRAMEBUFFER = 0x8CA9
GL_READ_FRAMEBUFFER_BINDING = 0x8CAA
GL_DRAW_FRAMEBUFFER_BINDING = 0x8CA6
GL_COLOR_BUFFER_BIT = 0x4000
GL_NEAREST = 0x2600
GL_TEXTURE_WRAP_S = 0x2802
GL_TEXTURE_WRAP_T = 0x2803
GL_TEXTURE_WRAP_R = 0x8072
GL_MIRRORED_REPEAT = 0x8370
GL_DEPTH_STENCIL_ATTACHMENT = 0x821A
GL_DEPTH24_STENCIL8 = 0x88F0
GL_TEXTURE_BINDING_2D = 0x8069
GL_TEXTURE_MIN_FILTER = 0x2801
GL_TEXTURE_MAG_FILTER = 0x2800
GL_STENCIL_TEST = 0x0B90
GL_STENCIL_BUFFER_BIT = 0x0400
GL_FRONT = 0x0404
GL_BACK = 0x0405
GL_FRONT_AND_BACK = 0x0408

_u = ctypes.c_uint
_i = ctypes.c_int
_IS = ctypes.CFUNCTYPE(ctypes.c_ubyte, _u)


def _loader(ctx) -> Callable[[str], int] | None:
    from compositor.compat import gl_loader

    load = gl_loader(ctx)
    if load is not None:
        return load
    try:
        import glfw
        if glfw.get_current_context():
            return lambda name: ctypes.cast(glfw.get_proc_address(name), ctypes.c_void_p).value or 0
    except Exception:   # noqa: BLE001 - glfw missing or not initialised: try EGL
        pass
    lib = ctypes.util.find_library("EGL")
    if lib:
        egl = ctypes.CDLL(lib)
        egl.eglGetProcAddress.restype = ctypes.c_void_p
        egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
        return lambda name: egl.eglGetProcAddress(name.encode()) or 0
    return None


class RawGL:
    """Typed raw GL functions for one context; ``available`` is False when
    no loader could be found (then callers fall back to safe behaviour)."""

    def __init__(self, ctx) -> None:
        load = _loader(ctx)
        self.available = False
        self.stencil = False
        if load is None:
            return

        def fn(proto, name):
            addr = load(name)
            if not addr:
                raise OSError(name)
            return proto(addr)

        try:
            self.is_texture = fn(_IS, "glIsTexture")
            self.is_framebuffer = fn(_IS, "glIsFramebuffer")
            self.is_buffer = fn(_IS, "glIsBuffer")
            self.is_vertex_array = fn(_IS, "glIsVertexArray")
            self.is_program = fn(_IS, "glIsProgram")
            self.is_sampler = fn(_IS, "glIsSampler")
            self.is_query = fn(_IS, "glIsQuery")
            self.framebuffer_texture_2d = fn(ctypes.CFUNCTYPE(None, _u, _u, _u, _u, _i),
                                             "glFramebufferTexture2D")
            self.check_framebuffer_status = fn(ctypes.CFUNCTYPE(_u, _u),
                                               "glCheckFramebufferStatus")
            self._get_integerv = fn(ctypes.CFUNCTYPE(None, _u, ctypes.POINTER(_i)),
                                    "glGetIntegerv")
            self._bind_framebuffer = fn(ctypes.CFUNCTYPE(None, _u, _u), "glBindFramebuffer")
            self.use_program = fn(ctypes.CFUNCTYPE(None, _u), "glUseProgram")
            self._blit = fn(ctypes.CFUNCTYPE(None, _i, _i, _i, _i, _i, _i, _i, _i, _u, _u),
                            "glBlitFramebuffer")
            self.sampler_parameteri = fn(ctypes.CFUNCTYPE(None, _u, _u, _i),
                                         "glSamplerParameteri")
        except OSError:
            return
        self.available = True
        # Stencil state and depth-stencil textures (moderngl has neither);
        # optional: a GL without them only cannot run stencil passes.
        try:
            self._gen_textures = fn(ctypes.CFUNCTYPE(None, _i, ctypes.POINTER(_u)),
                                    "glGenTextures")
            self._delete_textures = fn(ctypes.CFUNCTYPE(None, _i, ctypes.POINTER(_u)),
                                       "glDeleteTextures")
            self._bind_texture = fn(ctypes.CFUNCTYPE(None, _u, _u), "glBindTexture")
            self._tex_storage_2d = fn(ctypes.CFUNCTYPE(None, _u, _i, _u, _i, _i),
                                      "glTexStorage2D")
            self._tex_parameteri = fn(ctypes.CFUNCTYPE(None, _u, _u, _i), "glTexParameteri")
            self.enable = fn(ctypes.CFUNCTYPE(None, _u), "glEnable")
            self.disable = fn(ctypes.CFUNCTYPE(None, _u), "glDisable")
            self.stencil_func_separate = fn(ctypes.CFUNCTYPE(None, _u, _u, _i, _u),
                                            "glStencilFuncSeparate")
            self.stencil_op_separate = fn(ctypes.CFUNCTYPE(None, _u, _u, _u, _u),
                                          "glStencilOpSeparate")
            self.stencil_mask = fn(ctypes.CFUNCTYPE(None, _u), "glStencilMask")
            self.clear_stencil = fn(ctypes.CFUNCTYPE(None, _i), "glClearStencil")
            self.clear = fn(ctypes.CFUNCTYPE(None, _u), "glClear")
            self.stencil = True
        except OSError:
            self.stencil = False

    def depth_stencil_texture(self, width: int, height: int) -> int:
        """A new GL_DEPTH24_STENCIL8 texture (immutable storage, nearest); its name."""
        name = _u(0)
        self._gen_textures(1, ctypes.byref(name))
        previous = self.get_integer(GL_TEXTURE_BINDING_2D)
        self._bind_texture(GL_TEXTURE_2D, name.value)
        self._tex_storage_2d(GL_TEXTURE_2D, 1, GL_DEPTH24_STENCIL8, width, height)
        self._tex_parameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST)
        self._tex_parameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST)
        self._bind_texture(GL_TEXTURE_2D, previous)
        return name.value

    def delete_texture(self, name: int) -> None:
        n = _u(name)
        self._delete_textures(1, ctypes.byref(n))

    def attach_depth_stencil(self, fbo_glo: int, texture: int) -> bool:
        """Attach a depth-stencil texture to a framebuffer; whether it is complete."""
        previous = self.get_integer(GL_FRAMEBUFFER_BINDING)
        self._bind_framebuffer(GL_FRAMEBUFFER, fbo_glo)
        self.framebuffer_texture_2d(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT,
                                    GL_TEXTURE_2D, texture, 0)
        ok = self.check_framebuffer_status(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE
        self._bind_framebuffer(GL_FRAMEBUFFER, previous)
        return ok

    def get_integer(self, pname: int) -> int:
        out = _i(0)
        self._get_integerv(pname, ctypes.byref(out))
        return out.value

    def detach_colour(self, fbo_glo: int, index: int) -> bool:
        """Leave colour attachment ``index`` of a framebuffer empty; returns
        whether the framebuffer is still complete. Writes of the fragment
        output at that location are then discarded (GL 4.1+ / ES 3.0 no
        longer require every draw buffer to have an image)."""
        previous = self.get_integer(GL_FRAMEBUFFER_BINDING)
        self._bind_framebuffer(GL_FRAMEBUFFER, fbo_glo)
        self.framebuffer_texture_2d(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + index,
                                    GL_TEXTURE_2D, 0, 0)
        ok = self.check_framebuffer_status(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE
        self._bind_framebuffer(GL_FRAMEBUFFER, previous)
        return ok

    def blit(self, src_glo: int, dst_glo: int, w: int, h: int) -> None:
        """Copy the (0, 0, w, h) colour rectangle of one framebuffer to another."""
        read0 = self.get_integer(GL_READ_FRAMEBUFFER_BINDING)
        draw0 = self.get_integer(GL_DRAW_FRAMEBUFFER_BINDING)
        self._bind_framebuffer(GL_READ_FRAMEBUFFER, src_glo)
        self._bind_framebuffer(GL_DRAW_FRAMEBUFFER, dst_glo)
        self._blit(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST)
        self._bind_framebuffer(GL_READ_FRAMEBUFFER, read0)
        self._bind_framebuffer(GL_DRAW_FRAMEBUFFER, draw0)

    def mirror(self, sampler_glo: int, axes: tuple[bool, ...]) -> None:
        """Mirrored-repeat addressing (u, v[, w]), which moderngl's Sampler cannot set."""
        for on, wrap in zip(axes, (GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R)):
            if on:
                self.sampler_parameteri(sampler_glo, wrap, GL_MIRRORED_REPEAT)

    def count_names(self, kind: str, upto: int) -> int:
        """How many names in 1..upto are live objects of ``kind`` for the driver."""
        test = {"texture": self.is_texture, "framebuffer": self.is_framebuffer,
                "buffer": self.is_buffer, "vertex_array": self.is_vertex_array,
                "program": self.is_program, "sampler": self.is_sampler,
                "query": self.is_query}[kind]
        return sum(1 for n in range(1, upto + 1) if test(n))
