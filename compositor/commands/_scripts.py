"""Arguments shared by the commands that read scripts (check, dump, ...).

``[PATHS...]`` make one resource group (folders recursively, zip files,
single scripts: their folder, so that imports and references resolve);
``--resources CFG`` reads a ``resources.cfg``; with neither, the project's
own ``resources.cfg`` is used. ``--location DIR`` adds a folder (searched
recursively) or zip file to the General group of either, as for ``render``.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from compositor.errors import UsageError
from compositor.library import Library
from compositor.resource_groups import (DEFAULT_GROUP, ResourceConfig, ResourceGroup,
                                        default_resources_cfg, single_file_display)
from compositor.library.load import load_config


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("paths", nargs="*", metavar="PATH",
                        help="script files, folders (searched recursively) or zip files; "
                             "together they form one resource group")
    parser.add_argument("--resources", metavar="CFG", type=Path,
                        help="a resources.cfg (default: the project's own, when no PATH is "
                             "given)")
    parser.add_argument("--location", metavar="DIR", type=Path, action="append", default=[],
                        help="add a folder of your own scripts and shaders to the General "
                             "group (repeatable)")
    parser.add_argument("--no-cache", action="store_true",
                        help="compile every script, ignoring the cache of compiled scripts")


def resource_config(args: argparse.Namespace) -> ResourceConfig:
    cfg = _base_config(args)
    for loc in getattr(args, "location", []) or []:
        path = Path(loc).resolve()
        if not path.exists():
            raise UsageError(f"--location '{loc}' does not exist")
        group = cfg.groups.setdefault(DEFAULT_GROUP, ResourceGroup(DEFAULT_GROUP))
        if path.is_file() and path.suffix.lower() == ".zip":
            group.add_location("Zip", path)
        elif not path.is_dir():
            raise UsageError(f"--location '{loc}' is a file; a location is a folder or a .zip "
                             f"file")
        else:
            group.add_location("FileSystem", path, recursive=True)
    return cfg


def _base_config(args: argparse.Namespace) -> ResourceConfig:
    if args.paths and args.resources is not None:
        raise UsageError("give script PATHs or --resources CFG, not both")
    if args.paths:
        missing = [p for p in args.paths if not Path(p).exists()]
        if missing:
            raise UsageError("no such file or folder: " + ", ".join(missing))
        return ResourceConfig.from_paths([Path(p) for p in args.paths])
    cfg = args.resources if args.resources is not None else default_resources_cfg()
    if not Path(cfg).is_file():
        raise UsageError(f"resource config '{cfg}' does not exist")
    return ResourceConfig.parse(cfg)


def selected_files(args: argparse.Namespace) -> set[str] | None:
    """The script files named on the command line (None: all of the group)."""
    files = {str(single_file_display(p)) for p in args.paths if Path(p).is_file()
             and Path(p).suffix.lower() != ".zip"}
    return files or None


def load(args: argparse.Namespace) -> dict[str, Library]:
    return load_config(resource_config(args), cache=not args.no_cache)
