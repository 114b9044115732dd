"""The optional extras of the package, and the one-line message when one is missing.

The core (``pip install ogre-compositor``) checks, dumps and renders scripts
and runs golden tests; each extra of ``pyproject.toml`` adds the packages of
one group of commands. A command states the extras it needs
(:func:`require`), so that it stops before any work with one line that says
what to install; a module of an extra imported deeper down (a command whose
need depends on its options) is caught by :func:`missing_extra` in the CLI.
"""
from __future__ import annotations

import importlib.util

from compositor.errors import CompositorError

#: The modules each extra provides (import names, not distribution names).
EXTRAS: dict[str, tuple[str, ...]] = {
    "eval": ("embreex", "skimage", "flip_evaluator", "matplotlib"),
    "viewer": ("glfw", "imgui_bundle"),
    "pytest": ("pytest", "pytest_regressions"),
    # only with --scheduler (compositor.eval.cluster checks it there)
    "dask": ("dask", "distributed"),
}

_EXTRA_OF = {module: extra for extra, modules in EXTRAS.items() for module in modules}


class MissingExtra(CompositorError):
    """A command needs an extra that is not installed; the message is the whole line."""

    def __init__(self, command: str, extra: str, module: str) -> None:
        super().__init__(f"compositor {command} needs the '{extra}' extra: "
                         f"pip install 'ogre-compositor[{extra}]'")
        self.command = command
        self.extra = extra
        self.module = module


def _installed(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def require(command: str, *extras: str) -> None:
    """Raise :class:`MissingExtra` for the first module of ``extras`` not installed."""
    for extra in extras:
        for module in EXTRAS[extra]:
            if not _installed(module):
                raise MissingExtra(command, extra, module)


def missing_extra(command: str, exc: ModuleNotFoundError) -> MissingExtra | None:
    """The :class:`MissingExtra` that ``exc`` means, or None when no extra provides
    the module (then it is a bug or a broken install, and the traceback stays)."""
    top = (exc.name or "").split(".")[0]
    extra = _EXTRA_OF.get(top)
    return None if extra is None else MissingExtra(command, extra, top)
