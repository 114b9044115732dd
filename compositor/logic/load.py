"""Loading users' logic (and texture generators): a Python file or a module
that registers them when imported (``--logic FILE.py|MODULE``)."""
from __future__ import annotations

import importlib
import importlib.util
import sys
import traceback
from pathlib import Path

from compositor.errors import SourceLoc, UsageError
from compositor.logic.registry import LogicError, names

_LOADED: dict[str, object] = {}


def load(spec: str) -> list[str]:
    """Import ``spec`` (a ``.py`` file or a module name) once; return the
    compositor logics it registered. What it registers goes into the global
    registries (``compositor.logic``, ``compositor.textures``). An import that
    fails is one located error (the file's line, the exception's message)."""
    key = str(Path(spec).resolve()) if spec.endswith(".py") else spec
    if key in _LOADED:
        return []
    before = set(names())
    if spec.endswith(".py"):
        path = Path(spec)
        if not path.is_file():
            raise UsageError(f"--logic {spec}: no such file")
        mod_name = f"compositor_user_logic_{len(_LOADED)}_{path.stem}"
        module_spec = importlib.util.spec_from_file_location(mod_name, path)
        if module_spec is None or module_spec.loader is None:
            raise UsageError(f"--logic {spec}: not a Python file")
        module = importlib.util.module_from_spec(module_spec)
        sys.modules[mod_name] = module
        try:
            module_spec.loader.exec_module(module)
        except Exception as exc:
            sys.modules.pop(mod_name, None)
            raise _import_error(spec, exc, path) from None
    else:
        try:
            module = importlib.import_module(spec)
        except ModuleNotFoundError as exc:
            if exc.name and spec.startswith(exc.name):
                raise UsageError(f"--logic {spec}: no module named '{exc.name}' (give a "
                                 f"FILE.py or an importable module)") from None
            raise _import_error(spec, exc, None) from None
        except Exception as exc:
            raise _import_error(spec, exc, None) from None
    _LOADED[key] = module
    return sorted(set(names()) - before)


def _import_error(spec: str, exc: BaseException, path: Path | None) -> LogicError:
    loc = None
    if isinstance(exc, SyntaxError) and exc.filename:
        loc = SourceLoc(exc.filename, exc.lineno or 0, exc.offset or 0, (exc.text or "").rstrip())
        return LogicError(f"--logic {spec}: {exc.msg}", loc)
    frames = traceback.extract_tb(exc.__traceback__)
    mine = [f for f in frames if path is None or Path(f.filename).resolve() == path.resolve()]
    if mine:
        f = mine[-1]
        loc = SourceLoc(f.filename, f.lineno or 0, 1, (f.line or ""))
    return LogicError(f"--logic {spec} raised {type(exc).__name__}: {exc}", loc)
