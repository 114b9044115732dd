"""OGRE's .mesh and .mesh.xml: OGRE's 15 sample meshes, and small hand-made files
that exercise what those do not (32-bit indices, strips, packed colours,
uv1, 4-component tangents, big-endian, errors)."""
from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

from compositor.scene.load import MeshError, load_mesh, load_mesh_bytes
from compositor.scene.ogremesh import read_mesh

from shared_paths import SHARED

MODELS = SHARED / "ogre-media" / "models"

#: file -> (submeshes, triangles, materials): what OGRE 1.12's MeshSerializer
#: reads from them (counts from their index chunks, names from their strings).
EXPECTED = {
    "Barrel.mesh": (1, 128, ["RustyBarrel"]),
    "WoodPallet.mesh": (1, 156, ["WoodPallet"]),
    "athene.mesh": (1, 6000, ["1 - Default"]),
    "column.mesh": (1, 48, ["BaseWhite"]),
    "cornell.mesh": (1, 138, ["BaseWhite"]),
    "cube.mesh": (1, 12, ["BaseWhite"]),
    "fish.mesh": (1, 815, ["Examples/Fish"]),
    "geosphere4500.mesh": (1, 4500, ["Ground_Grass_sub2"]),
    "knot.mesh": (1, 2880, ["2 - Default"]),
    "ogrehead.mesh": (4, 4336, ["Ogre/Eyes", "Ogre/Skin", "Ogre/Earring", "Ogre/Tusks"]),
    "penguin.mesh": (1, 382, ["Penguin"]),
    "razor.mesh": (1, 468, ["Material__25"]),
    "sphere.mesh": (1, 1280, ["BaseWhite"]),
    "tudorhouse.mesh": (1, 979, ["Examples/TudorHouse"]),
    "uv_sphere.mesh": (1, 1984, ["BaseWhite"]),
}


@pytest.fixture
def models() -> Path:
    if not MODELS.is_dir():
        pytest.skip(f"OGRE's meshes are not at {MODELS} (../shared is absent)")
    return MODELS


def test_all_fifteen_are_expected(models):
    assert sorted(p.name for p in models.glob("*.mesh")) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_ogre_media_mesh_loads(models, name):
    path = models / name
    submeshes, triangles, materials = EXPECTED[name]
    scene = load_mesh(path)
    assert len(scene.meshes) == submeshes
    assert scene.triangle_count == triangles
    assert [m.material for m in scene.meshes] == materials
    om = read_mesh(path.read_bytes())
    assert om.version == "[MeshSerializer_v1.100]"
    # OGRE's exporters write padded bounds: the vertices lie inside them, and
    # touch them within the padding (at most 3 % of the extent, knot.mesh's 2 units)
    lo, hi = scene.bounds()
    flo, fhi = np.array(om.bounds[0]), np.array(om.bounds[1])
    extent = np.linalg.norm(fhi - flo)
    assert np.all(lo >= flo - 1e-4) and np.all(hi <= fhi + 1e-4)
    assert np.all(lo - flo <= 0.03 * extent) and np.all(fhi - hi <= 0.03 * extent)
    for m in scene.meshes:
        assert m.faces.max() < len(m.vertices)
        assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-5)


def test_skeleton_is_a_note(models):
    scene = load_mesh(models / "fish.mesh")
    assert scene.notes == ["skeleton 'fish.skeleton' ignored: the bind pose is drawn"]
    assert load_mesh(models / "cornell.mesh").notes == []


def test_athene_keeps_its_tangents(models):
    m = load_mesh(models / "athene.mesh").meshes[0]
    assert m.attributes["tangent"].shape == (len(m.vertices), 3)
    # tangents of a normal-mapped mesh are unit and perpendicular to the normal
    t = m.attributes["tangent"]
    assert np.median(np.abs(np.sum(t * m.normals, axis=1))) < 0.05


def test_cornell_mesh_matches_the_project_cornell_box(models):
    """OGRE's cornell.mesh is the SSAO sample's box: 10 units, floor at 0."""
    lo, hi = load_mesh(models / "cornell.mesh").bounds()
    assert np.allclose(hi - lo, [10.0, 10.06, 10.0], atol=0.01)


