"""Outputs under hostile conditions: a write that fails (``ulimit -f``, as a
full disk or a quota would) names the file and leaves the good file there
before untouched; a report folder is replaced whole or not at all; no command
writes over one of its own inputs.
"""
from __future__ import annotations

import hashlib
import shutil
from pathlib import Path

import numpy as np
import pytest

#: Smaller than every output below, larger than nothing: each write fails part way.
LIMIT = 1024
#: Writes limited by LIMIT must not trip over the caches or Mesa's shader cache.
QUIET = {"COMPOSITOR_CACHE_DIR": "off", "MESA_SHADER_CACHE_DISABLE": "true"}


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _tree(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): _digest(p) for p in sorted(folder.rglob("*"))
            if p.is_file()}


def _good_file(path: Path, size: int = 4096) -> str:
    """A 'good' earlier output, bigger than LIMIT, so that an in-place rewrite
    would truncate it."""
    path.write_bytes(bytes(range(256)) * (size // 256))
    return _digest(path)


def _no_leftovers(folder: Path) -> None:
    hidden = [p.name for p in folder.iterdir() if p.name.startswith(".")]
    assert not hidden, f"temporary files left behind: {hidden}"


def _assert_failed_write(outcome, path: Path, before: str) -> None:
    """The command ran in ``path``'s folder and named it as ``path.name``."""
    outcome.assert_clean_error(f"cannot write '{path.name}'")
    assert "left as it was" in outcome.output, outcome.output
    assert _digest(path) == before, f"{path} was changed by a failed write"
    _no_leftovers(path.parent)


@pytest.mark.parametrize("name", ["a.npy", "a.png"])
def test_render_failed_write_keeps_old_file(hostile, tmp_path, name):
    out = tmp_path / name
    before = _good_file(out)
    r = hostile("render", "--sample", "cornell", "--technique", "Crytek", "--size", "64x48",
                "-o", name, file_size=LIMIT, env=QUIET)
    _assert_failed_write(r, tmp_path / name, before)


def test_render_writes_whole_file_with_umask_permissions(hostile, tmp_path):
    r = hostile("render", "--sample", "cornell", "--size", "32x24", "-o", "a.npy")
    r.assert_ok()
    img = np.load(tmp_path / "a.npy")
    assert img.shape == (24, 32, 4) and np.isfinite(img).all()
    # mkstemp's 0600 must not leak into an output others should read.
    assert (tmp_path / "a.npy").stat().st_mode & 0o044 == 0o044
    _no_leftovers(tmp_path)


def test_reference_failed_write_keeps_old_file(hostile, tmp_path):
    before = _good_file(tmp_path / "ref.npy", 16384)
    r = hostile("reference", "--sample", "cornell", "--size", "64x48", "--radius", "1",
                "--rays", "2", "--no-cache", "-o", "ref.npy", file_size=LIMIT, env=QUIET)
    _assert_failed_write(r, tmp_path / "ref.npy", before)


def test_dump_failed_write_keeps_old_file(hostile, tmp_path):
    before = _good_file(tmp_path / "dump.json")
    r = hostile("dump", "--json", "-o", "dump.json", file_size=LIMIT, env=QUIET)
    _assert_failed_write(r, tmp_path / "dump.json", before)


def test_graph_failed_write_keeps_old_file(hostile, tmp_path):
    before = _good_file(tmp_path / "g.json")
    r = hostile("graph", "SSAO/Crytek/NoFilter", "--json", "-o", "g.json",
                file_size=LIMIT, env=QUIET)
    _assert_failed_write(r, tmp_path / "g.json", before)


def test_sheet_failed_write_keeps_old_file(hostile, tmp_path):
    before = _good_file(tmp_path / "s.png")
    r = hostile("sheet", "--sample", "cornell", "--techniques", "Crytek", "--filters",
                "NoFilter", "--size", "64x48", "-o", "s.png", file_size=LIMIT, env=QUIET)
    _assert_failed_write(r, tmp_path / "s.png", before)


def test_stability_failed_write_keeps_old_file(hostile, tmp_path):
    before = _good_file(tmp_path / "st.md")
    r = hostile("stability", "--quick", "--case", "nominal", "--techniques", "Crytek",
                "--filters", "NoFilter", "--rays", "2", "-o", "st.md",
                file_size=256, env=QUIET, seconds=120)   # one record's summary is < 1 KiB
    _assert_failed_write(r, tmp_path / "st.md", before)


EVALUATE = ("evaluate", "--sample", "cornell", "--techniques", "Crytek", "--filters",
            "NoFilter", "--size", "48x36", "--rays", "4", "--frames", "1")


def _old_report(folder: Path) -> dict[str, str]:
    folder.mkdir()
    (folder / "report.json").write_text('{"format": "old"}\n')
    (folder / "report.md").write_text("# the old report\n")
    _good_file(folder / "sheet.png")
    return _tree(folder)


def test_evaluate_failed_write_keeps_the_whole_old_report(hostile, tmp_path):
    before = _old_report(tmp_path / "rep")
    r = hostile(*EVALUATE, "-o", "rep", file_size=LIMIT, env=QUIET, seconds=120)
    r.assert_clean_error("cannot write 'rep'", "left as it was")
    assert _tree(tmp_path / "rep") == before
    _no_leftovers(tmp_path)


def test_evaluate_replaces_the_old_report_as_a_whole(hostile, tmp_path):
    _old_report(tmp_path / "rep")
    (tmp_path / "rep" / "stale.png").write_bytes(b"from an older run")
    r = hostile(*EVALUATE, "-o", "rep", seconds=120)
    r.assert_ok()
    names = set(_tree(tmp_path / "rep"))
    assert {"report.json", "report.md", "pareto.png", "sheet.png"} <= names
    assert "stale.png" not in names
    assert '"old"' not in (tmp_path / "rep" / "report.json").read_text()
    _no_leftovers(tmp_path)


def test_evaluate_refuses_a_folder_that_is_not_a_report(hostile, tmp_path):
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep me")
    r = hostile(*EVALUATE, "-o", "mine")
    r.assert_clean_error("'mine' is a folder with other files in it")
    assert (tmp_path / "mine" / "notes.txt").read_text() == "keep me"


# -- an -o that is one of the command's inputs -------------------------------

MATERIAL = "material M\n{\n    technique\n    {\n        pass\n        {\n        }\n    }\n}\n"


def test_dump_refuses_to_overwrite_its_input_folder_member(hostile, tmp_path):
    scripts = tmp_path / "s" / "crlf"
    scripts.mkdir(parents=True)
    (scripts / "a.material").write_text(MATERIAL.replace("\n", "\r\n"), newline="")
    before = _digest(scripts / "a.material")
    r = hostile("dump", "s/crlf", "-o", "s/crlf/a.material")
    r.assert_clean_error("'s/crlf/a.material' is one of this command's inputs")
    assert _digest(scripts / "a.material") == before


def test_dump_refuses_its_input_file_through_a_link(hostile, tmp_path):
    (tmp_path / "a.material").write_text(MATERIAL)
    (tmp_path / "link.material").symlink_to(tmp_path / "a.material")
    r = hostile("dump", "a.material", "-o", "link.material")
    r.assert_clean_error("is one of this command's inputs")
    assert (tmp_path / "a.material").read_text() == MATERIAL


SHOW_TEX = """
fragment_program Mine/Show_fp glsl
{
    source show_fp.glsl
}
material Mine/Show
{
    technique
    {
        pass
        {
            depth_check off
            vertex_program_ref Ogre/Compositor/StdQuad_vp { }
            fragment_program_ref Mine/Show_fp
            {
                param_named tex int 0
            }
            texture_unit
            {
                texture tex.png
            }
        }
    }
}
compositor Mine/ShowTex
{
    technique
    {
        target_output
        {
            input none
            pass render_quad
            {
                material Mine/Show
            }
        }
    }
}
"""
SHOW_FP = ("#version 150\nuniform sampler2D tex;\nin vec2 oUv0;\nout vec4 c;\n"
           "void main() { c = texture(tex, oUv0); }\n")


def _show_tex_location(folder: Path) -> None:
    from PIL import Image
    folder.mkdir()
    (folder / "show.material").write_text(SHOW_TEX)
    (folder / "show_fp.glsl").write_text(SHOW_FP)
    Image.new("RGB", (4, 4), (200, 30, 30)).save(folder / "tex.png")


def test_render_refuses_to_overwrite_a_texture_it_samples(hostile, tmp_path):
    loc = tmp_path / "mine"
    _show_tex_location(loc)
    before = _digest(loc / "tex.png")
    r = hostile("render", "--location", "mine", "--chain", "Mine/ShowTex", "--size", "16x16",
                "-o", "mine/tex.png")
    r.assert_clean_error("is one of this command's inputs")
    assert _digest(loc / "tex.png") == before


def test_render_refuses_to_overwrite_a_script_of_its_resources(hostile, tmp_path):
    loc = tmp_path / "mine"
    _show_tex_location(loc)
    before = _digest(loc / "show.material")
    r = hostile("render", "--location", "mine", "--size", "16x16", "-o", "mine/show.material")
    assert r.returncode != 0
    assert _digest(loc / "show.material") == before


def test_render_run_again_replaces_its_own_output_in_a_location(hostile, tmp_path):
    """An image written into a --location folder is a file of the resource
    group the next run reads, but nothing samples it: running the same
    command again (a user's edit-and-look loop) replaces it."""
    loc = tmp_path / "mine"
    _show_tex_location(loc)
    for _ in range(2):
        r = hostile("render", "--location", "mine", "--chain", "Mine/ShowTex",
                    "--size", "16x16", "-o", "mine/out.png")
        assert r.returncode == 0, r.stderr
    from PIL import Image
    assert Image.open(loc / "out.png").getpixel((8, 8))[:3] == (200, 30, 30)


def test_graph_refuses_to_overwrite_its_resources_cfg(hostile, tmp_path):
    (tmp_path / "mine").mkdir()
    cfg = tmp_path / "resources.cfg"
    cfg.write_text("[General]\nFileSystem=mine\n")
    r = hostile("graph", "SSAO/Crytek/NoFilter", "--resources", "resources.cfg",
                "-o", "resources.cfg")
    r.assert_clean_error("is one of this command's inputs")
    assert cfg.read_text() == "[General]\nFileSystem=mine\n"


def test_view_refuses_a_screenshot_over_its_own_texture(hostile, tmp_path):
    loc = tmp_path / "mine"
    loc.mkdir()
    before = _good_file(loc / "tex.png")
    r = hostile("view", "--location", "mine", "--screenshot", "mine/tex.png", "--frames", "1")
    r.assert_clean_error("--screenshot 'mine/tex.png' is one of this command's inputs")
    assert _digest(loc / "tex.png") == before


WRITERS = """
import resource, signal, sys
import numpy as np
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
resource.setrlimit(resource.RLIMIT_FSIZE, (1024, 1024))
from compositor.errors import OutputError
from compositor.gl.readback import save_image
from compositor.viewer.screenshot import save_png
img = np.random.default_rng(0).random((64, 64, 4)).astype(np.float32)
for write in (lambda: save_png(img, "shot.png", {"k": "v"}),
              lambda: save_image(img, "frame.png"), lambda: save_image(img, "frame.npy")):
    try:
        write()
    except OutputError as exc:
        print(exc)
    else:
        sys.exit("a write past the file-size limit succeeded")
"""


def test_library_writers_keep_old_files(tmp_path):
    import subprocess
    import sys
    befores = {n: _good_file(tmp_path / n) for n in ("shot.png", "frame.png", "frame.npy")}
    done = subprocess.run([sys.executable, "-c", WRITERS], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    for name, before in befores.items():
        assert f"cannot write '{name}'" in done.stdout, done.stdout
        assert _digest(tmp_path / name) == before
    _no_leftovers(tmp_path)


def test_replaced_folder_puts_the_old_folder_back_when_the_swap_fails(tmp_path, monkeypatch):
    import os

    from compositor.commands import _output
    from compositor.errors import OutputError
    old = tmp_path / "rep"
    before = _old_report(old)
    real = os.replace

    def flaky(src, dst):
        if Path(src).name.endswith(".tmp"):            # the new folder going into place
            raise OSError(28, "No space left on device")
        return real(src, dst)

    monkeypatch.setattr(_output.os, "replace", flaky)
    with pytest.raises(OutputError, match="No space left on device.*left as it was"):
        with _output.replaced_folder(old) as new:
            (new / "report.json").write_text("{}")
    assert _tree(old) == before
    _no_leftovers(tmp_path)


def test_replaced_folder_keeps_the_old_folder_when_the_block_fails(tmp_path):
    from compositor.commands import _output
    old = tmp_path / "rep"
    before = _old_report(old)
    with pytest.raises(RuntimeError):
        with _output.replaced_folder(old) as new:
            (new / "report.json").write_text("{}")
            raise RuntimeError("the evaluation broke half way")
    assert _tree(old) == before
    _no_leftovers(tmp_path)


def test_evaluate_refuses_a_report_folder_that_holds_its_mesh(hostile, tmp_path):
    from compositor.resource_groups import data_root
    _old_report(tmp_path / "rep")
    mesh = tmp_path / "rep" / "cornell.glb"
    shutil.copy(data_root() / "media" / "meshes" / "cornell.glb", mesh)
    r = hostile(*[a for a in EVALUATE if a not in ("--sample", "cornell")], "--mesh",
                "rep/cornell.glb", "-o", "rep")
    r.assert_clean_error("holds 'rep/cornell.glb', one of this command's inputs")
    assert mesh.is_file()


def test_an_output_that_is_a_folder_is_refused_before_the_work(hostile, tmp_path):
    (tmp_path / "out.npy").mkdir()
    r = hostile("render", "--sample", "cornell", "--size", "16x12", "-o", "out.npy")
    r.assert_clean_error("-o 'out.npy' is a folder; give a file name")
