"""Render a mesh with OGRE 1.12 itself (Debian's python3-ogre-1.12, GL3Plus,
its run-time shader system for passes without programs): reference images
for the fixed-function tests (tests/data/ogre-ffp), made outside the tests.

    xvfb-run -a -s "-screen 0 864x664x24" /usr/bin/python3 tools/ogre_render.py \\
        --mesh ogrehead.mesh --camera 0,0,120,0,0,0 --size 320x240 -o out.png
    ... tools/ogre_render.py --material Compat/White --location ../shared/ogre-renders/scene \\
        --location tests/data/ogre-gbuffer --chain SSAO/GBuffer,GBufferCheck/Normals -o n.png

The scene is ../shared/ogre-renders/README.md's (background 0.5, ambient 0.2,
one directional light of diffuse 0.8 towards (0.3, -0.5, -1), world space;
vertical field of view 45 degrees, near 0.1, far 400) with the mesh drawn
with the materials its file names (``--material`` replaces them), OGRE's
media as the resource group (../shared/ogre-media, ../shared/ogre-scripts and
its SSAO folder, and each ``--location``). ``--chain`` adds compositors to the
viewport; the G-buffer scheme is handed to every object as OGRE's SSAO sample
does (handleSchemeNotFound: SSAO/GBuffer's technique of scheme GBuffer, the
one OGRE's RTSS generates from its ``rtshader_system GBuffer`` block); another
scheme GBuffer* is drawn with the material of its name.
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ogre_reference import light_scene  # noqa: E402  (Debian's Python runs these tools)

ROOT = Path(__file__).resolve().parents[1]
SHARED = next((p / "shared" for p in (ROOT.parent, ROOT.parent.parent)
               if (p / "shared").is_dir()), ROOT.parent / "shared")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mesh", default="cornell.mesh")
    ap.add_argument("--material", default=None)
    ap.add_argument("--camera", default="0,5,20,0,5,0", help="PX,PY,PZ,TX,TY,TZ")
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--chain", default="", help="compositors, comma-separated")
    ap.add_argument("--location", action="append", default=[], type=Path)
    ap.add_argument("--time", type=float, default=None,
                    help="the controllers' time at the frame written (seconds; frozen at 0 "
                         "for 0): animated textures at a fixed time")
    ap.add_argument("--shader-cache", type=Path, default=None,
                    help="write the programs OGRE's RTSS generates into this folder")
    ap.add_argument("--fog", default="",
                    help="scene fog MODE,R,G,B,DENSITY,START,END (MODE linear|exp|exp2)")
    ap.add_argument("-o", "--output", type=Path, required=True)
    args = ap.parse_args(argv)
    import Ogre
    import Ogre.Bites
    import Ogre.RTShader

    w, h = (int(x) for x in args.size.lower().split("x"))
    cam_pos = [float(x) for x in args.camera.split(",")]

    class App(Ogre.Bites.ApplicationContext):
        def oneTimeConfig(self):
            root = self.getRoot()
            root.setRenderSystem(root.getRenderSystemByName("OpenGL 3+ Rendering Subsystem"))
            return True

        def locateResources(self):
            rgm = Ogre.ResourceGroupManager.getSingleton()
            for sub in ("RTShaderLib/materials", "RTShaderLib/GLSL", "ShadowVolume"):
                rgm.addResourceLocation(f"/usr/share/OGRE/Media/{sub}", "FileSystem",
                                        "OgreInternal")
            media = SHARED / "ogre-media"
            for sub in ("materials/programs/GLSL", "materials/programs/GLSL120",
                        "materials/programs/GLSL150", "materials/programs/GLSL400",
                        "materials/textures", "models"):
                rgm.addResourceLocation(str(media / sub), "FileSystem", "General")
            rgm.addResourceLocation(str(SHARED / "ogre-scripts"), "FileSystem", "General")
            rgm.addResourceLocation(str(SHARED / "ogre-scripts" / "SSAO"), "FileSystem",
                                    "General")
            for loc in args.location:
                rgm.addResourceLocation(str(loc.resolve()), "FileSystem", "General")

    class SchemeHandler(Ogre.MaterialManager_Listener):
        """A material without a technique of scheme S draws with the RTSS
        technique of S of the material named S (SSAO/GBuffer for GBuffer, as
        OGRE's SSAO sample does)."""

        def handleSchemeNotFound(self, index, scheme, mat, lod, rend):
            if not scheme.startswith("GBuffer"):
                return None        # the RTSS's own schemes are not ours to hand out
            name = "SSAO/GBuffer" if scheme == "GBuffer" else scheme
            g = Ogre.MaterialManager.getSingleton().getByName(name)
            if not g:
                return None
            for t in g.getTechniques():
                if t.getSchemeName() == scheme:
                    return t
            return None

    app = App("ogre_render")
    app.initApp()
    root = app.getRoot()
    win = app.getRenderWindow()
    win.resize(w, h)
    scn = root.createSceneManager()
    Ogre.RTShader.ShaderGenerator.getSingleton().addSceneManager(scn)
    if args.shader_cache:
        args.shader_cache.mkdir(parents=True, exist_ok=True)
        Ogre.RTShader.ShaderGenerator.getSingleton().setShaderCachePath(
            str(args.shader_cache.resolve()) + "/")
    handler = SchemeHandler()
    Ogre.MaterialManager.getSingleton().addListener(handler)
    light_scene(Ogre, scn)
    if args.fog:
        mode, *v = args.fog.split(",")
        r, g, b, density, start, end = (float(x) for x in v)
        modes = {"linear": Ogre.FOG_LINEAR, "exp": Ogre.FOG_EXP, "exp2": Ogre.FOG_EXP2}
        scn.setFog(modes[mode], Ogre.ColourValue(r, g, b), density, start, end)
    controllers = Ogre.ControllerManager.getSingleton()
    if args.time is not None:
        # a first frame at time 0 loads the materials (their controllers
        # start then), one frame steps the controllers by --time, and the
        # frames after it stand still, so the image read back (the window's
        # last or last-but-one frame) is at --time exactly
        controllers.setTimeFactor(0.0)
    ent = scn.createEntity(args.mesh)
    if args.material:
        ent.setMaterialName(args.material)
    scn.getRootSceneNode().createChildSceneNode().attachObject(ent)
    cam = scn.createCamera("cam")
    cam.setNearClipDistance(0.1)
    cam.setFarClipDistance(400)
    cam.setFOVy(Ogre.Radian(Ogre.Degree(45)))
    cam.setAspectRatio(w / h)
    cn = scn.getRootSceneNode().createChildSceneNode()
    cn.attachObject(cam)
    # a camera keeps +y up, as the project's cameras do (a node alone would roll)
    cn.setFixedYawAxis(True)
    cn.setPosition(Ogre.Vector3(*cam_pos[:3]))
    cn.lookAt(Ogre.Vector3(*cam_pos[3:]), Ogre.Node.TS_WORLD)
    vp = win.addViewport(cam)
    vp.setBackgroundColour(Ogre.ColourValue(0.5, 0.5, 0.5))
    vp.setMaterialScheme(Ogre.RTShader.ShaderGenerator.DEFAULT_SCHEME_NAME)
    cm = Ogre.CompositorManager.getSingleton()
    for name in filter(None, args.chain.split(",")):
        cm.addCompositor(vp, name)
        cm.setCompositorEnabled(vp, name, True)
    for frame in range(4 if args.time else 3):
        if args.time and frame == 1:
            controllers.setFrameDelay(args.time)
        elif args.time and frame == 2:
            controllers.setFrameDelay(0.0)
            controllers.setTimeFactor(0.0)
        root.renderOneFrame()
    args.output.parent.mkdir(parents=True, exist_ok=True)
    win.writeContentsToFile(str(args.output))
    print(f"wrote {args.output}", flush=True)
    os._exit(0)             # OGRE's shutdown under Xvfb crashes now and then


if __name__ == "__main__":
    sys.exit(main())
