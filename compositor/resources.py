"""Resource groups: ``resources.cfg`` and flat name lookup, as OGRE does it.

A group is a list of locations (folders or zip files). Inside a group names
are flat: ``source CrytekFP.glsl`` finds the file in whichever location holds
it. As in OGRE a ``FileSystem`` location is not recursive; ``FileSystem=dir/**``
declares a recursive one (OGRE's ``recursive`` flag of addResourceLocation).

Two files of one name in one group are reported as a duplicate (OGRE keeps the
first and logs the clash; we keep the first and warn).
"""
from __future__ import annotations

import hashlib
import os
import zipfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import Iterator

from compositor.errors import ResourceNotFound, ScriptError, SourceLoc, UsageError

#: OGRE's script load order by extension (ScriptCompilerManager priorities).
SCRIPT_ORDER = (".program", ".material", ".particle", ".compositor", ".os", ".overlay")
#: The extensions our script compiler reads; ``.chain`` is our own.
SCRIPT_EXTENSIONS = (".program", ".material", ".compositor", ".chain")

DEFAULT_GROUP = "General"

#: Files a location may hold that are never resources: documentation beside
#: the media (every folder's README.md would otherwise clash in the flat
#: namespace) and hidden files (editor swap files, .DS_Store).
IGNORED_SUFFIXES = (".md",)


def is_ignored(name: str) -> bool:
    return name.startswith(".") or name.lower().endswith(IGNORED_SUFFIXES)


def data_root() -> Path:
    """Where the project's own scripts, shaders and media are.

    In a wheel they travel inside the package (``compositor/_data``); in a
    source checkout (editable install, or running from the tree) they are at
    the top of the repository.
    """
    here = Path(__file__).resolve().parent
    packaged = here / "_data"
    if (packaged / "resources.cfg").is_file():
        return packaged
    return here.parent


#: The token a user's resources.cfg writes for the package's own data folder
#: (``FileSystem=$COMPOSITOR_DATA/materials/**``), wherever pip put it.
DATA_TOKEN = "COMPOSITOR_DATA"


def expand_location(value: str) -> str:
    """A location path of resources.cfg with ``$COMPOSITOR_DATA`` (or
    ``${COMPOSITOR_DATA}``) replaced by :func:`data_root`, then environment
    variables and ``~`` expanded."""
    root = str(data_root())
    for token in ("${" + DATA_TOKEN + "}", "$" + DATA_TOKEN):
        value = value.replace(token, root)
    return os.path.expanduser(os.path.expandvars(value))


def default_resources_cfg() -> Path:
    return data_root() / "resources.cfg"


def default_samples_cfg() -> Path:
    return data_root() / "samples.cfg"


@dataclass(frozen=True)
class ResourceFile:
    """One file found in a group: its flat name and where it lives."""

    name: str
    location: "Location"
    member: str            # path inside the location (zip member or relative path)

    @property
    def display(self) -> str:
        """A path a user can open (or zip!member)."""
        return self.location.display_member(self.member)

    @property
    def path(self) -> Path | None:
        """The file on disk, None for a zip member."""
        if self.location.kind == "FileSystem":
            return self.location.path / self.member
        return None

    def read_bytes(self) -> bytes:
        return self.location.read(self.member)

    def read_text(self) -> str:
        return self.read_bytes().decode("utf-8", errors="replace")

    def digest(self) -> str:
        return hashlib.sha1(self.read_bytes()).hexdigest()

    def mtime_ns(self) -> int:
        return self.location.mtime_ns(self.member)


@dataclass
class Location:
    kind: str          # "FileSystem" | "Zip"
    path: Path
    recursive: bool = False
    loc: SourceLoc | None = None

    def display_member(self, member: str) -> str:
        if self.kind == "Zip":
            return f"{self.path}!{member}"
        return str(self.path / member)

    def __str__(self) -> str:
        return f"{self.kind}={self.path}" + ("/**" if self.recursive else "")

    def members(self) -> Iterator[str]:
        """Relative paths of the files at this location (sorted)."""
        if self.kind == "Zip":
            try:
                with zipfile.ZipFile(self.path) as zf:
                    names = [n for n in zf.namelist() if not n.endswith("/")]
            except (OSError, zipfile.BadZipFile):
                return
            yield from sorted(names)
            return
        if not self.path.is_dir():
            return
        if self.recursive:
            for root, dirs, files in os.walk(self.path):
                dirs.sort()
                rel = Path(root).relative_to(self.path)
                for f in sorted(files):
                    yield str(PurePosixPath(rel / f)) if str(rel) != "." else f
        else:
            for p in sorted(self.path.iterdir()):
                if p.is_file():
                    yield p.name

    def read(self, member: str) -> bytes:
        if self.kind == "Zip":
            with zipfile.ZipFile(self.path) as zf:
                return zf.read(member)
        return (self.path / member).read_bytes()

    def mtime_ns(self, member: str) -> int:
        try:
            if self.kind == "Zip":
                return self.path.stat().st_mtime_ns
            return (self.path / member).stat().st_mtime_ns
        except OSError:
            return 0


