"""OGRE 1.12's side of README's Speed tables: the original SSAO sample's
scripts (../shared/ogre-scripts/SSAO, OGRE's own shaders) rendering one of
our scenes, whole frames timed, written as a baseline file that
``compositor bench --baseline FILE`` reads.

    .venv/bin/python tools/ogre_bench.py --sample cathedral --frames 15 \\
        -o docs/baselines/ogre-1.12-cathedral-800x600.json

Needs Debian's OGRE (``apt-get install python3-ogre-1.12 xvfb``: the bindings
are for /usr/bin/python3) and runs it under ``xvfb-run``. Two processes: this
one (the project's venv) writes the scene's meshes as flat binary arrays, a
child ``/usr/bin/python3`` (this file with ``--ogre``) builds them as OGRE
meshes (ManualObject) and for the plain scene and every technique x filter of
the sample renders warm-up frames, then ``--frames`` frames each wall-clock
timed; medians. The G-buffer is OGRE's: its run-time shader system's
``gbuffer normal_viewdepth viewpos`` (scheme GBuffer), as the sample's C++
hands it to every object through handleSchemeNotFound.

What one frame is (``--present``):

- ``finish`` (the default): the window's viewport rendered without the swap
  (``RenderWindow.update(false)``, between the frame-started and frame-ended
  events ``renderOneFrame`` fires) and ``glFinish``: the GPU has finished the
  frame and nothing is read back or shown, which is what one of our frames is
  (``Graph.render``: its passes, then ``ctx.finish()``, no read-back).
- ``swap``: ``renderOneFrame``, whose buffer swap to the Xvfb window waits for
  llvmpipe to finish the frame and then copies it to the X server: a present
  our offscreen frames do not pay.

The plain scene's materials are what ours draws: a mesh whose material is
BaseWhite gets OGRE's built-in BaseWhite (back faces culled, OGRE's default);
a mesh whose material's first pass samples a texture (the cathedral's
Cathedral/Stone) gets BaseWhite with that texture in a unit (same file,
addressing and filtering; its ``uv0``), lit and modulated by OGRE's run-time
shader system as a fixed-function pass. Before this the floor was drawn
untextured, which is less work than ours does.
"""
from __future__ import annotations

import argparse
import datetime
import json
import os
import statistics
import struct
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ogre_reference import light_scene  # noqa: E402  (Debian's Python runs these tools)

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent.parent / "shared" if not (ROOT.parent / "shared").is_dir() else ROOT.parent / "shared"
TECHNIQUES = ["HemisphereMC", "Crytek", "HorizonBased", "Volumetric", "UnsharpMask",
              "CreaseShading"]
FILTERS = ["NoFilter", "CrossBilateralFilter"]


# -- the project's side ------------------------------------------------------
def mesh_texture(catalog, material: str) -> dict | None:
    """The texture unit the first pass of ``material`` samples (its file,
    addressing and filtering), None for an untextured material."""
    mat = catalog.get("material", material)      # None: drawn with BaseWhite, as OGRE does
    if mat is None or not mat.techniques or not mat.techniques[0].passes:
        return None
    for tu in mat.techniques[0].passes[0].texture_units:
        if tu.content_type == "named" and tu.texture:
            rf = catalog.find_file(tu.texture, catalog.group_of_material(material))
            return {"file": str(rf.path), "address": tu.address_mode[0],
                    "filtering": list(tu.filtering)}
    return None


