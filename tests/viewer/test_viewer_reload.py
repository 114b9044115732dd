"""What a graph depends on, and what hot reload decides about an edit
(no window, no GL: plans only)."""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from compositor.api import Resources
from compositor.scene.presets import load_sample
from compositor.viewer.deps import graph_dependencies
from compositor.viewer.reload import HotReload
from compositor.ssao.choices import sample_chain
from compositor.viewer.watch import Changes

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def copied(tmp_path) -> Path:
    """The project's scripts, shaders and textures in a folder of their own."""
    root = tmp_path / "res"
    for sub in ("materials", "shaders", "media/textures"):
        shutil.copytree(ROOT / sub, root / sub)
    shutil.copy(ROOT / "resources.cfg", root / "resources.cfg")
    (root / "media" / "meshes").mkdir()
    return root


def plan_of(res: Resources, technique: str = "Crytek", filter: str = "NoFilter"):
    return res.plan(sample_chain(res.catalog, technique, filter), (64, 48))


def test_the_files_a_sample_graph_uses():
    res = Resources.from_cfg()
    scene = load_sample("cornell")
    deps = graph_dependencies(plan_of(res, "HemisphereMC"), res.catalog, scene)
    names = {Path(f).name for f in deps.files}
    # Scripts of every definition used, GLSL with its includes, images, the mesh.
    for expected in ("SSAO.chain", "SSAO.compositor", "SSAOPost.compositor",
                     "HemisphereMC.material", "GBuffer.material", "SSAOPost.material",
                     "HemisphereMCFP.glsl", "SSAOCommon.glsl", "SSAOKernels.glsl",
                     "StdQuad_vp.glsl", "GBufferVP.glsl", "GBufferFP.glsl", "NoFilterFP.glsl",
                     "ssao_hemisphere_kernels_32x16.png", "cornell.glb"):
        assert expected in names, expected
    for unused in ("Crytek.material", "CrytekFP.glsl", "VolumetricFP.glsl",
                   "ssao_crytek_planes_4x4.png", "BoxFilterFP.glsl"):
        assert unused not in names, unused
    users = deps.users({f for f in deps.files if f.endswith("SSAOKernels.glsl")})
    assert users == ["program SSAO/HemisphereMC_fp"]
    assert ("material", "SSAO/HemisphereMC") in deps.definitions
    assert ("chain", "SSAO/HemisphereMC/NoFilter") in deps.definitions
    assert deps.changed_definitions(res.catalog) == []


def test_modulate_brings_the_lit_scene_and_its_files():
    res = Resources.from_cfg()
    scene = load_sample("cornell")
    off = graph_dependencies(plan_of(res), res.catalog, scene)
    on = graph_dependencies(res.plan(sample_chain(res.catalog, "Crytek", "NoFilter", True),
                                     (64, 48)), res.catalog, scene)
    extra = {Path(f).name for f in set(on.files) - set(off.files)}
    assert "ModulateFP.glsl" in extra


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    st = path.stat()
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))


class Session:
    """A graph's plan and a HotReload on copied resources, as the app has them."""

    def __init__(self, root: Path) -> None:
        self.res = Resources.from_cfg(root / "resources.cfg")
        self.reload = HotReload(self.res, interval=0.0)
        self.scene = load_sample("cornell")
        self.rebuild()

    def rebuild(self) -> None:
        self.reload.deps = graph_dependencies(plan_of(self.res), self.res.catalog, self.scene)

    def poll(self) -> Changes:
        self.reload.poll()                      # sees the change
        return self.reload.poll()               # reports it once it held still


