"""The browser's windows in Dear ImGui: overlay, parameter panel, help, errors.

Widgets only read the model and call the same :class:`ViewerState` methods
the keys call; a slider calls :meth:`Panel.on_slider` with the slider's value
(in the units it shows), which converts it to the uniform's value. The
screen rectangle of every widget drawn is kept in :attr:`Panel.rects` (by
uniform name, or ``technique``, ``filter``, ...), so tests can click them.

Errors are drawn even when the panel is hidden: a broken edit must be seen.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

from compositor.gl.timing import MODES as TIMING_MODES
from compositor.viewer.camera import FlyCamera
from compositor.viewer.input import help_lines
from compositor.viewer.params import ParamInfo
from compositor.viewer.preset import Preset
from compositor.viewer.state import ViewerState

PANEL_WIDTH = 380.0
_RED = (1.0, 0.45, 0.4, 1.0)
_GREEN = (0.55, 0.9, 0.55, 1.0)


@dataclass
class PanelModel:
    state: ViewerState
    camera: FlyCamera
    rows: list[ParamInfo]
    overlay: list[str]
    errors: list[str] = field(default_factory=list)
    notice: str = ""
    #: uniform -> value the graph runs with now.
    values: dict[str, Any] = field(default_factory=dict)


def tooltip(row: ParamInfo, value: Any) -> str:
    spec = row.spec
    lines = [spec.label] + ([f"OGRE sample: {spec.reference}"] if spec.reference else [])
    if spec.description:
        lines.append(spec.description)
    lines.append(f"{row.uniform} = {value!r} (script: {row.default!r})")
    if spec.declared:
        lines.append(f"declared range {spec.lo:g} to {spec.hi:g}, default {spec.default:g}"
                     + (f" (x {spec.scale:g} in the shader)" if spec.scale != 1 else ""))
    else:
        lines.append(f"range guessed from the script's value: {spec.lo:g} to {spec.hi:g}")
    return "\n".join(lines)


class Panel:
    def __init__(self, imgui, on_reset_params: Callable[[], None],
                 preset: "Preset | None" = None) -> None:
        self.imgui = imgui
        self.on_reset_params = on_reset_params
        #: Draws its pickers under the chain picker (the SSAO sample's).
        self.preset = preset
        #: name -> (x0, y0, x1, y1) of the widget's frame, window pixels.
        self.rects: dict[str, tuple[float, float, float, float]] = {}
        self._model: PanelModel | None = None

    # -- actions (also called by tests) ------------------------------------
    def on_slider(self, row: ParamInfo, shown: Any) -> None:
        """A slider (or checkbox) of ``row`` now shows ``shown``."""
        state = self._model.state if self._model else None
        if state is None:
            return
        if isinstance(shown, (tuple, list)):
            value: Any = tuple(float(v) for v in shown)
        elif row.spec.kind == "bool":
            value = row.spec.to_uniform(bool(shown))
        elif row.is_int:
            value = int(round(float(shown)))
        elif row.spec.kind == "int":
            value = row.spec.to_uniform(shown)
        else:
            value = row.spec.to_uniform(float(shown))
        state.set_param(row.uniform, value)

    # -- drawing ---------------------------------------------------------------
    def draw(self, model: PanelModel) -> None:
        self._model = model
        self.rects = {}
        if model.state.show_ui:
            self._overlay(model)
            self._panel(model)
        if model.errors:
            self._errors(model)
        if model.state.show_help:
            self._help()

    def _keep(self, name: str) -> None:
        """The widget's frame (the part that takes clicks; the label is beside it)."""
        imgui = self.imgui
        a = imgui.get_item_rect_min()
        b = imgui.get_item_rect_max()
        right = min(b.x, a.x + imgui.calc_item_width())
        self.rects[name] = (a.x, a.y, right, b.y)

    def _overlay(self, model: PanelModel) -> None:
        imgui = self.imgui
        flags = (imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.always_auto_resize
                 | imgui.WindowFlags_.no_saved_settings | imgui.WindowFlags_.no_focus_on_appearing
                 | imgui.WindowFlags_.no_nav | imgui.WindowFlags_.no_inputs)
        imgui.set_next_window_pos(imgui.ImVec2(6, 6), imgui.Cond_.always)
        imgui.set_next_window_bg_alpha(0.45)
        imgui.begin("overlay", None, flags)
        for line in model.overlay:
            imgui.text_unformatted(line)
        if model.notice:
            imgui.text_colored(imgui.ImVec4(*_GREEN), model.notice)
        imgui.end()

    def combo(self, label: str, key: str, items: list[str], current: str | None,
              apply: Callable[[str], None]) -> None:
        """A combo box kept under ``key``; ``apply`` gets the picked item."""
        imgui = self.imgui
        if not items:
            return
        index = items.index(current) if current in items else 0
        changed, index = imgui.combo(label, index, items)
        self._keep(key)
        if changed:
            apply(items[index])

    def checkbox(self, label: str, key: str, on: bool, toggle: Callable[[], None]) -> None:
        changed, _ = self.imgui.checkbox(label, on)
        self._keep(key)
        if changed:
            toggle()

    def _chain_picker(self, s: ViewerState) -> None:
        """Every chain and compositor of the groups, after the preset's entry
        (picking it goes back to the preset's chain)."""
        sample = self.preset is not None and s.picks is not None and s.picks.usable
        items = ([self.preset.label] if sample else []) + list(s.chains)
        if s.custom_chain is not None and s.custom_chain not in s.chains:
            items.insert(len(items) - len(s.chains), s.custom_chain)      # a --chain list
        current = self.preset.label if sample and s.is_preset else s.custom_chain

        def pick(item: str) -> None:
            if sample and item == self.preset.label:
                s.to_preset()                         # back to the preset, as it was
            else:
                s.set_chain(item)
        self.combo("chain", "chain", items, current, pick)

    def _panel(self, model: PanelModel) -> None:
        imgui = self.imgui
        s = model.state
        vp = imgui.get_main_viewport()
        # Anchored to the top right corner, as wide as fits beside the picture.
        width = min(PANEL_WIDTH, max(0.5 * vp.size.x, min(240.0, vp.size.x - 12.0)))
        imgui.set_next_window_pos(imgui.ImVec2(vp.size.x - 6, 6), imgui.Cond_.always,
                                  imgui.ImVec2(1, 0))
        imgui.set_next_window_size(imgui.ImVec2(width, max(vp.size.y - 12, 40.0)),
                                   imgui.Cond_.always)
        imgui.begin("compositor browser", None, imgui.WindowFlags_.no_saved_settings)
        # Widgets take the left part, labels the rest: the OGRE names are long.
        imgui.push_item_width(imgui.get_window_width() * 0.5)
        # Tab is the browser's (hide the UI): it must not focus a slider,
        # which would turn it into a text field that then takes every key.
        imgui.push_item_flag(imgui.ItemFlags_.no_tab_stop, True)
        self.combo("scene", "scene", s.scenes, s.scene, s.set_scene)
        self._chain_picker(s)
        if self.preset is not None:
            self.preset.draw(self, s)
        self._params(model)
        imgui.separator_text("view")
        if imgui.button("reset parameters"):
            self.on_reset_params()
        self._keep("reset_params")
        imgui.same_line()
        if imgui.button("reset camera"):
            s.request_camera_reset()
        self._keep("reset_camera")
        if imgui.button("screenshot"):
            s.request_screenshot()
        self._keep("screenshot")
        imgui.same_line()
        if imgui.button("reload"):
            s.request_reload()
        self._keep("reload")
        changed, _ = imgui.checkbox("vsync", s.vsync)
        self._keep("vsync")
        if changed:
            s.toggle_vsync()
        modes = list(TIMING_MODES)
        self.combo("timing", "timing", modes, s.timing, s.set_timing)
        cam = model.camera
        changed, speed = imgui.slider_float("speed (units/s)", cam.speed, 0.01, 1000.0, "%.3g",
                                            imgui.SliderFlags_.logarithmic)
        self._keep("speed")
        if changed and math.isfinite(speed) and speed > 0:
            cam.speed = speed
        imgui.text_disabled("F1: keys")
        imgui.pop_item_flag()
        imgui.pop_item_width()
        imgui.end()

    def _params(self, model: PanelModel) -> None:
        imgui = self.imgui
        group = None
        for row in model.rows:
            label = row.group
            if label != group:
                imgui.separator_text(label)
                group = label
            value = model.values.get(row.uniform, row.default)
            imgui.push_id(row.uniform)
            spec = row.spec
            if spec.kind == "bool":
                changed, on = imgui.checkbox(spec.label, spec.from_uniform(value) != 0.0)
                self._keep(row.uniform)
                if changed:
                    self.on_slider(row, on)
            elif row.components > 1:
                vals = list(value) if isinstance(value, tuple) else [value] * row.components
                for i in range(row.components):
                    changed, v = imgui.slider_float(f"{spec.label}[{i}]", float(vals[i]),
                                                    spec.lo, spec.hi, "%.4g")
                    self._keep(f"{row.uniform}[{i}]")
                    if changed:
                        vals[i] = v
                        self.on_slider(row, vals)
            elif row.is_int or spec.kind == "int":
                changed, v = imgui.slider_int(spec.label, int(round(spec.from_uniform(value))),
                                              int(spec.lo), int(math.ceil(spec.hi)))
                self._keep(row.uniform)
                if changed:
                    self.on_slider(row, v)
            else:
                shown = spec.from_uniform(value)
                flags = imgui.SliderFlags_.logarithmic if spec.log else 0
                changed, v = imgui.slider_float(spec.label, shown, spec.lo, spec.hi, "%.4g",
                                                flags)
                self._keep(row.uniform)
                if changed:
                    self.on_slider(row, v)
            if imgui.is_item_hovered():
                imgui.set_tooltip(tooltip(row, value))
            imgui.pop_id()

    def _errors(self, model: PanelModel) -> None:
        imgui = self.imgui
        vp = imgui.get_main_viewport()
        imgui.set_next_window_pos(imgui.ImVec2(6, vp.size.y - 6), imgui.Cond_.always,
                                  imgui.ImVec2(0, 1))
        imgui.set_next_window_bg_alpha(0.8)
        imgui.set_next_window_size_constraints(imgui.ImVec2(0, 0),
                                               imgui.ImVec2(vp.size.x - 12, vp.size.y * 0.6))
        flags = (imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.always_auto_resize
                 | imgui.WindowFlags_.no_saved_settings | imgui.WindowFlags_.no_focus_on_appearing
                 | imgui.WindowFlags_.no_nav)
        imgui.begin("errors", None, flags)
        imgui.push_text_wrap_pos(vp.size.x - 24)
        for e in model.errors:
            imgui.text_colored(imgui.ImVec4(*_RED), e)
        imgui.pop_text_wrap_pos()
        imgui.end()

    def _help(self) -> None:
        imgui = self.imgui
        vp = imgui.get_main_viewport()
        imgui.set_next_window_pos(imgui.ImVec2(vp.size.x / 2, vp.size.y / 2), imgui.Cond_.always,
                                  imgui.ImVec2(0.5, 0.5))
        flags = (imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_saved_settings
                 | imgui.WindowFlags_.no_collapse)
        imgui.begin("keys", None, flags)
        for line in help_lines():
            imgui.text_unformatted(line)
        imgui.end()