def export_scene(sample: str, folder: Path, textures: bool = True) -> dict:
    sys.path.insert(0, str(ROOT))
    import numpy as np

    from compositor.api import Resources
    from compositor.scene.presets import load_sample

    scene = load_sample(sample)
    meshes = []
    with Resources.from_cfg() as res:
        by_material = {m.material: mesh_texture(res.catalog, m.material) for m in scene.meshes}
    for i, m in enumerate(scene.meshes):
        tex = by_material[m.material] if textures and m.uvs is not None else None
        cols = [m.vertices, m.normals] + ([m.uvs] if tex else [])
        v = np.concatenate(cols, axis=1).astype("<f4")
        (folder / f"m{i}.v").write_bytes(v.tobytes())
        (folder / f"m{i}.i").write_bytes(np.ascontiguousarray(m.faces, dtype="<u4").tobytes())
        meshes.append({"name": m.name, "vertices": len(m.vertices), "faces": len(m.faces),
                       "texture": tex})
    c = scene.camera
    return {"scene": scene.name, "triangles": scene.triangle_count, "meshes": meshes,
            "camera": {"position": list(map(float, c.position)),
                       "target": list(map(float, c.target)), "fovy": float(c.fovy),
                       "near": float(c.near), "far": float(c.far)},
            "background": list(scene.background)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sample", default="cornell")
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--frames", type=int, default=15)
    ap.add_argument("--warmup", type=int, default=5)
    ap.add_argument("--untextured", action="store_true",
                    help="every mesh with plain BaseWhite, no texture (as before the floor's "
                         "texture was handed to OGRE)")
    ap.add_argument("--present", choices=["finish", "swap"], default="finish",
                    help="end each frame with glFinish and no swap (as ours), or with "
                         "renderOneFrame's swap to the window (see above)")
    ap.add_argument("--techniques", default=",".join(TECHNIQUES))
    ap.add_argument("--filters", default=",".join(FILTERS))
    ap.add_argument("--ogre-media", type=Path, default=None,
                    help="OGRE 1.12's Samples/Media (a source checkout): the SSAO sample's "
                         "GLSL programs, which neither Debian nor ../shared holds")
    ap.add_argument("-o", "--output", type=Path, required=True)
    ap.add_argument("--ogre", type=Path, help=argparse.SUPPRESS)   # the child's job file
    args = ap.parse_args(argv)
    if args.ogre:
        return ogre_main(args.ogre)
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        job = export_scene(args.sample, folder, textures=not args.untextured)
        w, h = (int(x) for x in args.size.lower().split("x"))
        job.update({"folder": str(folder), "size": [w, h], "frames": args.frames,
                    "warmup": args.warmup, "present": args.present,
                    "media": str(SHARED / "ogre-media"),
                    "scripts": str(SHARED / "ogre-scripts"),
                    "sample_media": str(args.ogre_media) if args.ogre_media else None,
                    "cells": [[t, f] for t in args.techniques.split(",") if t
                              for f in args.filters.split(",") if f],
                    "result": str(folder / "result.json")})
        (folder / "job.json").write_text(json.dumps(job))
        for attempt in range(3):            # OGRE under Xvfb segfaults now and then at start
            r = subprocess.run(["xvfb-run", "-a", "-s", f"-screen 0 {w + 64}x{h + 64}x24",
                                "/usr/bin/python3", __file__, "-o", "-", "--ogre",
                                str(folder / "job.json")])
            # the result is written before OGRE shuts down, which may crash
            if (folder / "result.json").is_file():
                break
            print(f"OGRE run failed (exit {r.returncode}), retrying", file=sys.stderr)
        else:
            print("OGRE never finished a run", file=sys.stderr)
            return 1
        result = json.loads((folder / "result.json").read_text())
    load = os.getloadavg()
    what = ("the original SSAO sample's scripts" if job["cells"] else
            "the plain scene only (no compositor), every mesh drawn with OGRE's built-in "
            "BaseWhite (back faces culled, as OGRE's default), a textured material's mesh "
            "with its texture in a unit of it" if not args.untextured else
            "the plain scene only (no compositor), every mesh drawn with OGRE's built-in "
            "BaseWhite (back faces culled, as OGRE's default), no texture")
    ends = ("each frame ended with glFinish, no swap, no read-back"
            if args.present == "finish" else "each frame renderOneFrame with its swap")
    out = {"label": f"OGRE 1.12 (Debian's python3-ogre-1.12), {what}, scene {job['scene']} "
                    f"({job['triangles']} triangles), {w}x{h}, Mesa llvmpipe under Xvfb, "
                    f"whole frames wall clock ({ends}), medians of {args.frames}",
           "measured": datetime.datetime.now().isoformat(timespec="minutes"),
           "how": f"python tools/ogre_bench.py --sample {args.sample} --size {args.size} "
                  f"--frames {args.frames} --present {args.present}"
                  f"{' --untextured' if args.untextured else ''}; load average after "
                  f"{load[0]:.1f}",
           "present": args.present,
           "scene": job["scene"], "size": [w, h],
           "baseline": {"frame_ms": result["plain"]},
           "fastest_frame_ms": result.get("fastest", {}).get("plain"),
           "records": [{"technique": t, "filter": f, "frame_ms": ms}
                       for (t, f), ms in ((tuple(k.split("/")), v)
                                          for k, v in result["cells"].items())],
           "failed": result.get("failed", [])}
    text = json.dumps(out, indent=1) + "\n"
    if str(args.output) == "-":
        sys.stdout.write(text)
    else:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(text)
        print(f"wrote {args.output}")
    return 0


# -- OGRE's side (/usr/bin/python3, Debian's bindings) -------------------------
_FILTERING = {"none": "FO_NONE", "point": "FO_POINT", "linear": "FO_LINEAR",
              "anisotropic": "FO_ANISOTROPIC"}
_ADDRESS = {"wrap": "TAM_WRAP", "clamp": "TAM_CLAMP", "mirror": "TAM_MIRROR",
            "border": "TAM_BORDER"}


def textured_material(Ogre, name: str, tex: dict) -> str:
    """BaseWhite with ``tex`` in a texture unit: OGRE's fixed-function
    modulate of the lit colour by the texture, as our textured lit material."""
    mat = Ogre.MaterialManager.getSingleton().getByName("BaseWhite").clone(name)
    path = Path(tex["file"])
    Ogre.ResourceGroupManager.getSingleton().addResourceLocation(
        str(path.parent), "FileSystem", Ogre.RGN_DEFAULT)
    tu = mat.getTechnique(0).getPass(0).createTextureUnitState(path.name)
    tu.setTextureAddressingMode(getattr(Ogre.TextureUnitState, _ADDRESS[tex["address"]]))
    mn, mg, mp = (getattr(Ogre, _FILTERING[f]) for f in tex["filtering"])
    tu.setTextureFiltering(mn, mg, mp)
    return name


def ogre_main(job_file: Path) -> int:
    import Ogre
    import Ogre.Bites
    import Ogre.RTShader

    job = json.loads(Path(job_file).read_text())
    w, h = job["size"]

    class SchemeHandler(Ogre.MaterialManager_Listener):
        """The sample's handleSchemeNotFound: every object draws the GBuffer
        scheme with SSAO/GBuffer's RTSS technique."""

        def handleSchemeNotFound(self, index, scheme, mat, lod, rend):
            if scheme != "GBuffer":
                return None
            g = Ogre.MaterialManager.getSingleton().getByName("SSAO/GBuffer")
            for t in g.getTechniques():
                if t.getSchemeName() == "GBuffer":
                    return t
            return None

    class App(Ogre.Bites.ApplicationContext):
        def oneTimeConfig(self):
            # no config dialog: OGRE's GL3Plus render system, as the sample ran
            root = self.getRoot()
            rs = root.getRenderSystemByName("OpenGL 3+ Rendering Subsystem")
            root.setRenderSystem(rs)
            return True

        def locateResources(self):
            # not Bites' own: Debian's resources.cfg names packs it does not ship
            rgm = Ogre.ResourceGroupManager.getSingleton()
            for sub in ("RTShaderLib/materials", "RTShaderLib/GLSL", "ShadowVolume"):
                rgm.addResourceLocation(f"/usr/share/OGRE/Media/{sub}", "FileSystem",
                                        "OgreInternal")
            media = Path(job["media"])
            for sub in ("materials/programs/GLSL", "materials/programs/GLSL120",
                        "materials/programs/GLSL150", "materials/programs/GLSL400",
                        "materials/textures"):
                rgm.addResourceLocation(str(media / sub), "FileSystem", "SSAO")
            rgm.addResourceLocation(job["scripts"], "FileSystem", "SSAO")
            rgm.addResourceLocation(str(Path(job["scripts"]) / "SSAO"), "FileSystem", "SSAO")
            if job.get("sample_media"):
                sm = Path(job["sample_media"])
                for sub in ("materials/programs/SSAO", "materials/programs/GLSL",
                            "materials/programs/GLSL150", "materials/textures/SSAO"):
                    if (sm / sub).is_dir():
                        rgm.addResourceLocation(str(sm / sub), "FileSystem", "SSAO")

    app = App("ogre_bench")
    app.initApp()
    root = app.getRoot()
    win = app.getRenderWindow()
    win.resize(w, h)
    scn = root.createSceneManager()
    shadergen = Ogre.RTShader.ShaderGenerator.getSingleton()
    shadergen.addSceneManager(scn)
    handler = SchemeHandler()
    Ogre.MaterialManager.getSingleton().addListener(handler)
    light_scene(Ogre, scn)
    folder = Path(job["folder"])
    for i, m in enumerate(job["meshes"]):
        vb = (folder / f"m{i}.v").read_bytes()
        ib = (folder / f"m{i}.i").read_bytes()
        tex = m.get("texture")
        mo = scn.createManualObject(f"mesh{i}")
        mo.begin(textured_material(Ogre, f"bench/Textured{i}", tex) if tex else "BaseWhite",
                 Ogre.RenderOperation.OT_TRIANGLE_LIST)
        for vals in struct.iter_unpack("<8f" if tex else "<6f", vb):
            mo.position(vals[0], vals[1], vals[2])
            mo.normal(vals[3], vals[4], vals[5])
            if tex:
                mo.textureCoord(vals[6], vals[7])
        for a, b, c in struct.iter_unpack("<3I", ib):
            mo.triangle(a, b, c)
        mo.end()
        mesh = mo.convertToMesh(f"bench_mesh{i}")
        ent = scn.createEntity(mesh)
        scn.getRootSceneNode().createChildSceneNode().attachObject(ent)
    cam = scn.createCamera("cam")
    c = job["camera"]
    cam.setNearClipDistance(c["near"])
    cam.setFarClipDistance(c["far"])
    cam.setFOVy(Ogre.Radian(Ogre.Degree(c["fovy"])))
    cam.setAspectRatio(w / h)
    cn = scn.getRootSceneNode().createChildSceneNode()
    cn.attachObject(cam)
    cn.setPosition(Ogre.Vector3(*c["position"]))
    cn.lookAt(Ogre.Vector3(*c["target"]), Ogre.Node.TS_WORLD)
    vp = win.addViewport(cam)
    vp.setBackgroundColour(Ogre.ColourValue(*job["background"][:3]))
    cm = Ogre.CompositorManager.getSingleton()

    if job.get("present", "finish") == "finish":
        import ctypes

        # OGRE's context is current on this thread: GL's own finish is the end
        # of a frame as ours ends (RenderSystem has no finish of its own)
        gl_finish = ctypes.CDLL("libGL.so.1").glFinish

        def one_frame() -> None:
            root._fireFrameStarted()
            win.update(False)
            gl_finish()
            root._fireFrameEnded()
    else:
        one_frame = root.renderOneFrame

    fastest = {}

    def frames(name: str = "plain") -> float:
        for _ in range(job["warmup"]):
            one_frame()
        ts = []
        for _ in range(job["frames"]):
            t = time.perf_counter()
            one_frame()
            ts.append((time.perf_counter() - t) * 1e3)
        fastest[name] = round(min(ts), 2)
        return round(statistics.median(ts), 2)

    result = {"plain": frames(), "cells": {}, "failed": [], "fastest": fastest}
    for t, f in job["cells"]:
        names = ["SSAO/GBuffer", f"SSAO/{t}", f"SSAO/Post/{f}"]
        # a compositor whose materials OGRE cannot use renders nothing: its
        # frame is not the sample's, so it is not timed
        unsupported = []
        for n in names:
            comp = Ogre.CompositorManager.getSingleton().getByName(n, "SSAO")
            if comp is None:
                unsupported.append(f"{n} (not defined)")
                continue
            comp.load()
            if comp.getNumSupportedTechniques() == 0:
                unsupported.append(f"{n} (no supported technique)")
        if unsupported:
            result["failed"].append(f"{t}/{f}: " + ", ".join(unsupported))
            print(t, f, "not run:", unsupported, flush=True)
            continue
        try:
            for n in names:
                cm.addCompositor(vp, n)
                cm.setCompositorEnabled(vp, n, True)
            result["cells"][f"{t}/{f}"] = frames(f"{t}/{f}")
        except Exception as exc:              # a compositor OGRE cannot build
            result["failed"].append(f"{t}/{f}: {exc}")
        finally:
            for n in reversed(names):
                try:
                    cm.removeCompositor(vp, n)
                except Exception:
                    pass
        print(t, f, result["cells"].get(f"{t}/{f}"), flush=True)
    Path(job["result"]).write_text(json.dumps(result))
    app.closeApp()
    return 0


if __name__ == "__main__":
    sys.exit(main())