def test_hot_reload_decisions(copied):
    s = Session(copied)
    material = copied / "materials" / "SSAO" / "Crytek.material"
    # An edit of something the graph uses: rebuild, naming who uses it.
    _edit(copied / "shaders" / "SSAO" / "CrytekFP.glsl", "void main()", "// x\nvoid main()")
    changes = s.poll()
    assert changes.modified == {str(copied / "shaders" / "SSAO" / "CrytekFP.glsl")}
    d = s.reload.decide(changes)
    assert d.rebuild and not d.scripts_reloaded and "program SSAO/Crytek_fp" in d.reasons[0]
    # A shader no pass of the graph runs: nothing to do.
    _edit(copied / "shaders" / "SSAO" / "VolumetricFP.glsl", "void main()", "// x\nvoid main()")
    d = s.reload.decide(s.poll())
    assert not d.rebuild and d.reasons == ["nothing the graph uses changed"]
    # A script edit: compiled again; the changed material is a changed definition.
    _edit(material, "cDefaultAccessibility float 0.5", "cDefaultAccessibility float 0.25")
    d = s.reload.decide(s.poll())
    assert d.scripts_reloaded and d.rebuild and not d.blocking
    assert any("changed definitions: material SSAO/Crytek" in r for r in d.reasons)
    s.rebuild()
    # A broken script blocks the rebuild with its file:line:col.
    _edit(material, "param_named cEdgeHighlight float 0", "param_named cEdgeHighlight float")
    d = s.reload.decide(s.poll())
    assert not d.rebuild and len(d.blocking) == 1
    err = d.blocking[0]
    line = next(i for i, t in enumerate(material.read_text().splitlines(), 1)
                if "cEdgeHighlight float" in t)
    assert (err.loc.file, err.loc.line, err.loc.column) == (str(material), line, 17)
    assert s.reload.errors == [err]
    # While it is broken, a shader edit does not rebuild either (the compiled
    # scripts are the broken ones), and the error stays listed.
    _edit(copied / "shaders" / "SSAO" / "CrytekFP.glsl", "// x\n", "// y\n")
    d = s.reload.decide(s.poll())
    assert d.rebuild is False and [e.loc for e in d.blocking] == [err.loc]
    # The fix: no error, rebuild.
    _edit(material, "param_named cEdgeHighlight float", "param_named cEdgeHighlight float 0")
    d = s.reload.decide(s.poll())
    assert d.rebuild and not d.blocking and s.reload.errors == []


def test_a_failed_graph_is_retried_on_any_change(copied):
    s = Session(copied)
    _edit(copied / "shaders" / "SSAO" / "VolumetricFP.glsl", "void main()", "// x\nvoid main()")
    d = s.reload.decide(s.poll(), failing=True)
    assert d.rebuild and d.reasons[-1] == "retrying the chain that failed"


def _tiny_group(root: Path) -> dict[str, str]:
    """A quad compositor whose material Mine (a.material) inherits Base (b.material)."""
    files = {
        "t_fp.glsl": "#version 330\nuniform float k;\nout vec4 c;\n"
                     "void main() { c = vec4(k); }\n",
        "quad_vp.glsl": "#version 330\nin vec4 vertex;\nvoid main() { gl_Position = vertex; }\n",
        "t.program": "vertex_program T/vp glsl { source quad_vp.glsl }\n"
                     "fragment_program T/fp glsl { source t_fp.glsl }\n",
        "b.material": "material Base { technique { pass { vertex_program_ref T/vp {}\n"
                      "  fragment_program_ref T/fp { param_named k float 0.5 } } } }\n",
        "a.material": "import Base from b.material\nmaterial Mine : Base {}\n",
        "c.compositor": "compositor C { technique { target_output {\n"
                        "  pass render_quad { material Mine } } } }\n",
    }
    root.mkdir()
    for name, text in files.items():
        (root / name).write_text(text)
    return files


def test_an_imported_base_material_changes_the_graph(tmp_path):
    """The graph's material lives in a.material but inherits from b.material."""
    root = tmp_path / "g"
    _tiny_group(root)
    res = Resources.from_paths(root)
    assert not [e for e in res.diagnostics() if e.severity == "error"], res.diagnostics()
    plan = res.plan("C", (8, 8))
    reload = HotReload(res, interval=0.0)
    reload.deps = graph_dependencies(plan, res.catalog)
    assert str(root / "b.material") not in reload.deps.files   # only the flattened Mine
    _edit(root / "b.material", "float 0.5", "float 0.75")
    reload.poll()
    d = reload.decide(reload.poll())
    assert d.rebuild and any("changed definitions: material Mine" in r for r in d.reasons)


