"""OGRE's mesh files: the binary ``.mesh`` (MeshSerializer v1.8 to v1.100, the
formats of OGRE 1.8 to 1.12) and the ``.mesh.xml`` of OgreXMLConverter.

What is read, per submesh: its vertex data (its own, or the mesh's shared
data), its index list (16 or 32 bit; triangle lists, strips and fans), its
material name and, from the submesh name table, its name. Every vertex
element OGRE's vertex declarations can hold is decoded to float32 by
semantic: position, normal, uv0..uv7 (the first two components; OGRE's
``uv0`` attribute), tangent (3 or 4 components, kept as 4), binormal and the
diffuse/specular colours (ARGB or ABGR packed bytes to RGBA floats).
Skeletons, bone assignments, poses, animations, LOD levels and edge lists
are skipped: OGRE draws the bind pose without a skeleton, and so does this
loader (a note says so).

The binary format is a stream of chunks (uint16 id, uint32 length that
includes the 6-byte header and the nested chunks); the file starts with an
id 0x1000 and a version string without a length. A chunk's children are
found the way OGRE's reader finds them: read chunk headers while the id is
one the parent may hold, skip what is not needed by its length, and stop at
the first id that belongs to the parent's parent. A file written big-endian
(id read as 0x0010) is read big-endian, as OGRE does.
"""
from __future__ import annotations

import struct
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

# chunk ids (OgreMeshFileFormat.h)
M_HEADER = 0x1000
M_MESH = 0x3000
M_SUBMESH = 0x4000
M_SUBMESH_OPERATION = 0x4010
M_SUBMESH_BONE_ASSIGNMENT = 0x4100
M_SUBMESH_TEXTURE_ALIAS = 0x4200
M_GEOMETRY = 0x5000
M_GEOMETRY_VERTEX_DECLARATION = 0x5100
M_GEOMETRY_VERTEX_ELEMENT = 0x5110
M_GEOMETRY_VERTEX_BUFFER = 0x5200
M_GEOMETRY_VERTEX_BUFFER_DATA = 0x5210
M_MESH_SKELETON_LINK = 0x6000
M_MESH_BONE_ASSIGNMENT = 0x7000
M_MESH_LOD_LEVEL = 0x8000
M_MESH_BOUNDS = 0x9000
M_SUBMESH_NAME_TABLE = 0xA000
M_SUBMESH_NAME_TABLE_ELEMENT = 0xA100
M_EDGE_LISTS = 0xB000
M_POSES = 0xC000
M_ANIMATIONS = 0xD000
M_TABLE_EXTREMES = 0xE000

_MESH_CHILDREN = {M_GEOMETRY, M_SUBMESH, M_MESH_SKELETON_LINK, M_MESH_BONE_ASSIGNMENT,
                  M_MESH_LOD_LEVEL, M_MESH_BOUNDS, M_SUBMESH_NAME_TABLE, M_EDGE_LISTS,
                  M_POSES, M_ANIMATIONS, M_TABLE_EXTREMES}
_SUBMESH_CHILDREN = {M_GEOMETRY, M_SUBMESH_OPERATION, M_SUBMESH_BONE_ASSIGNMENT,
                     M_SUBMESH_TEXTURE_ALIAS}
_GEOMETRY_CHILDREN = {M_GEOMETRY_VERTEX_DECLARATION, M_GEOMETRY_VERTEX_BUFFER}

#: The versions of OGRE 1.8 to 1.12 (MeshSerializer_v1.8, v1.10 of OGRE 1.9,
#: v1.100 of 1.10 to 1.12); their geometry and submesh chunks are the same.
VERSIONS = ("[MeshSerializer_v1.8]", "[MeshSerializer_v1.10]", "[MeshSerializer_v1.100]")

# VertexElementSemantic
VES_POSITION, VES_BLEND_WEIGHTS, VES_BLEND_INDICES, VES_NORMAL = 1, 2, 3, 4
VES_DIFFUSE, VES_SPECULAR, VES_TEXTURE_COORDINATES, VES_BINORMAL, VES_TANGENT = 5, 6, 7, 8, 9

