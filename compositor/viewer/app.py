"""The browser: one window, one render graph, the loop around them.

It shows any chain or compositor of the resource groups (a user's own
scripts through ``--resources`` or ``--location``), with a slider for each
parameter of the materials its passes use; the SSAO sample's pickers appear
when the scripts hold the sample.

:class:`ViewerApp` owns the window, the resources (scripts, GL caches) on the
window's context, the running :class:`~compositor.api.Graph`, the scenes, the
state and the camera. One :meth:`ViewerApp.step` is one frame:

1. poll the window (callbacks feed the :class:`InputHandler`, which changes
   the :class:`ViewerState` and the camera);
2. fly the camera for the time since the last frame;
3. hot reload: poll the resource files, recompile scripts, decide;
4. make what runs match the state (:meth:`ViewerApp.sync`): the chain
   (``Graph.rebuild``, which keeps the old graph when the new one fails),
   the window size (rebuild at the new size), the scene, parameters
   (``Graph.set_param``, no rebuild), vsync;
5. render the graph into the window's framebuffer, the same executor and
   graph as ``compositor render`` uses headless, read it back if a
   screenshot is due (before the UI is drawn over it);
6. draw the UI and swap.

User errors never end the loop: a chain that does not build, a shader that
does not compile, a script that does not parse, a mesh that does not load
are shown in the window and printed on the console once each, and the last
good graph keeps running. With ``frames`` (``--frames N``) the loop runs N
frames and stops; there a graph that cannot be built is an error.
"""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from compositor.errors import CompositorError, ScriptError, ShaderError, UsageError
from compositor.scene.camera import Camera
from compositor.scene.model import Scene
from compositor.viewer.camera import FlyCamera, camera_argument, default_speed
from compositor.viewer.chains import browsable_chains
from compositor.viewer.deps import graph_dependencies
from compositor.viewer.input import InputHandler
from compositor.viewer.overlay import FrameHistory, overlay_lines
from compositor.viewer.params import ParamInfo, graph_params
from compositor.viewer.reload import HotReload
from compositor.viewer.preset import Preset, default_preset
from compositor.viewer.screenshot import save_png, screenshot_name, unique_path, view_metadata
from compositor.viewer.state import ViewerState
from compositor.viewer.window import Window

#: The scene name a --mesh file gets in the scene list.
MESH_PREFIX = "file:"


@dataclass
class ViewerOptions:
    resources: Path | None = None           # resources.cfg (default: the project's)
    locations: list[Path] = field(default_factory=list)
    chain: str | None = None                # --chain (None: the preset's, else the first chain)
    #: The preset's start picks, checked against the scripts (the SSAO
    #: preset's: ``technique``, ``filter``, ``modulate``, ``debug_view``).
    picks: dict[str, Any] = field(default_factory=dict)
    sample: str | None = None               # --sample (default: the first of samples.cfg)
    mesh: Path | None = None                # --mesh instead of a sample
    camera: Camera | None = None            # --camera for the first scene
    samples_cfg: Path | None = None
    size: tuple[int, int] = (800, 600)
    sets: list[tuple[str, Any]] = field(default_factory=list)
    timing: str = "auto"
    vsync: bool = True
    ui: bool = True
    visible: bool = True
    watch: bool = True
    watch_interval: float = 0.1
    screenshot_dir: Path = Path(".")
    context_api: str = "auto"               # auto | egl | native
    console: TextIO | None = None           # where messages go (default: stderr)
    #: Pickers on top of the chain list (default: the SSAO sample's).
    preset: "Preset | None" = None


