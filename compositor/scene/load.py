"""Loading mesh files (anything trimesh reads) into a :class:`Scene`.

- Authored vertex normals are kept: trimesh is asked not to process the mesh
  (no merging, no re-ordering), OBJ objects are split so that a chunk's
  normals survive (trimesh drops the normals of a chunk whose faces do not all
  carry them), and only normals that are zero or not finite are repaired.
- Meshes without normals (STL, OFF, OBJ/PLY/glTF without them) are welded and
  given crease-angle normals (:mod:`compositor.scene.normals`): flat where the
  surface folds, smooth where it curves.
- Scene graphs (glTF nodes) are flattened to world space: each node's
  transform moves the positions, its inverse transpose the normals, and a
  mirroring transform re-winds the faces so counter-clockwise stays the front.
  Each geometry a node places becomes one Mesh, named after the node.
- Without a camera the scene is framed (:func:`compositor.scene.framing.frame_bounds`).
- OGRE's ``.mesh`` and ``.mesh.xml`` are read by :mod:`compositor.scene.ogremesh`
  (not trimesh): one Mesh per submesh, named after the submesh name table.

Materials: every Mesh keeps the material name its file gives (an OGRE
submesh's material, a glTF primitive's or an OBJ ``usemtl``'s material name;
``BaseWhite`` where the file names none), unless ``material`` names one for
all. At render time the names map to script materials of the same name; a
name no script defines is a warning naming it, and the mesh is drawn with
``BaseWhite`` (``Executor.scene_warnings``, printed by ``render``).

Every problem with the file is a :class:`MeshError` naming it.
"""
from __future__ import annotations

import functools
import io
import logging
from pathlib import Path

import numpy as np

from compositor.errors import CompositorError
from compositor.scene.camera import Camera
from compositor.scene.framing import frame_bounds
from compositor.scene.model import Mesh, Scene
from compositor.scene.normals import crease_normals, face_normals, smooth_normals, weld


class MeshError(CompositorError):
    """A mesh file that cannot be used: missing, unreadable, or without triangles."""

    def __init__(self, path: str | Path, message: str) -> None:
        self.path = str(path)
        super().__init__(f"mesh '{path}': {message}")


#: Extra trimesh options per format. OBJ: one mesh per ``o`` object (and per
#: material), so object names and per-object normals survive.
_LOAD_OPTIONS = {"obj": {"split_objects": True, "group_material": True}}


@functools.lru_cache(maxsize=1)
def _formats() -> tuple[str, ...]:
    import trimesh

    return tuple(sorted(trimesh.available_formats()))


def supported_formats() -> list[str]:
    """File extensions (without dot) that trimesh can read here."""
    return list(_formats())


def _file_type(name: str) -> str:
    lower = name.lower()
    for fmt in sorted(supported_formats(), key=len, reverse=True):   # "tar.gz" before "gz"
        if lower.endswith("." + fmt):
            return fmt
    return Path(lower).suffix.lstrip(".")


def load_mesh(path: str | Path, camera: Camera | None = None,
              material: str | None = None) -> Scene:
    """Load a mesh file into a Scene.

    ``material`` None keeps the material names of the file (see the module
    notes); a name draws every mesh with it. ``camera`` None frames the whole
    scene (fovy 45, near/far from its bounds).
    """
    path = Path(path)
    if not path.exists():
        raise MeshError(path, "no such file")
    if not path.is_file():
        raise MeshError(path, "not a file")
    fmt = None if _is_ogre(path.name) else _check_format(path, path.name)
    try:
        with path.open("rb") as fh:
            empty = not fh.read(4096).strip()
    except OSError as exc:
        raise MeshError(path, f"cannot read it: {exc.strerror or exc}") from None
    if empty:
        raise MeshError(path, "the file is empty")
    if fmt is None:
        return _load_ogre(path.read_bytes(), path, camera, material)
    return _load(str(path), fmt, path, camera, material)


def load_mesh_bytes(data: bytes, name: str, camera: Camera | None = None,
                    material: str | None = None, display: str | None = None) -> Scene:
    """Load a mesh from memory (a zip resource); ``name`` gives the format,
    ``display`` how messages name it. A glTF's external buffers cannot be
    resolved this way: use GLB in zips."""
    fmt = None if _is_ogre(name) else _check_format(display or name, name)
    if not data.strip():
        raise MeshError(display or name, "the file is empty")
    if fmt is None:
        return _load_ogre(data, Path(display or name), camera, material)
    return _load(io.BytesIO(data), fmt, Path(display or name), camera, material)


def _is_ogre(name: str) -> bool:
    lower = name.lower()
    return lower.endswith(".mesh") or lower.endswith(".mesh.xml")