# ----------------------------------------------------------------------
# hand-made files
# ----------------------------------------------------------------------
def chunk(cid: int, body: bytes, end: str = "<") -> bytes:
    return struct.pack(end + "HI", cid, 6 + len(body)) + body


def geometry(count: int, elements: list[tuple[int, int, int, int, int]],
             buffers: dict[int, tuple[int, bytes]], end: str = "<") -> bytes:
    decl = b"".join(chunk(0x5110, struct.pack(end + "5H", *e), end) for e in elements)
    body = struct.pack(end + "I", count) + chunk(0x5100, decl, end)
    for bind, (size, data) in buffers.items():
        body += chunk(0x5200, struct.pack(end + "HH", bind, size)
                      + chunk(0x5210, data, end), end)
    return chunk(0x5000, body, end)


def submesh(material: str, indices: list[int], wide: bool, shared: bool,
            geom: bytes = b"", operation: int = 4, end: str = "<") -> bytes:
    body = material.encode() + b"\n" + struct.pack(end + "?I?", shared, len(indices), wide)
    body += np.asarray(indices, dtype=np.dtype("u4" if wide else "u2").newbyteorder(end)
                       ).tobytes()
    body += geom + chunk(0x4010, struct.pack(end + "H", operation), end)
    return chunk(0x4000, body, end)


def mesh_file(parts: bytes, version: str = "[MeshSerializer_v1.100]", end: str = "<",
              names: dict[int, str] | None = None) -> bytes:
    table = b""
    for i, n in (names or {}).items():
        table += chunk(0xA100, struct.pack(end + "H", i) + n.encode() + b"\n", end)
    tail = chunk(0xA000, table, end) if names else b""
    bounds = chunk(0x9000, struct.pack(end + "7f", -1, -1, -1, 1, 1, 1, 2), end)
    return (struct.pack(end + "H", 0x1000) + version.encode() + b"\n"
            + chunk(0x3000, b"\x00" + parts + bounds + tail, end))


QUAD = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float32)


def quad_buffer(end: str = "<") -> tuple[int, bytes]:
    """position float3, normal float3, uv0 float2, colour ARGB, uv1 short2 norm,
    tangent float4: 56 bytes a vertex."""
    rows = b""
    for i, p in enumerate(QUAD):
        rows += struct.pack(end + "3f3f2f", *p, 0, 0, 1, p[0], 1 - p[1])
        rows += struct.pack(end + "I", 0x80FF4000 + i)          # A=0x80 R=0xFF G=0x40 B=i
        rows += struct.pack(end + "2h", 32767, -32767)
        rows += struct.pack(end + "4f", 1, 0, 0, -1)
    return 56, rows


QUAD_ELEMENTS = [(0, 2, 1, 0, 0), (0, 2, 4, 12, 0), (0, 1, 7, 24, 0), (0, 10, 5, 32, 0),
                 (0, 31, 7, 36, 1), (0, 3, 9, 40, 0)]


@pytest.mark.parametrize("end", ["<", ">"])
def test_hand_made_mesh_every_element(tmp_path, end):
    geom = geometry(4, QUAD_ELEMENTS, {0: quad_buffer(end)}, end)
    data = mesh_file(submesh("My/Quad", [0, 1, 2, 0, 2, 3], True, False, geom, end=end),
                     end=end, names={0: "front"})
    path = tmp_path / "quad.mesh"
    path.write_bytes(data)
    scene = load_mesh(path)
    (m,) = scene.meshes
    assert m.name == "front" and m.material == "My/Quad"
    assert np.allclose(m.vertices, QUAD)
    assert np.allclose(m.normals, [0, 0, 1])
    assert np.allclose(m.uvs, np.c_[QUAD[:, 0], 1 - QUAD[:, 1]])
    assert np.allclose(m.attributes["colour"][:, :3], np.c_[np.ones(4), np.full(4, 0x40 / 255),
                                                            np.arange(4) / 255])
    assert np.allclose(m.attributes["colour"][:, 3], 0x80 / 255)
    assert np.allclose(m.attributes["uv1"], [1.0, -1.0])
    assert np.allclose(m.attributes["tangent"], [1, 0, 0, -1])
    assert m.faces.tolist() == [[0, 1, 2], [0, 2, 3]]


