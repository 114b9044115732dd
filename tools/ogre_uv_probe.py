"""Probe: OGRE's render_quad uv0, bit for bit, against ours.

OGRE 1.12 (Debian's python3-ogre-1.12, under xvfb-run, its window as the
viewport, as ../shared/ogre-renders were made) and this project each draw a
full-screen quad with OGRE's ``StdQuad_Tex2a_vp`` and a fragment program that
writes the bits of the interpolated ``uv0`` as colour
(``shaders/Tools/UvBits_fp.glsl``; two passes per axis, the low three bytes
and the high one, since the window is 8-bit). Printed: how many of the
800 x 600 pixels differ in u and in v. Texel-boundary ties (ASCII's
``mod(uv, tile)``) round as in OGRE only when these are 0.

    .venv/bin/python tools/ogre_uv_probe.py [--size 800x600] [--keep DIR]

This is how the output framebuffer's row order (GL_MESA_framebuffer_flip_y) and
the quad's triangle order in ``compositor/gl/geometry.py`` were found.
"""
from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHARED = (ROOT.parent / "shared" if (ROOT.parent / "shared").is_dir()
          else ROOT.parent.parent / "shared")
CASES = [(axis, part) for axis in (0, 1) for part in (0, 1)]


def write_scripts(folder: Path) -> None:
    shutil.copy(ROOT / "shaders" / "Tools" / "UvBits_fp.glsl", folder / "UvBits_fp.glsl")
    mats = ["fragment_program Probe/UvBits_fp glsl\n{\n    source UvBits_fp.glsl\n}\n"]
    comps = []
    for axis, part in CASES:
        mats.append(f"""
material Probe/UvBits{axis}{part}
{{
    technique
    {{
        pass
        {{
            cull_hardware none
            depth_func always_pass
            vertex_program_ref Ogre/Compositor/StdQuad_Tex2a_vp
            {{
            }}
            fragment_program_ref Probe/UvBits_fp
            {{
                param_named part float {part}
                param_named axis float {axis}
            }}
        }}
    }}
}}
""")
        comps.append(f"""
compositor Probe/UvBits{axis}{part}
{{
    technique
    {{
        target_output
        {{
            input none
            pass render_quad
            {{
                material Probe/UvBits{axis}{part}
            }}
        }}
    }}
}}
""")
    (folder / "probe.material").write_text("".join(mats))
    (folder / "probe.compositor").write_text("".join(comps))


def bits(low, high):
    import numpy as np
    a = np.round(np.asarray(low, dtype=np.float64)[..., :3] * 255).astype(np.uint32)
    b = np.round(np.asarray(high, dtype=np.float64)[..., :3] * 255).astype(np.uint32)
    return (a[..., 0] | (a[..., 1] << 8) | (a[..., 2] << 16) | (b[..., 0] << 24)).view(np.float32)


def ours(folder: Path, size: tuple[int, int]) -> dict:
    sys.path.insert(0, str(ROOT))
    from compositor.api import Resources
    from compositor.resource_groups import ResourceConfig
    cfg = ResourceConfig.parse(SHARED / "ogre-media" / "resources.cfg")
    cfg.groups["General"].add_location("FileSystem", folder)
    out = {}
    with Resources(cfg) as res:
        for axis, part in CASES:
            with res.compile([f"Probe/UvBits{axis}{part}"], size) as g:
                out[axis, part] = g.render().image
    return out


def ogre(folder: Path, size: tuple[int, int]) -> dict:
    import numpy as np
    from PIL import Image
    w, h = size
    for axis, part in CASES:
        png = folder / f"ogre{axis}{part}.png"
        for _ in range(3):                     # OGRE under Xvfb crashes now and then at start
            subprocess.run(["xvfb-run", "-a", "-s", f"-screen 0 {w + 64}x{h + 64}x24",
                            "/usr/bin/python3", __file__, "--ogre", str(folder),
                            f"Probe/UvBits{axis}{part}", str(png), f"{w}x{h}"],
                           capture_output=True)
            if png.is_file():
                break
        else:
            raise SystemExit(f"OGRE never rendered {png.name}")
    return {k: np.asarray(Image.open(folder / f"ogre{k[0]}{k[1]}.png").convert("RGB")) / 255.0
            for k in CASES}


def ogre_main(folder: Path, compositor: str, png: Path, size: str) -> None:
    import Ogre
    import Ogre.Bites
    w, h = (int(x) for x in size.split("x"))

    class App(Ogre.Bites.ApplicationContext):
        def oneTimeConfig(self):
            root = self.getRoot()
            root.setRenderSystem(root.getRenderSystemByName("OpenGL 3+ Rendering Subsystem"))
            return True

        def locateResources(self):
            rgm = Ogre.ResourceGroupManager.getSingleton()
            for sub in ("RTShaderLib/materials", "RTShaderLib/GLSL"):
                rgm.addResourceLocation(f"/usr/share/OGRE/Media/{sub}", "FileSystem",
                                        "OgreInternal")
            for sub in ("materials/programs/GLSL", "materials/programs/GLSL150"):
                rgm.addResourceLocation(str(SHARED / "ogre-media" / sub), "FileSystem",
                                        "General")
            rgm.addResourceLocation(str(SHARED / "ogre-scripts"), "FileSystem", "General")
            rgm.addResourceLocation(str(folder), "FileSystem", "General")

    app = App("uv_probe")
    app.initApp()
    root = app.getRoot()
    win = app.getRenderWindow()
    win.resize(w, h)
    scn = root.createSceneManager()
    cam = scn.createCamera("cam")
    scn.getRootSceneNode().createChildSceneNode().attachObject(cam)
    vp = win.addViewport(cam)
    cm = Ogre.CompositorManager.getSingleton()
    cm.addCompositor(vp, compositor)
    cm.setCompositorEnabled(vp, compositor, True)
    for _ in range(2):
        root.renderOneFrame()
    win.writeContentsToFile(str(png))


def main(argv: list[str] | None = None) -> int:
    if argv is None and len(sys.argv) > 1 and sys.argv[1] == "--ogre":
        ogre_main(Path(sys.argv[2]), sys.argv[3], Path(sys.argv[4]), sys.argv[5])
        return 0
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--keep", type=Path, default=None,
                    help="leave the scripts and OGRE's images in this folder")
    args = ap.parse_args(argv)
    size = tuple(int(x) for x in args.size.lower().split("x"))
    with tempfile.TemporaryDirectory() as tmp:
        folder = args.keep or Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)
        write_scripts(folder)
        theirs = ogre(folder, size)
        mine = ours(folder, size)
    for axis, name in ((0, "v"), (1, "u")):
        o = bits(theirs[axis, 0], theirs[axis, 1])
        t = bits(mine[axis, 0], mine[axis, 1])
        print(f"{name}: {int((o != t).sum())} of {o.size} pixels differ from OGRE's")
    return 0


if __name__ == "__main__":
    sys.exit(main())