#: VertexElementType -> (numpy dtype, components, normalised); the packed
#: colours (4, 10, 11) are handled apart.
_TYPES: dict[int, tuple[str, int, bool]] = {
    0: ("f4", 1, False), 1: ("f4", 2, False), 2: ("f4", 3, False), 3: ("f4", 4, False),
    5: ("i2", 1, False), 6: ("i2", 2, False), 7: ("i2", 3, False), 8: ("i2", 4, False),
    9: ("u1", 4, False),
    12: ("f8", 1, False), 13: ("f8", 2, False), 14: ("f8", 3, False), 15: ("f8", 4, False),
    16: ("u2", 1, False), 17: ("u2", 2, False), 18: ("u2", 3, False), 19: ("u2", 4, False),
    20: ("i4", 1, False), 21: ("i4", 2, False), 22: ("i4", 3, False), 23: ("i4", 4, False),
    24: ("u4", 1, False), 25: ("u4", 2, False), 26: ("u4", 3, False), 27: ("u4", 4, False),
    28: ("i1", 4, False), 29: ("i1", 4, True), 30: ("u1", 4, True),
    31: ("i2", 2, True), 32: ("i2", 4, True), 33: ("u2", 2, True), 34: ("u2", 4, True),
    36: ("f2", 1, False), 37: ("f2", 2, False), 38: ("f2", 3, False), 39: ("f2", 4, False),
}
VET_COLOUR, VET_COLOUR_ARGB, VET_COLOUR_ABGR = 4, 10, 11

# OperationType
OT_TRIANGLE_LIST, OT_TRIANGLE_STRIP, OT_TRIANGLE_FAN = 4, 5, 6
_OPERATIONS = {1: "point list", 2: "line list", 3: "line strip", 4: "triangle list",
               5: "triangle strip", 6: "triangle fan"}


class OgreMeshFormatError(ValueError):
    """The file is not a mesh this reader understands (the message says where)."""


@dataclass
class VertexData:
    """One vertex data block, decoded: attribute name -> (count, n) float32."""

    count: int
    attributes: dict[str, np.ndarray] = field(default_factory=dict)


@dataclass
class SubMeshData:
    material: str
    name: str = ""
    shared: bool = True
    vertex_data: VertexData | None = None
    indices: np.ndarray | None = None          # flat, as stored
    operation: int = OT_TRIANGLE_LIST

    def triangles(self) -> np.ndarray:
        """(M, 3) int64 triangles of the index list (or of the vertices in order)."""
        return triangles(self.indices, self.operation,
                         None if self.vertex_data is None else self.vertex_data.count)


@dataclass
class OgreMesh:
    version: str
    submeshes: list[SubMeshData]
    shared: VertexData | None = None
    skeleton: str = ""
    bounds: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None
    notes: list[str] = field(default_factory=list)

    def vertex_data(self, sm: SubMeshData) -> VertexData | None:
        return self.shared if sm.shared else sm.vertex_data


def triangles(indices: np.ndarray | None, operation: int, count: int | None) -> np.ndarray:
    idx = (np.asarray(indices, dtype=np.int64) if indices is not None and len(indices)
           else np.arange(count or 0, dtype=np.int64))
    if operation == OT_TRIANGLE_LIST:
        n = len(idx) // 3
        return idx[:n * 3].reshape(n, 3)
    if operation == OT_TRIANGLE_STRIP:
        if len(idx) < 3:
            return np.zeros((0, 3), np.int64)
        t = np.stack([idx[:-2], idx[1:-1], idx[2:]], axis=1)
        odd = np.arange(len(t)) % 2 == 1          # every other triangle turns the other way
        t[odd] = t[odd][:, [1, 0, 2]]
        return t
    if operation == OT_TRIANGLE_FAN:
        if len(idx) < 3:
            return np.zeros((0, 3), np.int64)
        return np.stack([np.full(len(idx) - 2, idx[0]), idx[1:-1], idx[2:]], axis=1)
    return np.zeros((0, 3), np.int64)