@dataclass
class ResourceGroup:
    name: str
    locations: list[Location] = field(default_factory=list)
    #: Duplicate-name warnings found while indexing.
    diagnostics: list[ScriptError] = field(default_factory=list)
    _index: dict[str, ResourceFile] | None = field(default=None, repr=False)
    #: Scripts whose flat name an earlier location already has: OGRE parses
    #: every script file of a group, so these are parsed too.
    _shadowed_scripts: list[ResourceFile] = field(default_factory=list, repr=False)

    def add_location(self, kind: str, path: Path | str, recursive: bool = False,
                     loc: SourceLoc | None = None) -> None:
        self.locations.append(Location(kind, Path(path), recursive, loc))
        self._index = None

    def rescan(self) -> None:
        """Forget the name index (files were added or removed)."""
        self._index = None

    def _build_index(self) -> dict[str, ResourceFile]:
        index: dict[str, ResourceFile] = {}
        self.diagnostics = []
        self._shadowed_scripts = []
        for location in self.locations:
            for member in location.members():
                name = PurePosixPath(member).name
                if is_ignored(name):
                    continue
                rf = ResourceFile(name, location, member)
                first = index.get(name)
                if first is not None and Path(name).suffix.lower() in SCRIPT_EXTENSIONS:
                    self._shadowed_scripts.append(rf)
                    continue
                if first is not None:
                    self.diagnostics.append(ScriptError(
                        f"duplicate resource '{name}' in group '{self.name}': "
                        f"{rf.display} (first found at {first.display}, which is used)",
                        SourceLoc(rf.display), severity="warning"))
                    continue
                index[name] = rf
        return index

    @property
    def index(self) -> dict[str, ResourceFile]:
        if self._index is None:
            self._index = self._build_index()
        return self._index

    def searched(self) -> list[str]:
        return [str(loc.path) for loc in self.locations]

    def find(self, name: str, loc: SourceLoc | None = None,
             what: str = "resource") -> ResourceFile:
        """The file of ``name`` (a flat name; a path part is ignored as OGRE does).

        Raises :class:`ResourceNotFound` listing the locations searched.
        Names with ``..`` or absolute paths never escape the group: only the
        final component is looked up.
        """
        flat = PurePosixPath(name.replace("\\", "/")).name
        rf = self.index.get(flat)
        if rf is None:
            raise ResourceNotFound(name, self.name, self.searched(), loc, what)
        return rf

    def exists(self, name: str) -> bool:
        return PurePosixPath(name.replace("\\", "/")).name in self.index

    def files(self, extensions: tuple[str, ...] | None = None) -> list[ResourceFile]:
        """Every file of the group, optionally filtered by extension."""
        out = list(self.index.values())
        if extensions is not None:
            out = [f for f in out if Path(f.name).suffix.lower() in extensions]
        return out

    def script_files(self) -> list[ResourceFile]:
        """The group's scripts in OGRE's load order (by extension, then name)."""
        order = {ext: i for i, ext in enumerate(SCRIPT_ORDER + (".chain",))}
        scripts = self.files(SCRIPT_EXTENSIONS) + list(self._shadowed_scripts)
        return sorted(scripts, key=lambda f: (order.get(Path(f.name).suffix.lower(), 99),
                                              f.name))


class ResourceConfig:
    """The parsed ``resources.cfg``: groups in file order."""

    def __init__(self, groups: dict[str, ResourceGroup], path: Path | None = None):
        self.groups = groups
        self.path = path

    @classmethod
    def parse(cls, path: Path | str) -> "ResourceConfig":
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except OSError as exc:
            raise UsageError(f"cannot read resource config '{path}': {exc.strerror}") from None
        base = path.parent
        groups: dict[str, ResourceGroup] = {}
        current = DEFAULT_GROUP
        for lineno, raw in enumerate(text.splitlines(), 1):
            line = raw.strip()
            if not line or line.startswith(("#", ";")):
                continue
            loc = SourceLoc(str(path), lineno, 1, raw)
            if line.startswith("["):
                if not line.endswith("]") or len(line) < 3:
                    raise ScriptError("expected a group header '[Name]'", loc)
                current = line[1:-1].strip()
                groups.setdefault(current, ResourceGroup(current))
                continue
            if "=" not in line:
                raise ScriptError(f"expected 'FileSystem=PATH' or 'Zip=PATH', got '{line}'", loc)
            key, value = (s.strip() for s in line.split("=", 1))
            kind = {"filesystem": "FileSystem", "zip": "Zip"}.get(key.lower())
            if kind is None:
                raise ScriptError(f"unknown location type '{key}'; expected FileSystem or Zip",
                                  loc)
            recursive = value.endswith("/**")
            if recursive:
                value = value[:-3]
            loc_path = Path(expand_location(value))
            if not loc_path.is_absolute():
                loc_path = base / loc_path
            groups.setdefault(current, ResourceGroup(current)).add_location(
                kind, loc_path.resolve(), recursive, loc)
        return cls(groups, path)

    @classmethod
    def from_paths(cls, paths: list[Path | str], group: str = DEFAULT_GROUP) -> "ResourceConfig":
        """A single group from folders (each recursive) and zip files."""
        g = ResourceGroup(group)
        for p in paths:
            p = Path(p).resolve()
            if p.is_file() and p.suffix.lower() == ".zip":
                g.add_location("Zip", p)
            elif p.is_file():
                # a single script: its folder, but only that file is a script of interest
                g.add_location("FileSystem", p.parent)
            else:
                g.add_location("FileSystem", p, recursive=True)
        return cls({group: g})


@dataclass
class SampleEntry:
    key: str
    value: str
    loc: SourceLoc


def parse_samples_cfg(path: Path | str) -> list[SampleEntry]:
    """``samples.cfg``: ``Key=Value`` lines (``SampleFolder``, ``SamplePlugin``,
    and our ``Scene=`` lines), comments with ``#``."""
    path = Path(path)
    entries = []
    for lineno, raw in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith(("#", ";", "[")):
            continue
        loc = SourceLoc(str(path), lineno, 1, raw)
        if "=" not in line:
            raise ScriptError(f"expected 'Key=Value', got '{line}'", loc)
        key, value = (s.strip() for s in line.split("=", 1))
        entries.append(SampleEntry(key, value, loc))
    return entries