def test_shared_vertices_and_16_bit_strips(tmp_path):
    shared = geometry(4, QUAD_ELEMENTS[:1], {0: (12, QUAD.tobytes())})
    parts = (shared + submesh("A", [0, 1, 3, 2], False, True, operation=5)
             + submesh("B", [0, 1, 2], False, True))
    data = mesh_file(parts, version="[MeshSerializer_v1.8]")
    scene = load_mesh_bytes(data, "two.mesh")
    a, b = scene.meshes
    assert (a.name, a.material, b.name, b.material) == ("submesh0", "A", "submesh1", "B")
    # a strip 0,1,3,2 is triangles (0,1,3) and (1,3,2) re-wound to (3,1,2)
    assert len(a.faces) == 2
    tri = a.vertices[a.faces]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    assert np.all(normals[:, 2] > 0)             # both counter-clockwise, as the first
    assert len(b.faces) == 1
    # no normals in the file: made, facing the triangles' front
    assert np.allclose(a.normals, [0, 0, 1])


def test_mesh_material_override(tmp_path):
    shared = geometry(4, QUAD_ELEMENTS[:1], {0: (12, QUAD.tobytes())})
    data = mesh_file(shared + submesh("A", [0, 1, 2], False, True))
    assert load_mesh_bytes(data, "x.mesh", material="Other").meshes[0].material == "Other"


@pytest.mark.parametrize("data, message", [
    (b"\x00\x30abc", "not an OGRE binary mesh"),
    (struct.pack("<H", 0x1000) + b"[MeshSerializer_v1.30]\n", "MeshSerializer_v1.30] is not "
                                                               "supported"),
    (mesh_file(submesh("A", [0, 1, 2], False, True)), "uses the shared vertices"),
    (mesh_file(submesh("A", [0, 1, 2], False, False, geometry(
        4, QUAD_ELEMENTS[:1], {0: (12, QUAD.tobytes())})))[:-40], "truncated"),
    (mesh_file(submesh("A", [0, 1, 2], False, False, geometry(
        4, QUAD_ELEMENTS[:1], {0: (12, QUAD.tobytes())}))[:-40]), "chunk 0x4000 at byte 33 claims 124 bytes, past"),
    (mesh_file(submesh("A", [0, 1, 9], False, False, geometry(
        4, QUAD_ELEMENTS[:1], {0: (12, QUAD.tobytes())}))), "refers to vertex 9 of 4"),
])
def test_broken_mesh_files_name_the_problem(tmp_path, data, message):
    path = tmp_path / "bad.mesh"
    path.write_bytes(data)
    with pytest.raises(MeshError, match="bad.mesh") as info:
        load_mesh(path)
    assert message in str(info.value)


MESH_XML = """<mesh>
  <sharedgeometry vertexcount="4">
    <vertexbuffer positions="true" normals="true" texture_coords="2">
      {vertices}
    </vertexbuffer>
  </sharedgeometry>
  <submeshes>
    <submesh material="Xml/Mat" usesharedvertices="true" use32bitindexes="false"
             operationtype="triangle_list">
      <faces count="2"><face v1="0" v2="1" v3="2"/><face v1="0" v2="2" v3="3"/></faces>
    </submesh>
    <submesh material="Xml/Fan" usesharedvertices="false" operationtype="triangle_fan">
      <faces count="2"><face v1="0" v2="1" v3="2"/><face v1="3"/></faces>
      <geometry vertexcount="4"><vertexbuffer positions="true">{positions}</vertexbuffer>
      </geometry>
    </submesh>
  </submeshes>
  <skeletonlink name="x.skeleton"/>
  <submeshnames><submeshname name="quad" index="0"/></submeshnames>
</mesh>"""