class _Reader:
    def __init__(self, data: bytes) -> None:
        self.data = data
        self.pos = 0
        self.end = "<"

    def need(self, n: int, what: str) -> None:
        if n < 0 or self.pos + n > len(self.data):
            raise OgreMeshFormatError(f"truncated at byte {self.pos}: {what} needs {n} bytes, "
                                      f"{len(self.data) - self.pos} left")

    def unpack(self, fmt: str, what: str) -> tuple:
        size = struct.calcsize(self.end + fmt)
        self.need(size, what)
        out = struct.unpack_from(self.end + fmt, self.data, self.pos)
        self.pos += size
        return out

    def u16(self, what: str) -> int:
        return self.unpack("H", what)[0]

    def u32(self, what: str) -> int:
        return self.unpack("I", what)[0]

    def boolean(self, what: str) -> bool:
        return self.unpack("B", what)[0] != 0

    def string(self, what: str) -> str:
        nl = self.data.find(b"\n", self.pos)
        if nl < 0:
            raise OgreMeshFormatError(f"truncated at byte {self.pos}: {what} has no end of line")
        s = self.data[self.pos:nl].decode("utf-8", errors="replace").rstrip("\r")
        self.pos = nl + 1
        return s

    def array(self, dtype: str, count: int, what: str) -> np.ndarray:
        dt = np.dtype(dtype).newbyteorder(self.end)
        self.need(count * dt.itemsize, what)
        out = np.frombuffer(self.data, dtype=dt, count=count, offset=self.pos)
        self.pos += count * dt.itemsize
        return out.astype(dt.newbyteorder("="))

    def chunk(self) -> tuple[int, int, int] | None:
        """(id, length, start) of the next chunk, or None at the end of the data."""
        if self.pos + 6 > len(self.data):
            return None
        start = self.pos
        cid, length = self.unpack("HI", "chunk header")
        return cid, length, start

    def skip(self, length: int, start: int, what: str) -> None:
        if length < 6 or start + length > len(self.data):
            raise OgreMeshFormatError(f"{what} chunk at byte {start} claims {length} bytes; "
                                      f"the file has {len(self.data) - start} from there")
        self.pos = start + length

    def children(self, allowed: set[int], parent_end: int):
        """Chunks while their id is in ``allowed``; the first other id is put back.
        A child must end inside its parent (``parent_end``)."""
        while self.pos + 6 <= parent_end:
            head = self.chunk()
            if head is None:
                return
            if head[0] not in allowed:
                self.pos = head[2]
                return
            cid, length, start = head
            if length < 6 or start + length > parent_end:
                where = ("the end of the file: truncated" if parent_end == len(self.data)
                         else f"the end of the chunk it is in (byte {parent_end})")
                raise OgreMeshFormatError(f"chunk 0x{cid:04x} at byte {start} claims {length} "
                                          f"bytes, past {where}")
            yield head


def read_mesh(data: bytes) -> OgreMesh:
    """Parse a binary ``.mesh``; raises :class:`OgreMeshFormatError`."""
    r = _Reader(data)
    if len(data) < 2:
        raise OgreMeshFormatError("too short to be an OGRE mesh")
    (first,) = struct.unpack_from("<H", data, 0)
    if first == 0x0010:
        r.end = ">"
    elif first != M_HEADER:
        raise OgreMeshFormatError(f"not an OGRE binary mesh (starts with 0x{first:04x}, "
                                  f"expected the header id 0x1000)")
    r.pos = 2
    version = r.string("the version string")
    if version not in VERSIONS:
        raise OgreMeshFormatError(f"mesh format {version or '(none)'} is not supported; this "
                                  f"reader reads {', '.join(VERSIONS)} (OGRE 1.8 to 1.12; "
                                  f"OgreMeshUpgrader converts older files)")
    mesh: OgreMesh | None = None
    while True:
        head = r.chunk()
        if head is None:
            break
        cid, length, start = head
        if cid == M_MESH and mesh is None:
            # OGRE never uses the mesh chunk's own length; its children must
            # still lie inside the file
            mesh = _read_mesh_chunk(r, version, min(start + length, len(data)))
        else:
            r.skip(length, start, f"0x{cid:04x}")
    if mesh is None:
        raise OgreMeshFormatError("the file holds no mesh chunk (0x3000)")
    return mesh


