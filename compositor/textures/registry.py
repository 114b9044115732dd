"""The registry of texture generators, and of generated textures assigned to
texture units that scripts leave empty."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Literal

import numpy as np

from compositor.errors import CompositorError, SourceLoc


@dataclass(frozen=True)
class TextureRequest:
    """What a generator is asked for: the texture's name and the viewport the
    graph is compiled for (OGRE's sample sizes ``DitherTex`` to it)."""

    name: str
    viewport: tuple[int, int]


@dataclass(eq=False)
class GeneratedTexture:
    """A generator's texture: ``pixels`` is H x W x C (``kind`` "2d") or
    D x H x W x C ("3d"), uint8, uint16 or float32, first row the top (v = 0,
    as OGRE's images); one channel is luminance (OGRE's PF_L8: it reads as
    (L, L, L, 1)). ``mipmaps``: OGRE's ``createManual(..., numMipmaps)`` with
    0 makes none, the usual choice for such textures."""

    pixels: np.ndarray
    kind: Literal["2d", "3d"] = "2d"
    mipmaps: bool = False

    @property
    def size(self) -> tuple[int, int]:
        return int(self.pixels.shape[-2]), int(self.pixels.shape[-3])


#: A generator: the request in, the texture out.
TextureGenerator = Callable[[TextureRequest], GeneratedTexture]

_GENERATORS: dict[str, TextureGenerator] = {}
#: (material, texture unit name) -> generated texture name.
_ASSIGNED: dict[tuple[str, str], str] = {}
_CACHE: dict[tuple[str, tuple[int, int]], GeneratedTexture] = {}
_DTYPES = (np.dtype(np.uint8), np.dtype(np.uint16), np.dtype(np.float32))


class TextureGeneratorError(CompositorError):
    """A generator raised, or returned something that is not a texture."""


def register(name: str, generator: TextureGenerator, *, replace: bool = False) -> None:
    """Make ``generator`` the texture called ``name`` wherever a texture unit
    names it and no file of that name exists. A second registration of one
    name is refused unless ``replace``."""
    if not name:
        raise ValueError("a generated texture needs a name")
    if not callable(generator):
        raise TypeError(f"texture generator for '{name}' is not callable: {generator!r}")
    if name in _GENERATORS and not replace and _GENERATORS[name] is not generator:
        raise ValueError(f"texture '{name}' already has a generator (pass replace=True)")
    _GENERATORS[name] = generator
    for key in [k for k in _CACHE if k[0] == name]:
        del _CACHE[key]


def unregister(name: str) -> None:
    _GENERATORS.pop(name, None)
    for key in [k for k in _CACHE if k[0] == name]:
        del _CACHE[key]
    for key in [k for k, v in _ASSIGNED.items() if v == name]:
        del _ASSIGNED[key]


def assign(material: str, unit: str, texture: str) -> None:
    """Give texture unit ``unit`` (its name in the script) of every pass of
    ``material`` the generated ``texture`` when the script names none, as
    OGRE's sample does in C++ (``TextureUnitState::setTexture``)."""
    _ASSIGNED[(material, unit)] = texture


def assigned(material: str, unit: str) -> str | None:
    """The generated texture assigned to ``material``'s unit ``unit``, if any."""
    name = _ASSIGNED.get((material, unit))
    return name if name in _GENERATORS else None


def is_generated(name: str) -> bool:
    return name in _GENERATORS


def names() -> list[str]:
    return sorted(_GENERATORS)


def generate(name: str, viewport: tuple[int, int], loc: SourceLoc | None = None
             ) -> GeneratedTexture:
    """The texture ``name`` for a graph of ``viewport`` size (made once per
    size); a generator that raises or returns a wrong array is an error that
    names the texture and what was wrong, located at the unit that uses it."""
    key = (name, (int(viewport[0]), int(viewport[1])))
    hit = _CACHE.get(key)
    if hit is not None:
        return hit
    gen = _GENERATORS.get(name)
    if gen is None:
        raise TextureGeneratorError(f"no generator for texture '{name}'; generated textures: "
                                    f"{', '.join(names()) or 'none'}", loc)
    try:
        tex = gen(TextureRequest(name, key[1]))
    except Exception as exc:       # a user's generator: its error, located, no traceback
        raise TextureGeneratorError(f"texture generator '{name}' raised "
                                    f"{type(exc).__name__}: {exc}", loc) from None
    _check(name, tex, loc)
    _CACHE[key] = tex
    return tex


def _check(name: str, tex: object, loc: SourceLoc | None) -> None:
    def bad(why: str) -> TextureGeneratorError:
        return TextureGeneratorError(f"texture generator '{name}' {why}", loc)

    if not isinstance(tex, GeneratedTexture):
        raise bad(f"returned {type(tex).__name__}, not a GeneratedTexture")
    p = tex.pixels
    if not isinstance(p, np.ndarray):
        raise bad(f"gave pixels of type {type(p).__name__}, not a numpy array")
    want = 4 if tex.kind == "3d" else 3
    if tex.kind not in ("2d", "3d"):
        raise bad(f"gave kind '{tex.kind}': 2d or 3d")
    if p.ndim != want or not 1 <= p.shape[-1] <= 4 or min(p.shape) < 1:
        shape = "D x H x W x C" if tex.kind == "3d" else "H x W x C"
        raise bad(f"gave pixels of shape {p.shape} for a {tex.kind} texture: {shape}, "
                  f"C 1 to 4")
    if p.dtype not in _DTYPES:
        raise bad(f"gave pixels of dtype {p.dtype}: uint8, uint16 or float32")
