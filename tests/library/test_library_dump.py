"""The dump: OGRE's field names, and what we add."""
from __future__ import annotations

import json

from compositor.library.dump import dump_libraries, outline
from compositor.defs.pixel_formats import all_names, is_compressed, is_depth, native

SCRIPT = """
vertex_program VP glsl { source v.glsl }
material M { technique T { scheme S
 pass P { depth_write off
  vertex_program_ref VP { }
  texture_unit { texture a.png } } } }
compositor C { technique {
 texture t target_width_scaled 0.5 target_height PF_BYTE_RGBA PF_DEPTH32F
 texture_ref r Other x
 target t { pass clear { buffers depth stencil } }
} }
compositor Other { technique { texture x 8 8 PF_R8 global_scope
 target_output { pass render_quad { material M
 input 0 x
 quad_normals camera_far_corners_world_space } } } }
chain K { compositor Other off }
"""


def test_dump_fields(compile_script):
    lib = compile_script(SCRIPT, "s.compositor")
    d = json.loads(json.dumps(dump_libraries([lib])))
    (m,) = d["materials"]
    assert m == {"name": "M", "group": "General", "origin": "s.compositor", "techniques": [
        {"name": "T", "scheme": "S", "passes": [m["techniques"][0]["passes"][0]]}],
        "loc": "s.compositor:3:10"}
    p = m["techniques"][0]["passes"][0]
    assert {k: p[k] for k in ("name", "vertex_program", "fragment_program", "depth_check",
                              "depth_write", "lighting", "texture_units")} == \
        {"name": "P", "vertex_program": "VP", "fragment_program": "", "depth_check": True,
         "depth_write": False, "lighting": True, "texture_units": 1}
    c, other = d["compositors"]
    tex, ref = c["techniques"][0]["textures"]
    assert (tex["width"], tex["width_factor"], tex["height_factor"], tex["formats"]) == \
        (0, 0.5, 1, ["PF_BYTE_RGBA", "PF_DEPTH32F"])
    assert ref["ref"] == ["Other", "x"] and ref["formats"] == []
    tps = c["techniques"][0]["target_passes"]
    assert [t["output"] for t in tps] == ["t", "<target_output>"]     # OGRE's implicit output
    assert tps[0]["passes"] == [{"type": "clear", "identifier": 0, "buffers": 6,
                                 "colour": [0, 0, 0, 0], "depth": 1, "stencil": 0,
                                 "automatic_colour": False}]
    quad = other["techniques"][0]["target_passes"][0]["passes"][0]
    assert (quad["quad_far_corners"], quad["quad_far_corners_view_space"], quad["inputs"]) == \
        (True, False, [{"index": 0, "name": "x", "mrt": 0}])
    assert d["chains"][0]["entries"] == [{"compositor": "Other", "enabled": False}]
    assert d["programs"][0]["name"] == "VP" and d["diagnostics"] == []
    text = outline([lib])
    assert "compositor C" in text and "chain K: Other (off)" in text


def test_pixel_format_names():
    assert native("PF_BYTE_RGBA") == "PF_A8B8G8R8" and native("pf_byte_rgb") == "PF_B8G8R8"
    assert native("PF_FLOAT32_RGBA") == "PF_FLOAT32_RGBA" and native("PF_NOPE") is None
    assert is_depth("PF_DEPTH24_STENCIL8") and not is_depth("PF_R8")
    assert is_compressed("PF_DXT5") and not is_compressed("PF_A8R8G8B8")
    assert "PF_BYTE_RGBA" in all_names()
