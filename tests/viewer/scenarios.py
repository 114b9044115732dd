"""Window scenarios, each run in its own process by ``test_viewer_window.py``
(under the session's Xvfb): ``python scenarios.py NAME OUTDIR ARGS_JSON``.

A scenario opens the browser, drives it through its input handlers (the
same calls the glfw callbacks make), saves the frames it captures as .npy
with what produced them (chain, parameters, camera, scene, size), and writes
``result.json``; the test renders the same views headless and compares.
Asserting is left to the tests, except where a scenario cannot go on.
"""
from __future__ import annotations

import io
import json
import sys
import time
from pathlib import Path

import numpy as np

from compositor.viewer.app import ViewerApp, ViewerOptions
from compositor.viewer.camera import camera_argument
from compositor.viewer.input import MOUSE_LEFT, PRESS, RELEASE, Key


class Tee(io.StringIO):
    """The console of the app: kept for the result, echoed to stderr."""

    def write(self, s: str) -> int:
        sys.stderr.write(s)
        return super().write(s)


def view_info(app: ViewerApp) -> dict:
    meta = app.metadata()
    return {"compositors": list(app.graph.chain), "label": app.state.chain_label,
            "parameters": json.loads(meta["parameters"]),
            "camera": camera_argument(app.camera.camera()), "scene": app.state.scene,
            "size": list(app.graph_size), "technique": app.state.picks.technique,
            "filter": app.state.picks.filter, "modulate": app.state.picks.modulate,
            "debug_view": app.state.picks.debug_view}


class Recorder:
    def __init__(self, app: ViewerApp, out: Path) -> None:
        self.app, self.out, self.views = app, out, []

    def capture(self, name: str, ui: bool = False) -> np.ndarray:
        self.app.step(capture=True, capture_ui=ui)
        img = self.app.captured
        np.save(self.out / f"{name}.npy", img)
        if ui:
            np.save(self.out / f"{name}-ui.npy", self.app.captured_ui)
        self.views.append({"name": name, **view_info(self.app)})
        return img


def press(app: ViewerApp, key: int, mods: int = 0) -> None:
    app.input.key(key, 0, PRESS, mods)
    app.input.key(key, 0, RELEASE, mods)


def open_app(out: Path, technique: str | None = None, filter: str | None = None,
             **kw) -> tuple[ViewerApp, Tee]:
    """A browser on the SSAO preset's ``technique`` and ``filter`` (the
    scripts' defaults when None)."""
    console = Tee()
    kw.setdefault("size", (160, 120))
    picks = {k: v for k, v in (("technique", technique), ("filter", filter)) if v is not None}
    app = ViewerApp(ViewerOptions(console=console, picks=picks, **kw))
    return app, console


def finish(app: ViewerApp, result: dict) -> dict:
    report = app.close()
    result["shutdown"] = {"tracker": report.tracker, "driver": report.driver,
                          "gl_error": report.gl_error, "clean": report.clean,
                          "failed_compiles": report.failed_compiles}
    return result


# --------------------------------------------------------------------------
def drive(out: Path, args: dict) -> dict:
    """Keys and slider events through the handlers; a frame per view."""
    app, console = open_app(out, technique="HemisphereMC", filter="NoFilter",
                            screenshot_dir=out / "shots")
    rec = Recorder(app, out)
    for _ in range(2):
        app.step()
    rec.capture("start", ui=True)
    press(app, Key.P)                              # the screenshot key
    app.step()
    press(app, Key.TAB)                            # UI off: the graph's pixels must not change
    rec.capture("no_ui")
    ui_shown = app.state.show_ui
    press(app, Key.TAB)
    press(app, Key.T)                              # next technique
    rec.capture("technique")
    press(app, Key.F)                              # next filter
    press(app, Key.M)                              # modulate on
    rec.capture("filter_modulate")
    row = next(r for r in app.rows if r.uniform == "cSampleLengthWorldSpace")
    app.panel.on_slider(row, 4.0)                  # the panel's slider handler, slider units
    rec.capture("slider")
    press(app, Key.T, mods=1)                      # Shift+T: back to the previous technique
    rec.capture("previous_technique")
    press(app, Key.G)                              # G-buffer view: depth
    rec.capture("debug_view")
    press(app, Key.G)
    rec.capture("debug_view_2")
    press(app, Key.G, mods=1)
    press(app, Key.G, mods=1)                      # Shift+G twice: back to no debug view
    press(app, Key.N)                              # next scene, its camera
    rec.capture("scene")
    # Fly: look with a drag in the view, then hold W for a few frames.
    app.input.cursor(80, 60)
    app.input.mouse_button(MOUSE_LEFT, PRESS, 0)
    app.input.cursor(95, 52)
    app.input.mouse_button(MOUSE_LEFT, RELEASE, 0)
    app.input.key(Key.W, 0, PRESS, 0)
    for _ in range(3):
        app.step()
    app.input.key(Key.W, 0, RELEASE, 0)
    rec.capture("flown")
    flown = app.camera.moved
    press(app, Key.R)                              # camera back home
    rec.capture("home")
    press(app, Key.BACKSPACE)                      # parameters back to the scripts'
    rec.capture("reset_params")
    press(app, Key.V)
    app.step()
    app.state.set_timing("off")                    # the panel's timing combo
    app.step()
    timing = app.graph.timing
    untimed = app.last_frame.stats["gpu_ms"]
    result = {"views": rec.views, "ui_shown_after_tab": ui_shown, "flown": flown,
              "vsync": app.window.vsync, "console": console.getvalue(),
              "frames": app.frames, "screenshots": [str(p) for p in app.screenshots],
              "timing_after": timing, "gpu_ms_untimed": untimed}
    return finish(app, result)


