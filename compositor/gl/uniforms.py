"""Packing values into the bytes a GL uniform takes, and fast writers.

Matrices arrive row-major (numpy ``M @ v`` convention, and OGRE's
``param_named ... matrix4x4`` order) and are uploaded column-major, as GL
expects without transposition; a ``mat3`` or ``mat2`` uniform takes the
upper-left block. Vectors and arrays are zero-padded when given fewer
values than the uniform holds; more values than it holds is an error, except
for auto constants (``truncate``), which OGRE cuts to the uniform's size
(``inverse_texture_size``, four values, on a ``vec2`` gives its first two).
"""
from __future__ import annotations

from typing import Callable

import numpy as np

_MATRIX_TYPES = {0x8B5A: 2, 0x8B5B: 3, 0x8B5C: 4}   # GL_FLOAT_MAT2/3/4
_SAMPLER_TYPES = set(range(0x8B5D, 0x8B65)) | {0x8DC1, 0x8DC4, 0x8DC5, 0x8DC8, 0x8DC9,
                                                  0x8DCA, 0x8DCC, 0x8DCF, 0x8DD2, 0x8DD7,
                                                  0x9108, 0x9109, 0x910A, 0x910B, 0x910C,
                                                  0x910D, 0x8DCB, 0x8DCD, 0x8DCE, 0x8DD1,
                                                  0x8DD4, 0x8DD6, 0x8DD0, 0x8DD5, 0x900C,
                                                  0x900D, 0x900E, 0x900F, 0x9058}


class PackError(ValueError):
    pass


def is_sampler(uniform) -> bool:
    return uniform.gl_type in _SAMPLER_TYPES


def describe(uniform) -> str:
    n = uniform.array_length
    base = uniform.fmt or "?"
    return f"{base}{f'[{n}]' if n > 1 else ''}"


def pack(uniform, value, row_major_matrices: bool = True, truncate: bool = False) -> bytes:
    """The bytes of ``value`` for ``uniform`` (a moderngl Uniform); ``truncate``
    drops the values beyond the uniform's size instead of refusing them."""
    fmt = uniform.fmt or "1f"
    kind = fmt[-1]
    dtype = {"f": np.float32, "i": np.int32, "I": np.uint32, "d": np.float64}.get(kind, np.float32)
    count = uniform.dimension * uniform.array_length
    order = _MATRIX_TYPES.get(uniform.gl_type)
    arr = np.asarray(value, dtype=np.float64)
    if order is not None:
        if arr.size == 16 and order != 4:
            arr = arr.reshape(4, 4)[:order, :order]
        elif arr.size == order * order:
            arr = arr.reshape(order, order)
        elif arr.size != count:
            raise PackError(f"a mat{order} takes {order * order} values, got {arr.size}")
        if arr.ndim == 2 and row_major_matrices:
            arr = arr.T
        flat = arr.reshape(-1)
    else:
        flat = arr.reshape(-1)
    if flat.size > count and truncate:
        flat = flat[:count]
    if flat.size > count:
        raise PackError(f"uniform {uniform.name} ({describe(uniform)}) takes {count} "
                        f"value{'s' if count != 1 else ''}, got {flat.size}")
    if flat.size < count:
        flat = np.concatenate([flat, np.zeros(count - flat.size)])
    if kind in "iI":
        flat = np.rint(flat)
    return flat.astype(dtype).tobytes()


def writer(uniform) -> Callable[[bytes], None]:
    """A function writing raw bytes to ``uniform`` with no per-call lookups."""
    from compositor.compat import uniform_writer

    return uniform_writer(uniform)
