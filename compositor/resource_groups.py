"""Resource groups: ``resources.cfg`` and flat name lookup, as OGRE does it.

A group is a list of locations (folders or zip files). Inside a group names
are flat: ``source CrytekFP.glsl`` finds the file in whichever location holds
it. As in OGRE a ``FileSystem`` location is not recursive; ``FileSystem=dir/**``
declares a recursive one (OGRE's ``recursive`` flag of addResourceLocation).

Two files of one name in one group are reported as a duplicate (OGRE keeps the
first and logs the clash; we keep the first and warn).
"""
from __future__ import annotations

import errno
import hashlib
import os
import stat
import zipfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import Iterator

from compositor.errors import ResourceNotFound, ScriptError, SourceLoc, UsageError, clip

#: OGRE's script load order by extension (ScriptCompilerManager priorities).
SCRIPT_ORDER = (".program", ".material", ".particle", ".compositor", ".os", ".overlay")
#: The extensions our script compiler reads; ``.chain`` is our own.
SCRIPT_EXTENSIONS = (".program", ".material", ".compositor", ".chain")

DEFAULT_GROUP = "General"

#: Files a location may hold that are never resources: documentation beside
#: the media (every folder's README.md would otherwise clash in the flat
#: namespace) and hidden files (editor swap files, .DS_Store).
IGNORED_SUFFIXES = (".md",)

#: The largest resource read (a script, a GLSL file, a zip member inflated):
#: a bound on memory for hostile inputs (a zip bomb, /dev/zero) far above any
#: real script or shader.
MAX_FILE_BYTES = 256 * 1024 * 1024
#: Files and folders one location may hold: ``FileSystem=/**`` would walk the
#: whole disk. OGRE's sample media are about 3,000.
MAX_LOCATION_ENTRIES = 200_000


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

    def problem(self) -> str | None:
        """Why this location cannot be read at all, or None."""
        try:
            st = self.path.stat()
        except OSError as exc:
            if not self.path.exists():
                what = "zip file" if self.kind == "Zip" else "folder"
                return f"{what} '{self.path}' does not exist"
            return f"cannot read '{self.path}': {exc.strerror or exc}"
        if self.kind == "Zip":
            if stat.S_ISDIR(st.st_mode):
                return f"'{self.path}' is a folder, not a zip file (use FileSystem= for a folder)"
            if not stat.S_ISREG(st.st_mode):
                return f"'{self.path}' is not a regular file"
            try:
                with zipfile.ZipFile(self.path):
                    pass
            except OSError as exc:
                return f"cannot read zip file '{self.path}': {exc.strerror or exc}"
            except Exception as exc:   # noqa: BLE001 - a damaged zip raises many kinds
                return f"'{self.path}' is not a readable zip file ({clip(str(exc), 200)})"
            return None
        if stat.S_ISREG(st.st_mode):
            return f"'{self.path}' is a file, not a folder (a location is a folder or a zip)"
        if not stat.S_ISDIR(st.st_mode):
            return f"'{self.path}' is not a folder (a FIFO, device or socket)"
        return None

    def members(self, skipped: list[tuple[str, str]] | None = None) -> Iterator[str]:
        """Relative paths of the files at this location (sorted).

        Only regular files are resources. A symbolic link (to a file or a
        folder) is followed only when its target is inside the location, so a
        location never serves a file from elsewhere (``p.material ->
        /etc/passwd``); FIFOs, devices and sockets are never read. What is
        left out is appended to ``skipped`` as (member, reason).
        """
        if self.kind == "Zip":
            try:
                with zipfile.ZipFile(self.path) as zf:
                    names = [n for n in zf.namelist() if not n.endswith("/")]
            except Exception:   # noqa: BLE001 - reported once by problem()
                return
            yield from sorted(names)
            return
        if not self.path.is_dir():
            return
        budget = [MAX_LOCATION_ENTRIES]
        yield from self._walk(self.path, "", {os.path.realpath(self.path)}, skipped, budget)
        if budget[0] < 0:
            _skip(skipped, ".", f"the location holds more than {MAX_LOCATION_ENTRIES:,} files "
                                f"and folders; the rest are not listed (is it the right "
                                f"folder?)")

    def _walk(self, folder: Path, prefix: str, visited: set[str],
              skipped: list[tuple[str, str]] | None, budget: list[int]) -> Iterator[str]:
        try:
            entries = sorted(os.scandir(folder), key=lambda e: e.name)
        except OSError:
            return
        subfolders = []
        for e in entries:
            budget[0] -= 1
            if budget[0] < 0:
                return
            rel = prefix + e.name
            if is_ignored(e.name):
                continue
            try:
                if e.is_symlink():
                    real = os.path.realpath(e.path)
                    if not self._inside(real):
                        _skip(skipped, rel, "a symbolic link to a path outside the location "
                                            "is not followed")
                        continue
                    st = os.stat(real)
                else:
                    st = e.stat(follow_symlinks=False)
            except OSError as exc:
                _skip(skipped, rel, f"cannot read: {exc.strerror or exc}")
                continue
            if stat.S_ISDIR(st.st_mode):
                if self.recursive:
                    subfolders.append((e, rel))
            elif stat.S_ISREG(st.st_mode):
                yield rel
            else:
                _skip(skipped, rel, "not a regular file (a FIFO, device or socket); not read")
        for e, rel in subfolders:
            real = os.path.realpath(e.path)
            if real in visited:         # a link back to a folder already listed
                continue
            visited.add(real)
            yield from self._walk(Path(e.path), rel + "/", visited, skipped, budget)
            if budget[0] < 0:
                return

    def _inside(self, real: str) -> bool:
        root = os.path.realpath(self.path)
        return real == root or real.startswith(root.rstrip(os.sep) + os.sep)

    def read(self, member: str, limit: int | None = None) -> bytes:
        """The bytes of ``member``: at most ``limit`` (default
        :data:`MAX_FILE_BYTES`), streamed, never a whole oversized zip member
        in memory. Every failure is an OSError whose ``strerror`` says why."""
        limit = MAX_FILE_BYTES if limit is None else limit
        if self.kind == "Zip":
            return self._read_zip(member, limit)
        path = self.path / member
        real = os.path.realpath(path)
        if not self._inside(real):
            raise OSError(errno.EACCES, "a symbolic link to a path outside the location is "
                                        "not followed", str(path))
        # O_NONBLOCK: opening a FIFO put there since the listing must not hang
        fd = os.open(real, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0))
        with os.fdopen(fd, "rb") as f:
            st = os.fstat(fd)
            if not stat.S_ISREG(st.st_mode):
                raise OSError(errno.EINVAL, "not a regular file", str(path))
            if st.st_size > limit:
                raise OSError(errno.EFBIG, f"the file is {_size(st.st_size)}, over the "
                                           f"{_size(limit)} limit for a resource", str(path))
            data = f.read(limit + 1)
        if len(data) > limit:
            raise OSError(errno.EFBIG, f"the file is over the {_size(limit)} limit for a "
                                       f"resource", str(path))
        return data

    def _read_zip(self, member: str, limit: int) -> bytes:
        where = self.display_member(member)
        try:
            with zipfile.ZipFile(self.path) as zf:
                info = zf.getinfo(member)
                if info.flag_bits & 0x1:
                    raise OSError(errno.EACCES, "the zip member is encrypted; encrypted zips "
                                                "are not supported", where)
                if info.file_size > limit:
                    raise OSError(errno.EFBIG, f"the zip member inflates to "
                                               f"{_size(info.file_size)}, over the "
                                               f"{_size(limit)} limit for a resource", where)
                with zf.open(info) as f:
                    # the header's size can lie: never inflate past the limit
                    data = f.read(limit + 1)
        except OSError:
            raise
        except KeyError:
            raise OSError(errno.ENOENT, "no such member in the zip file", where) from None
        except Exception as exc:   # noqa: BLE001 - zlib.error, BadZipFile, EOFError, ...
            raise OSError(errno.EIO, f"cannot inflate the zip member ({clip(str(exc), 200)})",
                          where) from None
        if len(data) > limit:
            raise OSError(errno.EFBIG, f"the zip member inflates to over the {_size(limit)} "
                                       f"limit for a resource", where)
        return data

    def mtime_ns(self, member: str) -> int:
        try:
            if self.kind == "Zip":
                return self.path.stat().st_mtime_ns
            return (self.path / member).stat().st_mtime_ns
        except OSError:
            return 0