def test_mesh_xml(tmp_path):
    vertices = "".join(
        f'<vertex><position x="{p[0]}" y="{p[1]}" z="0"/><normal x="0" y="0" z="1"/>'
        f'<texcoord u="{p[0]}" v="{1 - p[1]}"/><texcoord u="0.5" v="0.25"/>'
        f'<colour_diffuse value="1 0 0 1"/></vertex>' for p in QUAD)
    positions = "".join(f'<vertex><position x="{p[0]}" y="{p[1]}" z="2"/></vertex>' for p in QUAD)
    path = tmp_path / "quad.mesh.xml"
    path.write_text(MESH_XML.format(vertices=vertices, positions=positions))
    scene = load_mesh(path)
    quad, fan = scene.meshes
    assert (quad.name, quad.material, fan.material) == ("quad", "Xml/Mat", "Xml/Fan")
    assert quad.faces.tolist() == [[0, 1, 2], [0, 2, 3]]
    assert np.allclose(quad.uvs[:, 1], 1 - QUAD[:, 1])
    assert np.allclose(quad.attributes["uv1"], [0.5, 0.25])
    assert np.allclose(quad.attributes["colour"], [1, 0, 0, 1])
    assert len(fan.faces) == 2 and np.allclose(fan.vertices[:, 2], 2.0)
    assert scene.notes == ["skeleton 'x.skeleton' ignored: the bind pose is drawn"]
    assert scene.name == "quad"


def test_mesh_xml_errors_are_located(tmp_path):
    path = tmp_path / "bad.mesh.xml"
    path.write_text("<mesh>\n<submeshes><submesh></mesh>")
    with pytest.raises(MeshError, match=r"bad.mesh.xml'.*line 2"):
        load_mesh(path)


def test_samples_cfg_names_a_mesh_scene(tmp_path, models):
    from compositor.scene.presets import load_sample
    cfg = tmp_path / "samples.cfg"
    cfg.write_text(f"Scene=ogre_cornell\nMesh={models / 'cornell.mesh'}\n"
                   "Camera=0,5,20, 0,5,0, 45, 0.1,400\n"
                   "Scene=heads\nMesh=ogrehead.mesh\nMaterial=BaseWhiteNoLighting\n")
    scene = load_sample("ogre_cornell", cfg)
    assert scene.name == "ogre_cornell" and scene.triangle_count == 138
    assert [m.material for m in scene.meshes] == ["BaseWhite"]      # the file's own
    from compositor.resource_groups import ResourceConfig
    res = ResourceConfig.from_paths([models])
    heads = load_sample("heads", cfg, resources=res)                  # found in the group
    assert {m.material for m in heads.meshes} == {"BaseWhiteNoLighting"}


def test_scenes_cli_lists_submeshes_materials_and_notes(models, capsys):
    from compositor.cli import main
    assert main(["scenes", "--mesh", str(models / "fish.mesh")]) == 0
    out = capsys.readouterr().out
    assert "Examples/Fish" in out and "note: skeleton 'fish.skeleton' ignored" in out
    assert main(["scenes", "--mesh", str(models / "athene.mesh"), "--json"]) == 0
    import json
    d = json.loads(capsys.readouterr().out)
    assert d["meshes"][0]["attributes"] == ["tangent"] and d["notes"] == []


def test_corrupt_meshes_are_mesh_errors_never_tracebacks(models):
    """Truncations and flipped bytes of a real mesh: loaded or a MeshError."""
    data = (models / "cornell.mesh").read_bytes()
    rng = np.random.default_rng(12)
    cases = [data[:n] for n in rng.integers(2, len(data), 40)]
    for _ in range(60):
        b = bytearray(data)
        for i in rng.integers(0, len(b), 4):
            b[i] = int(rng.integers(0, 256))
        cases.append(bytes(b))
    failures = 0
    for case in cases:
        try:
            load_mesh_bytes(case, "c.mesh")
        except MeshError:
            failures += 1
    assert failures >= 40          # every truncation at least