def _read_mesh_chunk(r: _Reader, version: str, end: int) -> OgreMesh:
    skeletal = r.boolean("skeletallyAnimated")
    mesh = OgreMesh(version, [])
    names: dict[int, str] = {}
    for cid, length, start in r.children(_MESH_CHILDREN, end):
        if cid == M_GEOMETRY:
            mesh.shared = _read_geometry(r, "shared geometry", start + length)
        elif cid == M_SUBMESH:
            mesh.submeshes.append(_read_submesh(r, len(mesh.submeshes), start + length))
        elif cid == M_MESH_SKELETON_LINK:
            mesh.skeleton = r.string("skeleton name")
        elif cid == M_MESH_BOUNDS:
            v = r.unpack("7f", "bounds")
            mesh.bounds = (v[0:3], v[3:6])
        elif cid == M_SUBMESH_NAME_TABLE:
            for _ in r.children({M_SUBMESH_NAME_TABLE_ELEMENT}, start + length):
                index = r.u16("submesh name index")
                names[index] = r.string("submesh name")
        else:
            r.skip(length, start, f"0x{cid:04x}")
    for i, sm in enumerate(mesh.submeshes):
        sm.name = names.get(i, "")
    if skeletal or mesh.skeleton:
        mesh.notes.append(f"skeleton '{mesh.skeleton}' ignored: the bind pose is drawn")
    for i, sm in enumerate(mesh.submeshes):
        if sm.shared and mesh.shared is None:
            raise OgreMeshFormatError(f"submesh {i} uses the shared vertices, and the mesh "
                                      f"has none")
    return mesh


def _read_submesh(r: _Reader, number: int, end: int) -> SubMeshData:
    what = f"submesh {number}"
    sm = SubMeshData(material=r.string(f"{what}: material name"))
    sm.shared = r.boolean(f"{what}: useSharedVertices")
    count = r.u32(f"{what}: index count")
    wide = r.boolean(f"{what}: indexes32Bit")
    sm.indices = r.array("u4" if wide else "u2", count, f"{what}: {count} indices")
    for cid, length, start in r.children(_SUBMESH_CHILDREN, end):
        if cid == M_GEOMETRY:
            sm.vertex_data = _read_geometry(r, f"{what}: geometry", start + length)
        elif cid == M_SUBMESH_OPERATION:
            sm.operation = r.u16(f"{what}: operation type")
        else:
            r.skip(length, start, f"{what}: 0x{cid:04x}")
    if not sm.shared and sm.vertex_data is None:
        raise OgreMeshFormatError(f"{what} has neither shared nor its own vertices")
    return sm


@dataclass
class _Element:
    source: int
    type: int
    semantic: int
    offset: int
    index: int


def _read_geometry(r: _Reader, what: str, end: int) -> VertexData:
    count = r.u32(f"{what}: vertex count")
    elements: list[_Element] = []
    buffers: dict[int, tuple[int, bytes]] = {}
    for cid, length, start in r.children(_GEOMETRY_CHILDREN, end):
        if cid == M_GEOMETRY_VERTEX_DECLARATION:
            for _ in r.children({M_GEOMETRY_VERTEX_ELEMENT}, start + length):
                elements.append(_Element(*r.unpack("5H", f"{what}: vertex element")))
        else:
            bind = r.u16(f"{what}: buffer bind index")
            size = r.u16(f"{what}: vertex size")
            head = r.chunk()
            if head is None or head[0] != M_GEOMETRY_VERTEX_BUFFER_DATA:
                raise OgreMeshFormatError(f"{what}: vertex buffer {bind} has no data chunk")
            if head[2] + head[1] > start + length or head[1] - 6 < count * size:
                raise OgreMeshFormatError(f"{what}: vertex buffer {bind} holds "
                                          f"{max(head[1] - 6, 0)} bytes, {count} vertices of "
                                          f"{size} need {count * size}")
            r.need(count * size, f"{what}: vertex buffer {bind}")
            buffers[bind] = (size, r.data[r.pos:r.pos + count * size])
            r.pos += count * size
    vd = VertexData(count)
    for e in elements:
        if e.source not in buffers:
            raise OgreMeshFormatError(f"{what}: a vertex element reads buffer {e.source}, "
                                      f"which the file does not have")
        stride, raw = buffers[e.source]
        name = _attribute_name(e)
        if name is None or name in vd.attributes:
            continue
        vd.attributes[name] = _decode(raw, stride, count, e, r.end, what)
    return vd


