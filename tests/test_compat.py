"""One test per private API call of compositor.compat, on the real libraries.

Each names the release the call was written for (compat.WRITTEN_FOR); under
another release (tools/check_drift.sh) a failure here says which call to
revisit, before a render or a parse fails somewhere deeper.
"""
from __future__ import annotations

import ctypes
import io
import struct

import numpy as np
import pytest
import trimesh
from lark import Lark
from lark.exceptions import UnexpectedCharacters

from compositor import compat
from compositor.gl.context import shared_context

GL_TEXTURE_WRAP_S = 0x2802
GL_MIRRORED_REPEAT = 0x8370


@pytest.fixture(scope="module")
def ctx():
    return shared_context().ctx


def test_written_for_names_each_package():
    assert set(compat.WRITTEN_FOR) == {"moderngl", "trimesh", "lark"}


def test_moderngl_uniform_writer(ctx):
    """moderngl 5.13.0: Context._write_uniform(program, location, type, length, size)."""
    prog = ctx.program(
        vertex_shader="#version 330\nuniform vec3 u[2];\nout vec3 v;\n"
                      "void main() { v = u[0] + u[1]; gl_Position = vec4(0); }",
        varyings=["v"])
    try:
        write = compat.uniform_writer(prog["u"])
        write(np.array([1, 2, 3, 4, 5, 6], np.float32).tobytes())
        assert prog["u"].value == [(1.0, 2.0, 3.0), (4.0, 5.0, 6.0)]
    finally:
        prog.release()


def test_moderngl_gl_loader(ctx):
    """moderngl 5.13.0 with glcontext 3: ctx.mglo._context.load(name) -> address."""
    load = compat.gl_loader(ctx)
    assert load is not None
    address = load("glGetString")
    assert isinstance(address, int) and address != 0
    get_string = ctypes.CFUNCTYPE(ctypes.c_char_p, ctypes.c_uint)(address)
    assert get_string(0x1F01).decode() == ctx.info["GL_RENDERER"]   # GL_RENDERER


def test_moderngl_sampler_name(ctx):
    """moderngl 5.13.0: Sampler._glo is the GL sampler name (it has no public glo)."""
    from compositor.gl.rawgl import RawGL

    sampler = ctx.sampler()
    try:
        name = compat.sampler_name(sampler)
        assert name > 0
        raw = RawGL(ctx)
        assert raw.available
        raw.mirror(name, (True, False))
        got = ctypes.c_int()
        fn = ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_uint, ctypes.POINTER(ctypes.c_int))(
            compat.gl_loader(ctx)("glGetSamplerParameteriv"))
        fn(name, GL_TEXTURE_WRAP_S, ctypes.byref(got))
        assert got.value == GL_MIRRORED_REPEAT
    finally:
        sampler.release()


def _ply(normals: bool) -> bytes:
    props = "property float x\nproperty float y\nproperty float z\n"
    if normals:
        props += "property float nx\nproperty float ny\nproperty float nz\n"
    head = (f"ply\nformat binary_little_endian 1.0\nelement vertex 3\n{props}"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n").encode()
    verts = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
    body = b"".join(struct.pack("<6f" if normals else "<3f",
                                *(v + ((0.0, 0.6, 0.8) if normals else ()))) for v in verts)
    return head + body + struct.pack("<B3i", 3, 0, 1, 2)


def test_trimesh_cached_vertex_normals():
    """trimesh 5.2.5: loaded normals sit in Trimesh._cache.cache; computed ones do not
    until asked for."""
    with_n = trimesh.load(io.BytesIO(_ply(True)), file_type="ply", process=False)
    got = compat.cached_vertex_normals(with_n)
    assert got is not None and np.allclose(got, [[0, 0.6, 0.8]] * 3)
    without = trimesh.load(io.BytesIO(_ply(False)), file_type="ply", process=False)
    assert compat.cached_vertex_normals(without) is None


GRAMMAR = r"""
start: item+
item: WORD "=" NUMBER ";"
WORD: /[a-z]+/
NUMBER: /[0-9]+/
%ignore " "
"""


def test_lark_line_counter_and_value_stack():
    """lark 1.3.1: InteractiveParser.lexer_thread.state.line_ctr (char_pos, feed) and
    InteractiveParser.parser_state.value_stack."""
    text = "a = 1; b = ?2; c = 3;"
    parser = Lark(GRAMMAR, parser="lalr", lexer="contextual")
    seen: list[tuple[int, list[str]]] = []

    def skip(e):
        if not isinstance(e, UnexpectedCharacters):
            return False
        counter = compat.line_counter(e.interactive_parser)
        seen.append((counter.char_pos, [str(v) for v in
                                        compat.value_stack(e.interactive_parser)]))
        counter.feed(text[counter.char_pos])        # step over the bad character
        return True

    tree = parser.parse(text, on_error=skip)
    assert seen and seen[0][0] == text.index("?")
    assert seen[0][1][-2:] == ["b", "="]             # the statement parsed so far
    assert [str(i.children[0]) for i in tree.children] == ["a", "b", "c"]
