"""tools/bench_plain.py (ours piece by piece) and what tools/ogre_bench.py
hands OGRE: the same materials as ours draws."""
from __future__ import annotations

from tools.bench_plain import PIECES, pieces
from tools.ogre_bench import export_scene


def test_pieces_time_every_variant_against_the_frame_as_it_is():
    got = pieces("cathedral", (64, 48), frames=1)
    assert list(got["pieces"]) == PIECES
    assert got["pieces"]["as is"]["over_as_is"] == 1.0
    assert all(v["frame_ms"] > 0.0 for v in got["pieces"].values())
    # one draw per mesh: each material here has one pass
    assert got["draws"] == got["meshes"] == 9


def test_ogre_gets_the_stone_texture_where_ours_samples_it(tmp_path):
    job = export_scene("cathedral", tmp_path)
    textured = {m["name"]: m["texture"] for m in job["meshes"] if m["texture"]}
    assert list(textured) == ["floor"]
    tex = textured["floor"]
    assert tex["file"].endswith("cathedral_stone_64x64.png") and tex["address"] == "wrap"
    assert tex["filtering"] == ["linear", "linear", "linear"]       # trilinear
    floor = next(i for i, m in enumerate(job["meshes"]) if m["name"] == "floor")
    size = (tmp_path / f"m{floor}.v").stat().st_size
    assert size == job["meshes"][floor]["vertices"] * 8 * 4          # position, normal, uv0
    assert (tmp_path / "m0.v").stat().st_size == job["meshes"][0]["vertices"] * 6 * 4