def _load_ogre(data: bytes, path: Path, camera: Camera | None, material: str | None
               ) -> Scene:
    from compositor.scene.ogremesh import OgreMeshFormatError, read_mesh, read_mesh_xml

    try:
        om = (read_mesh_xml(data) if path.name.lower().endswith(".xml") else read_mesh(data))
    except OgreMeshFormatError as exc:
        raise MeshError(path, str(exc)) from None
    meshes: list[Mesh] = []
    for i, sm in enumerate(om.submeshes):
        vd = om.vertex_data(sm)
        if vd is None or "vertex" not in vd.attributes:
            continue
        tris = sm.triangles()
        if len(tris) == 0:
            continue
        name = sm.name or f"submesh{i}"
        if tris.max() >= vd.count:
            raise MeshError(path, f"submesh '{name}': an index refers to vertex "
                                  f"{int(tris.max())} of {vd.count}")
        mesh = _mesh_from_arrays(vd.attributes, tris, name, path,
                                 material if material is not None else sm.material)
        if mesh is not None:
            meshes.append(mesh)
    if not meshes:
        raise MeshError(path, "no triangles: no submesh holds a triangle list, strip or fan")
    scene = Scene(name=path.name.split(".")[0], meshes=meshes, source=str(path))
    scene.notes = list(om.notes)
    scene.camera = camera if camera is not None else frame_bounds(*scene.bounds())
    return scene