def _skip(skipped: list[tuple[str, str]] | None, member: str, reason: str) -> None:
    if skipped is not None:
        skipped.append((member, reason))


def _size(n: int) -> str:
    for unit, scale in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= scale:
            return f"{n / scale:.1f} {unit}"
    return f"{n} bytes"


@dataclass
class ResourceGroup:
    name: str
    locations: list[Location] = field(default_factory=list)
    #: Duplicate-name warnings and unreadable locations or files, found
    #: while indexing.
    diagnostics: list[ScriptError] = field(default_factory=list)
    #: Locations refused when the config was read (an empty path, a NUL).
    problems: list[ScriptError] = field(default_factory=list)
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
        self.diagnostics = list(self.problems)
        self._shadowed_scripts = []
        for location in self.locations:
            problem = location.problem()
            if problem is not None:
                self.diagnostics.append(ScriptError(
                    f"resource location of group '{self.name}': {problem}",
                    location.loc or SourceLoc(str(location.path))))
                continue
            skipped: list[tuple[str, str]] = []
            for member in location.members(skipped):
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
            for member, reason in skipped:
                self.diagnostics.append(ScriptError(
                    f"'{member}' is left out of group '{self.name}': {reason}",
                    SourceLoc(location.display_member(member))))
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
            group = groups.setdefault(current, ResourceGroup(current))
            vloc = SourceLoc(str(path), lineno, raw.find("=") + 2, raw)
            if not value or value == "/**":
                group.problems.append(ScriptError(
                    f"empty path after '{key}='; expected a folder or a zip file", vloc))
                continue
            if "\0" in value:
                group.problems.append(ScriptError(
                    "the path contains a NUL character", vloc))
                continue
            recursive = value.endswith("/**")
            if recursive:
                value = value[:-3]
            loc_path = Path(expand_location(value))
            if not loc_path.is_absolute():
                loc_path = base / loc_path
            group.add_location(kind, loc_path.resolve(), recursive, vloc)
        return cls(groups, path)

    @classmethod
    def from_paths(cls, paths: list[Path | str], group: str = DEFAULT_GROUP) -> "ResourceConfig":
        """A single group from folders (each recursive) and zip files."""
        g = ResourceGroup(group)
        for p in paths:
            p = Path(p)
            if p.is_file() and p.suffix.lower() == ".zip":
                g.add_location("Zip", p.resolve())
            elif p.is_file() or p.is_symlink() and not p.is_dir():
                # a single script: its folder (not the folder a link points
                # into), but only that file is a script of interest
                g.add_location("FileSystem", single_file_display(p).parent)
            else:
                g.add_location("FileSystem", p.resolve(), recursive=True)
        return cls({group: g})


def single_file_display(path: Path | str) -> Path:
    """How a file named on its own is displayed: its folder resolved, its
    own name kept (a link is not replaced by its target)."""
    p = Path(path)
    return p.absolute().parent.resolve() / p.name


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