@dataclass
class ShutdownReport:
    """What was left when the browser closed (all zero when it cleaned up).

    ``failed_compiles``: GLSL programs that failed to compile this session.
    moderngl 5.13 does not delete the program object of a failed
    ``ctx.program()`` (``tests/viewer/test_viewer_params.py`` shows it), so the
    driver keeps one program name per failed compile; that many are allowed.
    """

    tracker: dict[str, int]                 # our objects still alive, by kind
    driver: dict[str, int]                  # GL names the driver still knows, by kind
    gl_error: str
    failed_compiles: int = 0

    @property
    def clean(self) -> bool:
        driver = dict(self.driver)
        driver["program"] = max(0, driver.get("program", 0) - self.failed_compiles)
        return (not any(v for k, v in self.tracker.items() if k != "query")
                and not any(v for k, v in driver.items() if k != "query")
                and self.gl_error == "GL_NO_ERROR")


def _format_error(exc: BaseException) -> str:
    if isinstance(exc, ScriptError):
        return exc.format()
    return str(exc)


class ViewerApp:
    def __init__(self, options: ViewerOptions) -> None:
        self.options = options
        self.console = options.console if options.console is not None else sys.stderr
        self.window: Window | None = None
        self.gui = None
        self.graph = None
        self.resources = None
        self.reload = None
        self.failed_compiles = 0
        self.shutdown_report: ShutdownReport | None = None
        self._closed = False
        self._printed: set[str] = set()
        try:
            self._open()
        except BaseException:
            self.close()
            raise

    # ------------------------------------------------------------------
    # set-up
    # ------------------------------------------------------------------
    def _open(self) -> None:
        from compositor.api import Resources
        from compositor.resource_groups import default_resources_cfg
        from compositor.scene.presets import sample_names

        o = self.options
        cfg = o.resources if o.resources is not None else default_resources_cfg()
        if not Path(cfg).is_file():
            raise UsageError(f"resource config '{cfg}' does not exist")
        scenes = [] if o.mesh is None else [MESH_PREFIX + str(o.mesh)]
        scenes += sample_names(o.samples_cfg)
        first = scenes[0] if o.mesh is not None else (o.sample or (scenes[0] if scenes else ""))
        if not scenes:
            raise UsageError("no scene: samples.cfg lists none; give --mesh FILE")
        self._scenes: dict[str, Scene] = {}
        self.scene = self._load_scene(first)          # before the window: errors are cheap
        if o.camera is not None:
            self.scene.camera = o.camera

        self.window = Window(o.size, "compositor view", vsync=o.vsync, visible=o.visible,
                             api=o.context_api)
        self.glctx = self.window.glctx
        self.resources = Resources.from_cfg(cfg, context=self.glctx)
        for loc in o.locations:
            self.resources.add_location(loc)
        self.preset: Preset = o.preset if o.preset is not None else default_preset()
        picks = self.preset.picks(self.resources.catalog, **o.picks)
        self.state = ViewerState.initial(
            picks, scenes, first, custom_chain=o.chain or None,
            chains=browsable_chains(self.resources.catalog), size=self.window.framebuffer_size, vsync=o.vsync, show_ui=o.ui, timing=o.timing)
        for name, value in o.sets:
            self.state.set_param(name, value)
        self.camera = FlyCamera(self.scene.camera, default_speed(self.scene.extent))
        if o.ui:
            from compositor.viewer.gui import Gui
            from compositor.viewer.panel import Panel
            self.gui = Gui()
            self.panel = Panel(self.gui.imgui, self.reset_params, self.preset)
        self.input = InputHandler(self.state, self.camera, self.gui)
        self.window.install(self.input)
        self.reload = HotReload(self.resources, o.watch_interval) if o.watch else None
        self.history = FrameHistory()

        self.graph = None
        self.graph_key: tuple | None = None       # (chain key, timing) of the running graph
        self.graph_size: tuple[int, int] | None = None
        self.graph_error: CompositorError | None = None
        self._failed: tuple | None = None          # what was tried and failed
        self.rows: list[ParamInfo] = []
        self._rows_dirty = False
        self._params_applied = -1
        self._accepted: set[str] = set()
        self._unchecked_sets = {name for name, _ in o.sets}
        self.set_errors: list[str] = []
        self.notice = ""
        self.scene_error: str | None = None
        self.frames = 0
        self.last_frame = None
        self.captured: np.ndarray | None = None
        self.captured_ui: np.ndarray | None = None
        self.screenshots: list[Path] = []
        self.reloads: list[dict] = []
        self._last_t = time.perf_counter()
        self._title = ""
        self.sync()

    # ------------------------------------------------------------------
    # scenes
    # ------------------------------------------------------------------
    def _load_scene(self, name: str) -> Scene:
        scene = self._scenes.get(name)
        if scene is not None:
            return scene
        if name.startswith(MESH_PREFIX):
            from compositor.scene.load import load_mesh
            scene = load_mesh(Path(name[len(MESH_PREFIX):]))
        else:
            from compositor.scene.presets import load_sample
            scene = load_sample(name, self.options.samples_cfg)
        self._scenes[name] = scene
        return scene

    def _switch_scene(self) -> None:
        name = self.state.scene
        try:
            scene = self._load_scene(name)
        except CompositorError as exc:
            self.scene_error = _format_error(exc)
            self._say(self.scene_error)
            # Stay on the scene that works.
            self.state.scene = next(k for k, v in self._scenes.items() if v is self.scene)
            return
        self.scene_error = None
        self.scene = scene
        self.camera.reset(scene.camera, default_speed(scene.extent))
        self._rows_dirty = True
        self._refresh_deps()

    # ------------------------------------------------------------------
    # the graph
    # ------------------------------------------------------------------
    def _chain(self):
        s = self.state
        if s.custom_chain is not None:
            return s.custom_chain
        return self.preset.chain(self.resources.catalog, s.picks)

    def _wanted(self) -> tuple:
        return (self.state.chain_key(), self.state.timing)

    def build(self, force: bool = False) -> bool:
        """Make the running graph the one the state asks for; True on success.
        A failure leaves the previous graph running and sets ``graph_error``."""
        wanted = self._wanted()
        size = tuple(self.state.size)
        attempt = (wanted, size)
        if not force and self.graph is not None and self.graph_key == wanted \
                and self.graph_size == size:
            return True
        if not force and self._failed == attempt:
            return False                     # tried already; wait for an edit
        t0 = time.perf_counter()
        programs0 = self.glctx.tracker.created["program"]
        try:
            chain = self._chain()
            if self.graph is None or self.graph_key is None or self.graph_key[1] != wanted[1]:
                # A new timing mode needs a new executor; so does the first graph.
                graph = self.resources.compile(chain, size, target=self.glctx.screen,
                                               timing=self.state.timing)
                if self.graph is not None:
                    self.graph.release()
                self.graph = graph
            else:
                self.graph.rebuild(chain, size)
        except CompositorError as exc:
            if isinstance(exc, ShaderError) and any(
                    w in exc.message for w in ("shader:", "compile error", "link error")):
                self.failed_compiles += 1
            self.graph_error = exc
            self._failed = attempt
            self._say(_format_error(exc))
            return False
        self.graph_key, self.graph_size = wanted, size
        self.graph_error, self._failed = None, None
        ms = (time.perf_counter() - t0) * 1e3
        compiled = self.glctx.tracker.created["program"] - programs0
        self.last_build = {"ms": ms, "programs_compiled": compiled, "chain": self.graph.chain}
        self.history.clear_stats()
        self._new_rows()
        self._apply_params()
        # Scene materials are made ready at the first frame: look again then.
        self._rows_dirty = True
        self._refresh_deps()
        return True

    def _refresh_deps(self) -> None:
        if self.reload is not None and self.graph is not None:
            self.reload.deps = graph_dependencies(self.graph.plan, self.resources.catalog,
                                                  self.scene)

    def _apply_params(self) -> None:
        """Every row's value (the user's, else the script's), then the user's
        other values the graph takes (``material:name`` ones included)."""
        g = self.graph
        accepted = set(g.params)
        names = {r.uniform for r in self.rows}
        for row in self.rows:
            self._set(row.uniform, self.state.params.get(row.uniform, row.default))
        for name, value in self.state.params.items():
            if name not in names and name in accepted:
                self._set(name, value)
        self._params_applied = self.state.params_version
        self._accepted = accepted
        if self._unchecked_sets:
            unknown = sorted(n for n in self._unchecked_sets if n not in accepted)
            self._unchecked_sets = set()
            if unknown:
                known = ", ".join(sorted(n for n in accepted if ":" not in n)) or "none"
                self.set_errors = [f"--set {n}: no material of {self.state.chain_label} has a "
                                   f"parameter '{n}' (it has: {known})" for n in unknown]
                for m in self.set_errors:
                    self._say(m)

    def _set(self, name: str, value: Any) -> None:
        try:
            self.graph.set_param(name, value)
        except CompositorError as exc:
            self._say(_format_error(exc))

    def _new_rows(self) -> None:
        self.rows = graph_params(self.graph.plan, self.resources.catalog, self.graph.params,
                                 self.scene)
        for row in self.rows:
            row.spec = self.preset.annotate(row.uniform.rpartition(":")[2], row.spec)

    def _rows_stale(self) -> bool:
        """Whether the scripts now declare other sliders or values than the rows show."""
        fresh = graph_params(self.graph.plan, self.resources.catalog, self.graph.params,
                             self.scene)
        def key(rows: list[ParamInfo]) -> list[tuple]:
            return [(r.uniform, r.spec.label, r.spec.lo, r.spec.hi, r.spec.scale, r.spec.kind,
                     r.spec.log, r.spec.description, r.default) for r in rows]
        return key(fresh) != key(self.rows)

    def reset_params(self) -> None:
        """Every parameter back to the scripts' values."""
        self.state.params.clear()
        self.state.params_version += 1

    # ------------------------------------------------------------------
    # state -> what runs
    # ------------------------------------------------------------------
    def sync(self) -> None:
        s = self.state
        if s.quit_requested:
            return
        if s.scene != self._scene_name():
            self._switch_scene()
        if s.camera_reset_requested:
            s.camera_reset_requested = False
            self.camera.reset(self.scene.camera)
        if s.params_reset_requested:
            s.params_reset_requested = False
            self.reset_params()
        if s.reload_requested:
            s.reload_requested = False
            if self.reload is not None:
                self._hot_reload(self.reload.everything())
            else:
                self.resources.reload()
                self.build(force=True)
        if s.size[0] > 0 and s.size[1] > 0:
            self.build()
        if self.graph is not None and self._params_applied != s.params_version:
            self._apply_params()
        if self.window.vsync != s.vsync:
            self.window.set_vsync(s.vsync)
        title = f"compositor view: {s.chain_label} on {s.scene}"
        if title != self._title:
            self._title = title
            self.window.set_title(title)

    def _scene_name(self) -> str:
        return next((k for k, v in self._scenes.items() if v is self.scene), "")

    # ------------------------------------------------------------------
    # hot reload
    # ------------------------------------------------------------------
    def _hot_reload(self, changes=None) -> None:
        if self.reload is None:
            return
        if changes is None:
            changes = self.reload.poll()
        if not changes:
            return
        t0 = time.perf_counter()
        failing = self.graph_error is not None or self.graph is None
        decision = self.reload.decide(changes, failing=failing)
        record = {"changes": sorted(changes.all), "decision": decision.reasons,
                  "rebuilt": False, "blocked": bool(decision.blocking)}
        for e in decision.blocking:
            self._say(e.format())
        if decision.scripts_reloaded and not decision.blocking:
            catalog = self.resources.catalog
            if self.state.picks is not None:
                self.preset.refresh(self.state.picks, catalog)
            self.state.update_chains(browsable_chains(catalog))
            # Declared ranges and labels may have changed with the scripts.
            self._rows_dirty = True
        if decision.scene_changed:
            name = self._scene_name()
            self._scenes.pop(name, None)
            try:
                self.scene = self._load_scene(name)
                self.scene_error = None
            except CompositorError as exc:
                self.scene_error = _format_error(exc)
                self._say(self.scene_error)
        ok = True
        if decision.rebuild and not decision.blocking:
            ok = self.build(force=True)
            record["rebuilt"] = ok
            if ok:
                record.update(self.last_build)
        elif decision.scene_changed:
            self._refresh_deps()
        record["ms"] = (time.perf_counter() - t0) * 1e3
        record["scripts_ms"] = decision.scripts_ms
        self.reloads.append(record)
        what = str(changes)
        if decision.blocking:
            self.notice = f"{what}: errors, the last good graph keeps running"
        elif record["rebuilt"]:
            self.notice = (f"{what}: rebuilt in {record['ms']:.0f} ms "
                           f"({record['programs_compiled']} program"
                           f"{'s' if record['programs_compiled'] != 1 else ''} compiled)")
        elif not ok:
            self.notice = f"{what}: the rebuild failed, the last good graph keeps running"
        else:
            self.notice = f"{what}: " + "; ".join(decision.reasons)
        print(f"view: {self.notice}", file=self.console)

    # ------------------------------------------------------------------
    # frames
    # ------------------------------------------------------------------
    @property
    def errors(self) -> list[str]:
        """What the window shows in red: script errors, the failed build, the scene."""
        out = [e.format() for e in (self.reload.errors if self.reload is not None else [])]
        if self.graph_error is not None:
            msg = _format_error(self.graph_error)
            if msg not in out:
                out.append(msg)
        if self.scene_error:
            out.append(self.scene_error)
        return out

    def _say(self, message: str) -> None:
        if message not in self._printed:
            self._printed.add(message)
            print(message, file=self.console)

    def step(self, capture: bool = False, capture_ui: bool = False):
        """One frame (see the module docstring); returns the graph's Frame or None.
        ``capture``: keep the rendered image (before the UI) in ``captured``;
        ``capture_ui``: keep what the window shows (UI included) in ``captured_ui``."""
        now = time.perf_counter()
        dt, self._last_t = now - self._last_t, now
        self.window.poll()
        if self.window.should_close():
            self.state.request_quit()
        self.camera.update(dt)
        self._hot_reload()
        self.sync()
        fb = self.window.framebuffer_size
        frame = None
        if self.graph is not None and fb[0] > 0 and fb[1] > 0 and self.graph_size == tuple(fb):
            try:
                frame = self.graph.render(self.scene, self.camera.camera(), finish=False)
            except CompositorError as exc:      # e.g. a mesh with an unknown material
                self.scene_error = _format_error(exc)
                self._say(self.scene_error)
            else:
                self.last_frame = frame
                self.history.push(now, frame.stats)
                if self._rows_dirty:
                    self._rows_dirty = False
                    if set(self.graph.params) != self._accepted or self._rows_stale():
                        self._new_rows()
                        self._apply_params()
                if capture or self.state.screenshot_requests:
                    self.captured = frame.image
                    while self.state.screenshot_requests > 0:
                        self.state.screenshot_requests -= 1
                        self.screenshot()
        else:
            self.history.push(now, None)
            self.glctx.ctx.screen.use()
            self.glctx.ctx.clear(0.15, 0.15, 0.15, 1.0)
        if self.gui is not None and fb[0] > 0 and fb[1] > 0:
            self.glctx.go_home()
            self.gui.frame(dt, self.window.size, fb, self._draw_ui)
        if capture_ui and fb[0] > 0 and fb[1] > 0:
            from compositor.gl.readback import read_framebuffer
            self.captured_ui = read_framebuffer(self.glctx.ctx.screen, 4, fb, self.glctx.raw)
        self.window.swap()
        self.frames += 1
        return frame

    def _draw_ui(self) -> None:
        from compositor.viewer.panel import PanelModel
        s = self.state
        values = {r.uniform: s.params.get(r.uniform, r.default) for r in self.rows}
        model = PanelModel(s, self.camera, self.rows, self.overlay(), self.errors, self.notice,
                           values)
        self.panel.draw(model)

    def overlay(self) -> list[str]:
        s = self.state
        return overlay_lines(self.history, chain=s.chain_label,
                             compositors=list(self.graph.chain) if self.graph else [],
                             scene=s.scene, size=tuple(s.size), vsync=s.vsync,
                             camera=camera_argument(self.camera.camera()),
                             speed=self.camera.speed)

    # ------------------------------------------------------------------
    # screenshots
    # ------------------------------------------------------------------
    def metadata(self) -> dict[str, str]:
        s = self.state
        params = {r.uniform: s.params.get(r.uniform, r.default) for r in self.rows}
        params.update({k: v for k, v in s.params.items() if ":" in k})
        size = tuple(self.graph_size or s.size)
        return view_metadata(chain=s.chain_label,
                             compositors=list(self.graph.chain) if self.graph else [],
                             parameters=params, camera=camera_argument(self.camera.camera()),
                             scene=s.scene, size=size, renderer=self.glctx.renderer,
                             timing=self.graph.timing if self.graph else "")

    def screenshot(self, path: Path | str | None = None) -> Path | None:
        """Save the last captured frame; a descriptive name in the screenshot
        folder unless ``path``."""
        if self.captured is None:
            self._say("no frame to save yet")
            return None
        size = (self.captured.shape[1], self.captured.shape[0])
        if path is None:
            name = screenshot_name(self.state.scene.replace(MESH_PREFIX, ""),
                                   self.state.chain_label, size)
            path = unique_path(Path(self.options.screenshot_dir), name)
        out = save_png(self.captured, path, self.metadata())
        self.screenshots.append(out)
        self.notice = f"saved {out}"
        print(f"view: saved {out}", file=self.console)
        return out

    # ------------------------------------------------------------------
    # the loop
    # ------------------------------------------------------------------
    def run(self, frames: int | None = None, screenshot: Path | str | None = None) -> int:
        """Run until the window closes (or ``frames`` frames); with
        ``screenshot``, save the last frame there."""
        if frames is not None and frames < 1:
            raise UsageError("--frames must be at least 1")
        n = 0
        while not self.state.quit_requested:
            last = frames is not None and n == frames - 1
            self.step(capture=bool(last and screenshot is not None))
            n += 1
            if frames is not None and self.graph is None and self.graph_error is not None:
                raise self.graph_error
            if frames is not None and self.set_errors:
                raise UsageError("; ".join(self.set_errors))
            if last:
                break
            if self.window.framebuffer_size[0] == 0:
                self.window.wait(0.1)            # minimised: do not spin
        if screenshot is not None:
            if self.captured is None:
                raise UsageError("no frame was rendered, so there is nothing to save")
            self.screenshot(screenshot)
        return 0

    def close(self) -> ShutdownReport | None:
        """Release every GL object, the UI and the window; report what was left."""
        if self._closed:
            return None
        self._closed = True
        report = None
        try:
            if self.window is not None and self.window.handle is not None:
                glctx = self.window.glctx
                if self.graph is not None:
                    self.graph.release()
                    self.graph = None
                if self.resources is not None:
                    self.resources.release()
                if self.gui is not None:
                    self.gui.shutdown()
                glctx.go_home()
                report = ShutdownReport(glctx.tracker.counts(), _driver_objects(glctx),
                                        glctx.ctx.error, self.failed_compiles)
        finally:
            if self.window is not None:
                self.window.close()
        self.shutdown_report = report
        return report

    def __enter__(self) -> "ViewerApp":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _driver_objects(glctx, upto: int = 4096) -> dict[str, int]:
    """GL names the driver still knows, per kind (names 1..upto)."""
    raw = glctx.raw
    if not raw.available:
        return {}
    kinds = ("texture", "buffer", "framebuffer", "vertex_array", "program", "sampler")
    return {k: raw.count_names(k, upto) for k in kinds}