def test_a_zip_location_changes_as_a_whole(tmp_path):
    import zipfile
    files = _tiny_group(tmp_path / "src")
    z = tmp_path / "pack.zip"

    def write(replace: dict[str, str]) -> None:
        with zipfile.ZipFile(z, "w") as f:
            for name, text in files.items():
                f.writestr(name, replace.get(name, text))
    write({})
    res = Resources.from_paths(z)
    reload = HotReload(res, interval=0.0)
    reload.deps = graph_dependencies(res.plan("C", (8, 8)), res.catalog)
    assert f"{z}!t_fp.glsl" in reload.deps.files
    write({"t_fp.glsl": files["t_fp.glsl"].replace("vec4(k)", "vec4(k * 0.5)")})
    st = z.stat()
    os.utime(z, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))
    reload.poll()
    d = reload.decide(reload.poll())
    assert d.scripts_reloaded and d.rebuild and "program T/fp" in d.reasons[0]


def test_the_scenes_mesh_file_reloads_the_scene(copied):
    from compositor.scene.load import load_mesh
    mesh = copied / "media" / "meshes" / "cornell.glb"
    shutil.copy(ROOT / "media" / "meshes" / "cornell.glb", mesh)
    res = Resources.from_cfg(copied / "resources.cfg")
    reload = HotReload(res, interval=0.0)
    reload.deps = graph_dependencies(plan_of(res), res.catalog, load_mesh(mesh))
    assert reload.deps.users({str(mesh)}) == ["scene cornell"]
    with open(mesh, "ab") as f:
        f.write(b"\0")
    reload.poll()
    d = reload.decide(reload.poll())
    assert d.scene_changed and not d.rebuild


def _repaint(path: Path) -> None:
    """One texel of an image changed, saved in its own format (an image editor's save)."""
    import numpy as np
    from PIL import Image
    with Image.open(path) as im:
        pixels = np.array(im)
        fmt = im.format
    pixels.flat[0] ^= 1
    Image.fromarray(pixels).save(path, format=fmt)
    st = path.stat()
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))


def test_reload_reads_the_dependencies_the_build_recorded(copied):
    s = Session(copied)
    plan = plan_of(s.res)
    crytek = next(p for p in plan.live_passes if p.label == "SSAO/Crytek")
    images = sorted({u.file for rp in crytek.payload.passes for u in rp.units
                     if u.kind == "file"})
    assert images, "the Crytek pass samples an image (its rotation planes)"
    recorded = {Path(f).name for f in crytek.deps.files}
    # The pass's own record: its script, its program's source and what that
    # includes, its images, and the definitions by name.
    assert {"Crytek.material", "CrytekFP.glsl", "SSAOCommon.glsl", "SSAOSurface.glsl"} <= recorded
    assert set(images) <= recorded
    assert ("material", "SSAO/Crytek") in crytek.deps.definitions
    assert ("program", "SSAO/Crytek_fp") in crytek.deps.definitions
    assert ("compositor", crytek.compositor) in crytek.deps.definitions
    # The graph's record: the chain.
    assert ("chain", plan.chain_name) in plan.deps.definitions
    # What hot reload watches is what was recorded (plus the scene's part):
    # a file added to a pass's record is watched, with the user named.
    plan.live_passes[0].deps.add_file("/elsewhere/marker.glsl", "test marker")
    deps = graph_dependencies(plan, s.res.catalog, s.scene)
    assert set(crytek.deps.files) <= set(deps.files)
    assert deps.users({"/elsewhere/marker.glsl"}) == ["test marker"]
    s.reload.deps = deps

    # An edit of a file the program only #includes: rebuild, naming the program.
    surface = copied / "shaders" / "SSAO" / "SSAOSurface.glsl"
    _edit(surface, "\n", "\n// edited\n")
    d = s.reload.decide(s.poll())
    assert d.rebuild and not d.scripts_reloaded
    assert "program SSAO/Crytek_fp" in d.reasons[0]
    # An image of the pass repainted: rebuild, naming the texture and material.
    image = next(p for p in (copied / "media" / "textures").rglob(images[0]))
    _repaint(image)
    d = s.reload.decide(s.poll())
    assert d.rebuild and f"texture {images[0]} of material SSAO/Crytek" in d.reasons[0]
