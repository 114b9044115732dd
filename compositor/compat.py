"""Every use of a dependency's private API, in one place.

moderngl, trimesh and lark have no public way to do a few things this
project needs (write a uniform from bytes without a lookup per call, reach
the GL loader, name a sampler to raw GL, tell loaded normals from computed
ones, move lark's lexer past text it cannot read). Timer queries, once
``Query.mglo.begin()``, use moderngl's public ``with query:``, which makes
the same calls.
Each is one function here, with the version it was written for in
:data:`WRITTEN_FOR`, and one test in ``tests/test_compat.py`` that fails
when a release changes it, naming the function. A release that removes an
attribute makes the function raise :class:`CompatError` with the versions
instead of an ``AttributeError`` deep in a render.
"""
from __future__ import annotations

from functools import partial
from importlib import metadata
from typing import Any, Callable

#: The releases each private use was written for and tested with.
WRITTEN_FOR = {"moderngl": "5.13.0", "trimesh": "5.2.5", "lark": "1.3.1"}


class CompatError(RuntimeError):
    """A dependency no longer has the private attribute a function here uses."""


def _missing(package: str, what: str) -> CompatError:
    try:
        have = metadata.version(package)
    except metadata.PackageNotFoundError:
        have = "?"
    return CompatError(f"{package} {have} has no {what} (compositor.compat was written for "
                       f"{package} {WRITTEN_FOR[package]}); pin {package}=="
                       f"{WRITTEN_FOR[package]} or update compositor.compat")


# -- moderngl ---------------------------------------------------------------

def uniform_writer(uniform: Any) -> Callable[[bytes], None]:
    """A function writing raw bytes to a moderngl ``Uniform``, with none of the
    per-call lookups of ``Uniform.write`` (``Context._write_uniform``, moderngl 5.13)."""
    try:
        write = uniform.ctx._write_uniform
    except AttributeError:
        raise _missing("moderngl", "Context._write_uniform") from None
    return partial(write, uniform.program_obj, uniform.location, uniform.gl_type,
                   uniform.array_length, uniform.element_size)


def gl_loader(ctx: Any) -> Callable[[str], int] | None:
    """The GL function loader of a moderngl context made by glcontext
    (``ctx.mglo._context.load``, moderngl 5.13), or None for a context that
    has none (one made by the caller's own GL library)."""
    inner = getattr(getattr(ctx, "mglo", None), "_context", None)
    load = getattr(inner, "load", None)
    return load if callable(load) else None


def sampler_name(sampler: Any) -> int:
    """The GL name of a moderngl ``Sampler``, for the raw GL calls moderngl
    does not wrap (mirrored repeat). moderngl 5.13 keeps it as ``Sampler._glo``
    (``Framebuffer`` and ``Texture`` have a public ``glo``; a later release may
    give ``Sampler`` one too, which is then preferred)."""
    for attr in ("glo", "_glo"):
        name = getattr(sampler, attr, None)
        if isinstance(name, int):
            return name
    raise _missing("moderngl", "Sampler._glo")


# -- trimesh ----------------------------------------------------------------

def cached_vertex_normals(geom: Any) -> Any | None:
    """The vertex normals a trimesh ``Trimesh`` holds without computing them:
    the file's own normals, or None (``Trimesh._cache.cache``, trimesh 5.2;
    the ``vertex_normals`` property would compute them, and nothing public
    says which it did)."""
    try:
        cache = geom._cache.cache
    except AttributeError:
        raise _missing("trimesh", "Trimesh._cache.cache") from None
    return cache.get("vertex_normals")


# -- lark -------------------------------------------------------------------

def line_counter(interactive_parser: Any) -> Any:
    """The ``LineCounter`` of an interactive parser's lexer (its ``char_pos``
    and ``feed(text)``), to move the lexer past text it cannot tokenise
    (``InteractiveParser.lexer_thread.state.line_ctr``, lark 1.3)."""
    try:
        return interactive_parser.lexer_thread.state.line_ctr
    except AttributeError:
        raise _missing("lark", "InteractiveParser.lexer_thread.state.line_ctr") from None


def value_stack(interactive_parser: Any) -> list:
    """The LALR value stack of an interactive parser: the tokens and subtrees
    of the statement being parsed (``InteractiveParser.parser_state.value_stack``,
    lark 1.3)."""
    try:
        return interactive_parser.parser_state.value_stack
    except AttributeError:
        raise _missing("lark", "InteractiveParser.parser_state.value_stack") from None