def _attribute_name(e: _Element) -> str | None:
    return {VES_POSITION: "vertex", VES_NORMAL: "normal", VES_TANGENT: "tangent",
            VES_BINORMAL: "binormal", VES_DIFFUSE: "colour", VES_SPECULAR: "secondary_colour",
            VES_TEXTURE_COORDINATES: f"uv{e.index}" if e.index < 8 else None,
            }.get(e.semantic)


def _decode(raw: bytes, stride: int, count: int, e: _Element, end: str, what: str
            ) -> np.ndarray:
    if e.type in (VET_COLOUR, VET_COLOUR_ARGB, VET_COLOUR_ABGR):
        width, dtype, comps, norm = 4, "u1", 4, True
    elif e.type in _TYPES:
        dtype, comps, norm = _TYPES[e.type]
        width = np.dtype(dtype).itemsize * comps
    else:
        raise OgreMeshFormatError(f"{what}: vertex element type {e.type} is not one OGRE 1.12 "
                                  f"defines")
    if e.offset + width > stride:
        raise OgreMeshFormatError(f"{what}: a vertex element at offset {e.offset} overruns "
                                  f"the vertex size {stride}")
    if e.type in (VET_COLOUR, VET_COLOUR_ARGB, VET_COLOUR_ABGR):
        # one uint32 in the file's byte order: 0xAARRGGBB (ARGB) or 0xAABBGGRR
        word = np.ndarray((count,), dtype=np.dtype("u4").newbyteorder(end), buffer=raw,
                          offset=e.offset, strides=(stride,)).astype(np.uint32)
        shifts = (16, 8, 0, 24) if e.type == VET_COLOUR_ARGB else (0, 8, 16, 24)
        return np.stack([(word >> s) & 0xFF for s in shifts], axis=1).astype(np.float32) / 255.0
    dt = np.dtype(dtype).newbyteorder(end)
    view = np.ndarray((count, comps), dtype=dt, buffer=raw, offset=e.offset,
                      strides=(stride, dt.itemsize))
    out = view.astype(np.float32)
    if norm:
        info = np.iinfo(dt)
        out = np.maximum(out / info.max, -1.0) if info.min < 0 else out / info.max
    return out


# ----------------------------------------------------------------------
# .mesh.xml
# ----------------------------------------------------------------------
_XML_OPS = {"triangle_list": OT_TRIANGLE_LIST, "triangle_strip": OT_TRIANGLE_STRIP,
            "triangle_fan": OT_TRIANGLE_FAN, "point_list": 1, "line_list": 2, "line_strip": 3}