def slider_drag(out: Path, args: dict) -> dict:
    """Real ImGui input: a click on a slider, a drag in the 3D view."""
    app, console = open_app(out, technique="Crytek", filter="NoFilter", size=(640, 480))
    for _ in range(3):
        app.step()
    x0, y0, x1, y1 = app.panel.rects["cSampleLengthWorldSpace"]
    x, y = x0 + 0.75 * (x1 - x0), 0.5 * (y0 + y1)
    before = app.state.params.get("cSampleLengthWorldSpace")
    app.input.cursor(x, y)
    app.step()
    wants_mouse = app.gui.wants_mouse()
    app.input.mouse_button(MOUSE_LEFT, PRESS, 0)
    app.step()
    app.input.mouse_button(MOUSE_LEFT, RELEASE, 0)
    app.step()
    app.step(capture=True)
    np.save(out / "after.npy", app.captured)
    after = app.state.params.get("cSampleLengthWorldSpace")
    looked_over_ui = app.camera.moved
    # Ctrl+click turns the slider into a text field: typed keys are the field's.
    app.input.key(Key.LEFT_CONTROL, 0, PRESS, 2)
    app.step()
    app.input.mouse_button(MOUSE_LEFT, PRESS, 2)
    app.step()
    app.input.mouse_button(MOUSE_LEFT, RELEASE, 2)
    app.input.key(Key.LEFT_CONTROL, 0, RELEASE, 0)
    app.step()
    typing = app.gui.wants_keyboard()
    technique = app.state.picks.technique
    press(app, Key.T)                          # a browser key, but the field has the keyboard
    for ch in "3.25":
        app.input.char(ord(ch))
    app.step()
    press(app, Key.ENTER)
    app.step()
    app.step()
    typed = app.state.params.get("cSampleLengthWorldSpace")
    technique_while_typing = app.state.picks.technique
    app.step()
    keys_back = not app.gui.wants_keyboard()
    # A drag over the picture (left of the panel) turns the camera.
    app.input.cursor(40, 400)
    app.step()
    app.input.mouse_button(MOUSE_LEFT, PRESS, 0)
    app.input.cursor(90, 380)
    app.step()
    app.input.mouse_button(MOUSE_LEFT, RELEASE, 0)
    app.step()
    result = {"rect": [x0, y0, x1, y1], "before": before, "after": after,
              "typing": typing, "typed": typed, "technique": technique,
              "technique_while_typing": technique_while_typing, "keys_back": keys_back,
              "wants_mouse_over_slider": wants_mouse, "looked_over_ui": looked_over_ui,
              "looked_over_view": app.camera.moved, "yaw": app.camera.yaw,
              "view": view_info(app), "console": console.getvalue()}
    return finish(app, result)


def _wait_for_reload(app: ViewerApp, count: int, timeout: float = 20.0) -> float:
    """Step until ``count`` reloads happened; seconds it took (inf if never)."""
    t0 = time.perf_counter()
    while len(app.reloads) < count:
        if time.perf_counter() - t0 > timeout:
            return float("inf")
        app.step()
    return time.perf_counter() - t0


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new, 1))


