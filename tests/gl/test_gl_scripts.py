"""Compositor scripts written for the tests (tests/data/graph/), compiled by
the script compiler, rendered, and checked against numpy; and the CLI."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from compositor.api import Resources
from compositor.cli import main

CFG = Path(__file__).resolve().parents[1] / "data" / "graph" / "resources.cfg"


def gradient(w, h):
    u = (np.arange(w) + 0.5) / w
    v = 1.0 - (np.arange(h) + 0.5) / h
    img = np.zeros((h, w, 4), np.float32)
    img[..., 0], img[..., 1], img[..., 2], img[..., 3] = u[None, :], v[:, None], 0.25, 1.0
    return img


def blur_x(img):
    left = np.concatenate([img[:, :1], img[:, :-1]], axis=1)
    right = np.concatenate([img[:, 1:], img[:, -1:]], axis=1)
    return (left + img + right) / 3.0


@pytest.fixture(scope="module")
def res(glctx):
    r = Resources.from_cfg(CFG, context=glctx)
    assert not [d for d in r.diagnostics() if d.severity == "error"]
    yield r
    r.release()


def render(res, chain, size=(16, 8), **kw):
    with res.compile(chain, size, **kw) as g:
        f = g.render()
        return f.image, f.stats


def test_copy(res):
    img, _ = render(res, "Test/Copy")
    np.testing.assert_array_equal(img, gradient(16, 8))


def test_unified_program_runs_its_glsl_delegate(res):
    img, _ = render(res, "Test/Gradient")
    np.testing.assert_array_equal(img, gradient(16, 8))


def test_blur(res):
    img, _ = render(res, "Test/Blur", (32, 4))
    np.testing.assert_allclose(img, blur_x(gradient(32, 4)), atol=1e-6)


def test_mrt_with_two_surfaces_read_separately(res):
    s, _ = render(res, "Test/MrtSum")
    second, stats = render(res, "Test/MrtSecond")
    g = gradient(16, 8)
    one = np.stack([1 - g[..., 0], np.full_like(g[..., 0], 0.5), 1 - g[..., 1],
                    np.ones_like(g[..., 0])], axis=-1)
    zero = np.stack([g[..., 0], g[..., 1], np.zeros_like(g[..., 0]), np.ones_like(g[..., 0])],
                    axis=-1)
    np.testing.assert_allclose(second, one, atol=1e-6)
    np.testing.assert_allclose(s, zero + one, atol=1e-6)
    assert stats["textures"]["allocated_bytes"] == 16 * 8 * 16       # surface 0 unused


def test_ping_pong_on_one_target(res):
    img, stats = render(res, "Test/PingPong", (24, 4))
    np.testing.assert_allclose(img, blur_x(blur_x(gradient(24, 4))), atol=1e-6)
    assert stats["textures"]["physical_textures"] == 2


def test_half_resolution(res):
    img, _ = render(res, "Test/Half", (16, 8))
    np.testing.assert_array_equal(img, gradient(8, 4).repeat(2, 0).repeat(2, 1))


def test_texture_ref_input_previous_and_content_type_compositor(res):
    img, stats = render(res, "Test/SharedChain", (8, 8))
    np.testing.assert_allclose(img, gradient(8, 8) * 2 + [0, 0, 1, 0], atol=1e-6)
    assert "Test/Gradient:output#0:render_quad->Test/Producer:shared" in stats["passes"]


def test_unused_branch_is_culled(res):
    img, stats = render(res, "Test/Branch")
    np.testing.assert_array_equal(img, gradient(16, 8))
    assert sorted(c["name"] for c in stats["culled"]) == [
        "Test/Branch:unused#0:render_quad", "Test/Branch:unused2#0:render_quad"]
    t = stats["textures"]
    assert t["allocated_bytes"] == 16 * 8 * 16
    assert t["declared_bytes"] == 16 * 8 * 16 * 2 + 8 * 4 * 4


def test_disabled_chain_entry(res):
    img, _ = render(res, "Test/WithOff")
    np.testing.assert_array_equal(img, gradient(16, 8))
    img, _ = render(res, res.chain("Test/WithOff").with_enabled("Test/PreviousDoubled", True))
    np.testing.assert_allclose(img, gradient(16, 8) * 2 + [0, 0, 1, 0], atol=1e-6)


def test_errors_name_the_script_line(res, tmp_path):
    bad = tmp_path / "bad.compositor"
    bad.write_text("compositor Bad/Ref\n{\n    technique\n    {\n"
                   "        texture_ref x Test/Producer nothing\n"
                   "        target_output\n        {\n            input none\n"
                   "            pass render_quad\n            {\n"
                   "                material Test/Copy\n                input 0 x\n"
                   "            }\n        }\n    }\n}\n")
    cfg = tmp_path / "resources.cfg"
    cfg.write_text(f"[General]\nFileSystem={CFG.parent}\nFileSystem={CFG.parents[3] / 'shaders' / 'Common'}\n"
                   f"FileSystem={tmp_path}\n")
    r = Resources.from_cfg(cfg, context=res.context)
    from compositor.errors import GraphError
    with pytest.raises(GraphError) as info:
        r.plan("Test/Producer,Bad/Ref", (8, 8))
    assert info.value.loc.file.endswith("bad.compositor") and info.value.loc.line == 5
    assert "has no texture 'nothing'" in info.value.message


# -- the CLI ---------------------------------------------------------------

def test_cli_render_npy_and_json(tmp_path, capsys):
    out = tmp_path / "out.npy"
    code = main(["render", "--resources", str(CFG), "--chain", "Test/Copy", "--size", "16x8",
                 "-o", str(out), "--json"])
    assert code == 0
    np.testing.assert_array_equal(np.load(out), gradient(16, 8))
    stats = json.loads(capsys.readouterr().out)
    assert stats["timing"] in ("fenced", "query")
    assert set(stats["passes"]) == {"Test/Copy:rt#0:render_quad",
                                    "Test/Copy:output#0:render_quad"}
    assert all(p["gpu_ms"] >= 0 and p["cpu_ms"] >= 0 for p in stats["passes"].values())
    assert stats["textures"]["allocated_bytes"] == 16 * 8 * 16


def test_cli_render_png_texture_and_set(tmp_path, capsys):
    from PIL import Image
    out = tmp_path / "fill.png"
    assert main(["render", "--resources", str(CFG), "--chain", "Test/Branch", "--size", "4x4",
                 "--texture", "unused", "--set", "colour=1,0,0.5,1", "-o", str(out),
                 "--stats"]) == 0
    px = np.asarray(Image.open(out))
    assert px.shape == (4, 4, 4) and tuple(px[0, 0]) == (255, 0, 128, 255)
    text = capsys.readouterr().out
    assert "Test/Branch:unused#0:render_quad" in text and "textures:" in text


def test_cli_render_errors_are_messages(tmp_path, capsys):
    code = main(["render", "--resources", str(CFG), "--chain", "Test/Nope", "-o",
                 str(tmp_path / "x.png")])
    assert code == 1
    err = capsys.readouterr().err
    assert "unknown compositor 'Test/Nope'" in err and "Traceback" not in err
    code = main(["render", "--resources", str(CFG), "--chain", "Test/Copy", "--size", "ax3",
                 "-o", str(tmp_path / "x.png")])
    assert code == 2 and "WIDTHxHEIGHT" in capsys.readouterr().err
    code = main(["render", "--resources", str(CFG), "--chain", "Test/Branch", "--set",
                 "nothing=1", "-o", str(tmp_path / "x.png")])
    assert code == 1 and "unknown parameter 'nothing'" in capsys.readouterr().err
    # a bad chain into a folder that does not exist yet leaves no folder behind
    code = main(["render", "--resources", str(CFG), "--chain", "Test/Nope", "-o",
                 str(tmp_path / "new" / "x.png")])
    assert code == 1 and not (tmp_path / "new").exists()
    (tmp_path / "file").write_text("")
    code = main(["render", "--resources", str(CFG), "--chain", "Test/Copy", "-o",
                 str(tmp_path / "file" / "x.png")])
    assert code == 2 and "cannot make folder" in capsys.readouterr().err


def test_cli_render_makes_the_output_folder(tmp_path):
    out = tmp_path / "out" / "deeper" / "x.npy"
    assert main(["render", "--resources", str(CFG), "--chain", "Test/Copy", "--size", "4x2",
                 "-o", str(out)]) == 0
    assert np.load(out).shape[:2] == (2, 4)


def test_cli_graph_json_and_dot(tmp_path, capsys):
    assert main(["graph", "Test/Branch", "--resources", str(CFG), "--size", "16x8",
                 "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    culled = {p["name"]: p["reason"] for p in d["passes"] if p["culled"]}
    assert set(culled) == {"Test/Branch:unused#0:render_quad",
                           "Test/Branch:unused2#0:render_quad"}
    assert d["memory"]["allocated_bytes"] < d["memory"]["declared_bytes"]
    assert main(["graph", "Test/Branch", "--resources", str(CFG), "--dot"]) == 0
    dot = capsys.readouterr().out
    assert dot.startswith("digraph") and "culled" in dot
    assert main(["graph", "Test/Branch", "--resources", str(CFG)]) == 0
    text = capsys.readouterr().out
    assert "culled Test/Branch:unused#0:render_quad" in text and "memory:" in text


def test_cli_render_a_mesh_file_with_the_project_resources(tmp_path):
    obj = tmp_path / "square.obj"
    obj.write_text("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 1\n"
                   "f 1//1 2//1 3//1\nf 1//1 3//1 4//1\n")
    out = tmp_path / "square.npy"
    assert main(["render", "--mesh", str(obj), "--camera", "0,0,5,0,0,0,45,0.5,50",
                 "--size", "32x32", "-o", str(out)]) == 0
    img = np.load(out)
    from compositor.scene.model import Light, Scene
    light, ambient, bg = Light(), Scene("x").ambient, Scene("x").background
    d = np.array(light.direction) / np.linalg.norm(light.direction)
    lit = np.array(ambient) + np.array(light.diffuse) * max(-d[2], 0.0)
    np.testing.assert_allclose(img[16, 16, :3], lit, atol=1e-4)       # BaseWhite, lit
    np.testing.assert_allclose(img[0, 0], bg, atol=1e-6)