def read_mesh_xml(data: bytes) -> OgreMesh:
    """Parse OgreXMLConverter's ``.mesh.xml``; raises :class:`OgreMeshFormatError`."""
    try:
        root = ET.fromstring(data)
    except ET.ParseError as exc:
        line, col = exc.position
        raise OgreMeshFormatError(f"line {line}, column {col + 1}: not well-formed XML "
                                  f"({exc.msg if hasattr(exc, 'msg') else exc})") from None
    if root.tag != "mesh":
        raise OgreMeshFormatError(f"the root element is <{root.tag}>, expected <mesh>")
    mesh = OgreMesh("xml", [])
    shared = root.find("sharedgeometry")
    if shared is not None:
        mesh.shared = _xml_geometry(shared, "sharedgeometry")
    subs = root.find("submeshes")
    for i, el in enumerate([] if subs is None else subs.findall("submesh")):
        what = f"submesh {i}"
        sm = SubMeshData(material=el.get("material", "BaseWhite"))
        sm.shared = el.get("usesharedvertices", "true").lower() == "true"
        sm.operation = _XML_OPS.get(el.get("operationtype", "triangle_list"), OT_TRIANGLE_LIST)
        faces = el.find("faces")
        idx: list[int] = []
        for fi, f in enumerate([] if faces is None else faces.findall("face")):
            keys = ("v1", "v2", "v3") if fi == 0 or sm.operation == OT_TRIANGLE_LIST else ("v1",)
            try:
                idx.extend(int(f.get(k)) for k in keys)
            except (TypeError, ValueError):
                raise OgreMeshFormatError(f"{what}: face {fi} lacks integer "
                                          f"{'/'.join(keys)}") from None
        sm.indices = np.asarray(idx, dtype=np.uint32)
        geom = el.find("geometry")
        if geom is not None:
            sm.vertex_data = _xml_geometry(geom, f"{what}: geometry")
        if not sm.shared and sm.vertex_data is None:
            raise OgreMeshFormatError(f"{what} has neither shared nor its own vertices")
        if sm.shared and mesh.shared is None:
            raise OgreMeshFormatError(f"{what} uses the shared vertices, and the mesh has none")
        mesh.submeshes.append(sm)
    names = root.find("submeshnames")
    for el in [] if names is None else names.findall("submeshname"):
        try:
            mesh.submeshes[int(el.get("index"))].name = el.get("name", "")
        except (TypeError, ValueError, IndexError):
            pass
    link = root.find("skeletonlink")
    if link is not None:
        mesh.skeleton = link.get("name", "")
        mesh.notes.append(f"skeleton '{mesh.skeleton}' ignored: the bind pose is drawn")
    return mesh


def _floats(el: ET.Element, keys: tuple[str, ...], what: str) -> list[float]:
    try:
        return [float(el.get(k)) for k in keys]
    except (TypeError, ValueError):
        raise OgreMeshFormatError(f"{what}: <{el.tag}> needs numbers {', '.join(keys)}") from None


def _xml_geometry(el: ET.Element, what: str) -> VertexData:
    try:
        count = int(el.get("vertexcount"))
    except (TypeError, ValueError):
        raise OgreMeshFormatError(f"{what}: vertexcount is missing or not a number") from None
    columns: dict[str, list[list[float]]] = {}
    for vb in el.findall("vertexbuffer"):
        for vi, v in enumerate(vb.findall("vertex")):
            uv = 0
            for c in v:
                w = f"{what}: vertex {vi}"
                if c.tag == "position":
                    columns.setdefault("vertex", []).append(_floats(c, ("x", "y", "z"), w))
                elif c.tag == "normal":
                    columns.setdefault("normal", []).append(_floats(c, ("x", "y", "z"), w))
                elif c.tag in ("tangent", "binormal"):
                    keys = ("x", "y", "z", "w") if c.get("w") is not None else ("x", "y", "z")
                    columns.setdefault(c.tag, []).append(_floats(c, keys, w))
                elif c.tag == "texcoord":
                    keys = tuple(k for k in ("u", "v", "w", "x") if c.get(k) is not None)
                    columns.setdefault(f"uv{uv}", []).append(_floats(c, keys, w))
                    uv += 1
                elif c.tag in ("colour_diffuse", "colour_specular"):
                    try:
                        rgba = [float(s) for s in c.get("value", "").split()]
                    except ValueError:
                        rgba = []
                    if len(rgba) not in (3, 4):
                        raise OgreMeshFormatError(f"{w}: <{c.tag}> value must be 'r g b [a]'")
                    name = "colour" if c.tag == "colour_diffuse" else "secondary_colour"
                    columns.setdefault(name, []).append(rgba + [1.0] * (4 - len(rgba)))
    vd = VertexData(count)
    for name, rows in columns.items():
        if len(rows) != count:
            raise OgreMeshFormatError(f"{what}: {len(rows)} vertices have '{name}', "
                                      f"vertexcount says {count}")
        width = max(len(r) for r in rows)
        vd.attributes[name] = np.array([r + [0.0] * (width - len(r)) for r in rows],
                                       dtype=np.float32)
    if "vertex" not in vd.attributes and count:
        raise OgreMeshFormatError(f"{what}: the vertices have no positions")
    return vd