def _mesh_from_arrays(attrs: dict[str, np.ndarray], tris: np.ndarray, name: str, path: Path,
                      material: str) -> Mesh | None:
    """A Mesh of the vertices the triangles use, in the file's (world) space."""
    used = np.unique(tris)
    remap = np.full(int(used.max()) + 1, -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    f = remap[tris]
    v = attrs["vertex"][used, :3].astype(np.float64)
    if not np.all(np.isfinite(v)):
        raise MeshError(path, f"mesh '{name}': vertex positions are not finite (NaN or Inf)")
    uvs = attrs["uv0"][used, :2] if "uv0" in attrs else None
    extra = {k: a[used] for k, a in attrs.items() if k not in ("vertex", "normal", "uv0")}
    if "normal" in attrs:
        normals = attrs["normal"][used, :3].astype(np.float64)
        length = np.linalg.norm(normals, axis=1)
        bad = ~np.isfinite(length) | (length < 1e-12)
        normals = normals / np.where(bad, 1.0, length)[:, None]
        if np.any(bad):
            normals[bad] = smooth_normals(v, f)[bad]
    else:
        # crease-angle normals split vertices: carry every attribute along
        wf, first = weld(v, f, uvs)
        src, normals, f = crease_normals(v[first], wf)
        pick = first[src]
        v = v[pick]
        uvs = None if uvs is None else uvs[pick]
        extra = {k: a[pick] for k, a in extra.items()}
    return Mesh(name=name, vertices=v.astype(np.float32), normals=_unit32(normals),
                faces=f.astype(np.uint32),
                uvs=None if uvs is None else np.ascontiguousarray(uvs, dtype=np.float32),
                material=material,
                attributes={k: np.ascontiguousarray(a, dtype=np.float32)
                            for k, a in extra.items()})


def _check_format(display: str | Path, name: str) -> str:
    fmt = _file_type(name)
    if fmt not in supported_formats():
        raise MeshError(display, f"unsupported mesh format '.{fmt}'; trimesh reads "
                                 + ", ".join("." + f for f in supported_formats()))
    return fmt


def _load(source: str | io.BytesIO, fmt: str, path: Path, camera: Camera | None,
          material: str | None) -> Scene:
    import trimesh

    if fmt in _TEXT_FORMATS:
        _check_text(source, fmt, path)
    options = dict(_LOAD_OPTIONS.get(fmt, {}))
    logger = logging.getLogger("trimesh")
    level = logger.level
    logger.setLevel(logging.ERROR)       # trimesh logs recoverable oddities as warnings
    try:
        # a path (not bytes) lets trimesh resolve a glTF's buffers and an OBJ's
        # materials next to the file
        loaded = trimesh.load(source, file_type=fmt, force="scene", process=False, **options)
    except Exception as exc:  # trimesh raises anything from ValueError to IndexError
        raise MeshError(path, f"cannot read it as .{fmt}: {type(exc).__name__}: {exc}") from None
    finally:
        logger.setLevel(level)
    meshes, others = _flatten(loaded, path, material)
    if not meshes:
        if others:
            raise MeshError(path, "no triangles: it holds only " + " and ".join(sorted(others)))
        raise MeshError(path, "empty mesh: no triangles")
    if not any(np.any(face_normals(m.vertices, m.faces)[1] > 0.0) for m in meshes):
        raise MeshError(path, "every triangle is degenerate (zero area)")
    scene = Scene(name=path.stem, meshes=meshes, source=str(path))
    scene.camera = camera if camera is not None else frame_bounds(*scene.bounds())
    return scene


#: Formats trimesh reads as text; it guesses the encoding of non-UTF-8 text
#: with charset_normalizer, which may be absent, so binary junk would end in
#: "No module named 'charset_normalizer'" rather than in what is wrong.
_TEXT_FORMATS = ("obj", "off")


def _check_text(source: str | io.BytesIO, fmt: str, path: Path) -> None:
    try:
        data = source.getvalue() if isinstance(source, io.BytesIO) else Path(source).read_bytes()
    except OSError as exc:
        raise MeshError(path, f"cannot read it: {exc.strerror or exc}") from None
    if b"\x00" in data:
        at = data.index(b"\x00")
        raise MeshError(path, f"not a text .{fmt} file: binary data (a NUL byte at offset {at})")
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise MeshError(path, f"not a UTF-8 text .{fmt} file: byte 0x{data[exc.start]:02x} at "
                              f"offset {exc.start}") from None


def _flatten(loaded, path: Path, material: str | None) -> tuple[list[Mesh], set[str]]:
    import trimesh

    meshes: list[Mesh] = []
    others: set[str] = set()
    graph = loaded.graph
    for node in graph.nodes_geometry:
        matrix, geom_name = graph[node]
        geom = loaded.geometry.get(geom_name)
        if isinstance(geom, trimesh.Trimesh):
            mesh = _world_mesh(geom, np.asarray(matrix, dtype=np.float64), str(node),
                               path, material if material is not None else _file_material(geom))
            if mesh is not None:
                meshes.append(mesh)
        elif isinstance(geom, trimesh.PointCloud):
            others.add("a point cloud (vertices without faces)")
        elif geom is not None:
            others.add("lines" if "path" in type(geom).__module__ else type(geom).__name__)
    return meshes, others


def _file_material(geom) -> str:
    """The material name a glTF primitive or an OBJ ``usemtl`` gives, else BaseWhite."""
    mat = getattr(getattr(geom, "visual", None), "material", None)
    name = getattr(mat, "name", None)
    return name if isinstance(name, str) and name.strip() else "BaseWhite"


def _authored_normals(geom) -> np.ndarray | None:
    """The normals the file gave, or None. trimesh keeps loaded normals in its
    cache and computes them on demand otherwise; only the cache tells which
    (there is no public flag), so look there and never trigger a computation."""
    from compositor.compat import cached_vertex_normals

    cached = cached_vertex_normals(geom)
    if cached is None:
        return None
    n = np.asarray(cached, dtype=np.float64)
    return n if n.shape == (len(geom.vertices), 3) else None


def _uvs(geom) -> np.ndarray | None:
    uv = getattr(getattr(geom, "visual", None), "uv", None)
    if uv is None:
        return None
    uv = np.asarray(uv, dtype=np.float64)
    return uv if uv.shape == (len(geom.vertices), 2) and np.all(np.isfinite(uv)) else None


def _world_mesh(geom, matrix: np.ndarray, name: str, path: Path, material: str
                ) -> Mesh | None:
    v = np.asarray(geom.vertices, dtype=np.float64).reshape(-1, 3)
    f = np.asarray(geom.faces, dtype=np.int64).reshape(-1, 3)
    if len(f) == 0:
        return None
    part = "" if name == path.name else f"mesh '{name}': "
    if f.min() < 0 or f.max() >= len(v):
        raise MeshError(path, f"{part}a face refers to a vertex that does not exist")
    if not np.all(np.isfinite(v)):
        raise MeshError(path, f"{part}vertex positions are not finite (NaN or Inf)")
    # only the vertices the faces use
    used = np.unique(f)
    if len(used) != len(v):
        remap = np.full(len(v), -1, dtype=np.int64)
        remap[used] = np.arange(len(used))
        keep_v, f = used, remap[f]
    else:
        keep_v = np.arange(len(v))
    normals = _authored_normals(geom)
    uvs = _uvs(geom)
    v = v[keep_v]
    normals = None if normals is None else normals[keep_v]
    uvs = None if uvs is None else uvs[keep_v]

    linear = matrix[:3, :3]
    det = float(np.linalg.det(linear))
    if not np.all(np.isfinite(matrix)) or abs(det) < 1e-300:
        raise MeshError(path, f"{part}its node's transform is singular or not finite")
    v = v @ linear.T + matrix[:3, 3]
    if det < 0.0:                       # a mirror turns counter-clockwise into clockwise
        f = f[:, [0, 2, 1]]

    if normals is None:
        # no normals in the file: weld the soup, crease-angle normals, split
        wf, first = weld(v, f, uvs)
        src, normals, f = crease_normals(v[first], wf)
        v = v[first][src]
        uvs = None if uvs is None else uvs[first][src]
    else:
        normals = normals @ np.linalg.inv(linear)      # n' = M^-T n, as row vectors
        length = np.linalg.norm(normals, axis=1)
        bad = ~np.isfinite(length) | (length < 1e-12)
        normals = normals / np.where(bad, 1.0, length)[:, None]
        if np.any(bad):
            normals[bad] = smooth_normals(v, f)[bad]
    return Mesh(name=name, vertices=v.astype(np.float32),
                normals=_unit32(normals), faces=f.astype(np.uint32),
                uvs=None if uvs is None else uvs.astype(np.float32), material=material)


def _unit32(n: np.ndarray) -> np.ndarray:
    n = np.asarray(n, dtype=np.float64)
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    return n.astype(np.float32)