def reload(out: Path, args: dict) -> dict:
    """Edits of the copied resources while the window runs."""
    root = Path(args["root"])
    material = root / "materials" / "SSAO" / "Crytek.material"
    glsl = root / "shaders" / "SSAO" / "CrytekFP.glsl"
    unrelated = root / "materials" / "SSAO" / "Volumetric.material"
    texture = root / "media" / "textures" / "ssao_crytek_planes_4x4.png"
    app, console = open_app(out, resources=root / "resources.cfg", technique="Crytek",
                            filter="NoFilter", watch_interval=0.05)
    rec = Recorder(app, out)
    app.step()
    rec.capture("base")
    steps: list[dict] = []

    def edit(name: str, action, capture_ui: bool = False) -> None:
        n = len(app.reloads)
        t0 = time.perf_counter()
        action()
        waited = _wait_for_reload(app, n + 1)
        rec.capture(name, ui=capture_ui)
        record = dict(app.reloads[-1]) if len(app.reloads) > n else {}
        steps.append({"name": name, "seconds": waited,
                      "since_write": time.perf_counter() - t0, "record": record,
                      "errors": list(app.errors), "running": list(app.graph.chain)})

    # 1. a good edit of a parameter's default
    edit("good", lambda: _edit(material, "param_named cSampleLengthWorldSpace float $sampleLengthWorldSpace",
                               "param_named cSampleLengthWorldSpace float 5"))
    # 2. an edit of a script the graph does not use
    edit("unrelated", lambda: unrelated.write_text(unrelated.read_text() + "\n// a comment\n"))
    good_text = material.read_text()
    # 3. a broken edit: a property with a missing value (keeps the last good graph)
    edit("broken", lambda: _edit(material, "param_named cEdgeHighlight float 0",
                                 "param_named cEdgeHighlight float"), capture_ui=True)
    # 4. the fix
    edit("fixed", lambda: material.write_text(good_text), capture_ui=True)
    good_glsl = glsl.read_text()
    # 5. a broken shader
    edit("broken_glsl", lambda: glsl.write_text(good_glsl.replace(
        "void main()", "this is not GLSL;\nvoid main()", 1)))
    # 6. a good shader edit (a comment: new text, one program to compile)
    edit("glsl_comment", lambda: glsl.write_text("// edited while the window runs\n" + good_glsl))
    # 7. an image edit: the rotation planes mirrored
    from PIL import Image
    planes = np.asarray(Image.open(texture))

    def flip() -> None:
        Image.fromarray(np.ascontiguousarray(planes[:, ::-1])).save(texture)
    edit("texture", flip)
    # 8. F5: everything reloaded and the graph rebuilt, compiling nothing new
    n = len(app.reloads)
    press(app, Key.F5)
    app.step()
    steps.append({"name": "f5", "record": dict(app.reloads[-1]) if len(app.reloads) > n else {},
                  "errors": list(app.errors)})
    result = {"views": rec.views, "steps": steps, "console": console.getvalue()}
    return finish(app, result)


def user_chain(out: Path, args: dict) -> dict:
    """A user's folder beside the project's scripts: the chain picked, a
    slider moved through the panel, the user's script edited."""
    folder = Path(args["folder"])
    app, console = open_app(out, locations=[folder], watch_interval=0.05, size=(32, 24))
    rec = Recorder(app, out)
    app.step()
    result: dict = {"start": app.state.chain_label, "chains": list(app.state.chains)}

    def rows() -> dict:
        return {r.uniform: {"label": r.spec.label, "lo": r.spec.lo, "hi": r.spec.hi,
                            "default": r.default, "declared": r.spec.declared,
                            "group": r.group} for r in app.rows}
    app.state.set_chain("Mine/Tinted")          # what the chain picker calls
    app.step()
    rec.capture("picked")
    result["rows"] = rows()
    row = next(r for r in app.rows if r.uniform == "cGain")
    app.panel.on_slider(row, 1.5)               # what the slider calls
    rec.capture("slider")
    n = len(app.reloads)
    _edit(folder / "mine.material", 'float 0.5  //! range 0 2 label "gain"',
          'float 0.25  //! range 0 8 label "strength"')
    result["reload_seconds"] = _wait_for_reload(app, n + 1)
    app.step()
    result["reload"] = dict(app.reloads[-1]) if len(app.reloads) > n else {}
    result["rows_after"] = rows()
    rec.capture("kept")                          # the user's 1.5 stays
    app.reset_params()
    rec.capture("reset")                         # the script's new 0.25
    result["views"] = rec.views
    result["console"] = console.getvalue()
    return finish(app, result)


def resize(out: Path, args: dict) -> dict:
    app, console = open_app(out, technique="HorizonBased", filter="BoxFilter")
    rec = Recorder(app, out)
    app.step()
    rec.capture("before")
    app.window.set_size(200, 150)
    deadline = time.perf_counter() + 5
    while app.graph_size != (200, 150) and time.perf_counter() < deadline:
        app.step()
    rec.capture("after", ui=True)
    result = {"views": rec.views, "state_size": list(app.state.size),
              "framebuffer": list(app.window.framebuffer_size), "console": console.getvalue()}
    return finish(app, result)


def mixed(out: Path, args: dict) -> dict:
    """Headless rendering, a window, headless again, in one process."""
    from compositor.api import Resources
    from compositor.scene.presets import load_sample
    scene = load_sample("cornell")
    chain = "SSAO/Crytek/NoFilter"
    with Resources.from_cfg() as res:
        before = res.render(chain, (160, 120), scene, output_format="PF_BYTE_RGBA")
        app, console = open_app(out, technique="Crytek", filter="NoFilter")
        app.step()
        app.step(capture=True)
        window = app.captured
        result = finish(app, {"console": console.getvalue()})
        after = res.render(chain, (160, 120), scene, output_format="PF_BYTE_RGBA")
        result["gl_error_after"] = res.context.ctx.error
    np.save(out / "before.npy", before)
    np.save(out / "window.npy", window)
    np.save(out / "after.npy", after)
    return result


SCENARIOS = {"mixed": mixed, "drive": drive, "slider_drag": slider_drag, "reload": reload, "resize": resize,
             "user_chain": user_chain}


def main() -> int:
    name, out = sys.argv[1], Path(sys.argv[2])
    args = json.loads(sys.argv[3]) if len(sys.argv) > 3 else {}
    result = SCENARIOS[name](out, args)
    (out / "result.json").write_text(json.dumps(result, indent=1, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
