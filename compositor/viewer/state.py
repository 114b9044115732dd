"""What the browser shows, as plain data: the state machine behind the window.

Input handlers (keys, mouse, the parameter panel) only change a
:class:`ViewerState`; the application compares what the state asks for with
what is running (the chain, the scene, the size, vsync) and does the GL work.
So every transition is testable without a window, and the window loop stays
a loop: poll events, apply the state, render, draw the UI.

The view is any chain of the resource groups (``--chain`` or the chain
picker: :func:`compositor.viewer.chains.browsable_chains`), or, when the
scripts hold it, the SSAO sample (technique x filter [x modulate], or a
G-buffer debug view): its pickers are one preset on top of the generic
browser, and cycling a technique, filter or debug view switches a chosen
chain back to the sample. Without the sample and without ``--chain`` the
browser starts on the first chain the scripts have. Parameters are kept by
uniform name and shared by every chain that has the uniform, as the OGRE
sample's sliders are.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

from compositor.errors import UsageError
from compositor.gl.timing import MODES as TIMING_MODES
from compositor.ssao.choices import (DEFAULT_FILTER, DEFAULT_TECHNIQUE, SampleChoices,
                                     chain_name)


def _cycle(items: Sequence[Any], current: Any, step: int) -> Any:
    if not items:
        return current
    try:
        i = list(items).index(current)
    except ValueError:
        return items[0] if step >= 0 else items[-1]
    return items[(i + step) % len(items)]


def _pick(items: Sequence[str], wanted: str | None, default: str, what: str) -> str:
    if wanted is not None:
        if wanted not in items:
            known = ", ".join(items) or "(none)"
            raise UsageError(f"unknown {what} '{wanted}'; the scripts have: {known}")
        return wanted
    if default in items:
        return default
    return items[0] if items else default


@dataclass
class ViewerState:
    choices: SampleChoices
    scenes: list[str]
    scene: str
    technique: str = DEFAULT_TECHNIQUE
    filter: str = DEFAULT_FILTER
    modulate: bool = False
    debug_view: str | None = None
    #: ``--chain`` text or the picked chain; None: the sample's chain.
    custom_chain: str | None = None
    #: What the chain picker lists (every chain and compositor of the groups).
    chains: list[str] = field(default_factory=list)
    #: uniform name -> value the user set (uniform units).
    params: dict[str, Any] = field(default_factory=dict)
    #: Framebuffer size the window has (the graph follows it).
    size: tuple[int, int] = (800, 600)
    vsync: bool = True
    show_ui: bool = True
    show_help: bool = False
    timing: str = "auto"
    # -- one-shot requests, taken by the application ------------------------
    screenshot_requests: int = 0
    reload_requested: bool = False
    camera_reset_requested: bool = False
    params_reset_requested: bool = False
    quit_requested: bool = False
    #: Bumped by every change of a parameter (the app applies them all).
    params_version: int = 0

    @classmethod
    def initial(cls, choices: SampleChoices, scenes: list[str], scene: str, *,
                technique: str | None = None, filter: str | None = None,
                modulate: bool = False, debug_view: str | None = None,
                custom_chain: str | None = None, chains: Sequence[str] = (),
                **kw: Any) -> "ViewerState":
        """The starting state; names are checked against what the scripts have."""
        if custom_chain is None and not choices.usable and chains \
                and technique is None and filter is None and debug_view is None:
            custom_chain = chains[0]
        if custom_chain is None and choices.usable:
            t = _pick(choices.techniques, technique, DEFAULT_TECHNIQUE, "technique")
            f = _pick(choices.filters, filter, DEFAULT_FILTER, "filter")
        else:
            t = technique or (choices.techniques[0] if choices.techniques else DEFAULT_TECHNIQUE)
            f = filter or (choices.filters[0] if choices.filters else DEFAULT_FILTER)
        if debug_view is not None and debug_view not in choices.debug_views:
            raise UsageError(f"unknown debug view '{debug_view}'; the scripts have: "
                             f"{', '.join(choices.debug_views) or '(none)'}")
        if custom_chain is None and not choices.usable:
            raise UsageError("the resource group has no SSAO sample (SSAO/GBuffer, an SSAO "
                             "technique and an SSAO/Post filter) and no chain or compositor; "
                             "give a chain with --chain")
        if scene not in scenes:
            raise UsageError(f"unknown scene '{scene}'; known: {', '.join(scenes)}")
        return cls(choices=choices, scenes=list(scenes), scene=scene, technique=t, filter=f,
                   modulate=modulate, debug_view=debug_view, custom_chain=custom_chain,
                   chains=list(chains), **kw)

    # -- what is shown -----------------------------------------------------------
    @property
    def is_sample(self) -> bool:
        return self.custom_chain is None

    def chain_key(self) -> tuple:
        """Equal keys: the same chain (the app rebuilds when it changes)."""
        if self.custom_chain is not None:
            return ("custom", self.custom_chain)
        if self.debug_view:
            return ("debug", self.debug_view)
        return ("sample", self.technique, self.filter, self.modulate)

    @property
    def chain_label(self) -> str:
        if self.custom_chain is not None:
            return self.custom_chain
        return chain_name(self.technique, self.filter, self.modulate, self.debug_view)

    # -- transitions -------------------------------------------------------------
    def _to_sample(self) -> bool:
        """Leave a custom chain for the sample; False if there is no sample."""
        if self.custom_chain is not None:
            if not self.choices.usable:
                return False
            self.custom_chain = None
        return True

    def cycle_technique(self, step: int = 1) -> None:
        if not self._to_sample():
            return
        self.debug_view = None
        self.technique = _cycle(self.choices.techniques, self.technique, step)

    def cycle_filter(self, step: int = 1) -> None:
        if not self._to_sample():
            return
        self.debug_view = None
        self.filter = _cycle(self.choices.filters, self.filter, step)

    def set_technique(self, name: str) -> None:
        if name in self.choices.techniques and self._to_sample():
            self.debug_view, self.technique = None, name

    def set_filter(self, name: str) -> None:
        if name in self.choices.filters and self._to_sample():
            self.debug_view, self.filter = None, name

    def toggle_modulate(self) -> None:
        if not self._to_sample() or not self.choices.has_modulate:
            return
        self.debug_view = None
        self.modulate = not self.modulate

    def cycle_debug_view(self, step: int = 1) -> None:
        """Off -> each G-buffer view -> off."""
        if not self._to_sample():
            return
        order: list[str | None] = [None, *self.choices.debug_views]
        self.debug_view = _cycle(order, self.debug_view, step)

    def set_debug_view(self, name: str | None) -> None:
        if (name is None or name in self.choices.debug_views) and self._to_sample():
            self.debug_view = name

    def set_chain(self, name: str) -> None:
        """The chain picker: show ``name`` (a chain or compositor of the groups)."""
        if name in self.chains:
            self.custom_chain = name

    def cycle_chain(self, step: int = 1) -> None:
        """The next chain of the picker's list (from the sample: the first)."""
        if self.chains:
            self.custom_chain = _cycle(self.chains, self.custom_chain, step)

    def cycle_scene(self, step: int = 1) -> None:
        self.scene = _cycle(self.scenes, self.scene, step)
        self.camera_reset_requested = True

    def set_scene(self, name: str) -> None:
        if name in self.scenes and name != self.scene:
            self.scene = name
            self.camera_reset_requested = True

    def set_param(self, uniform: str, value: Any) -> None:
        """A slider moved: ``value`` in the uniform's own units."""
        if isinstance(value, list):
            value = tuple(value)
        if self.params.get(uniform) != value:
            self.params[uniform] = value
            self.params_version += 1

    def reset_params(self, defaults: dict[str, Any]) -> None:
        """Every parameter back to ``defaults`` (the scripts' values)."""
        for k, v in defaults.items():
            self.set_param(k, v)

    def set_timing(self, mode: str) -> None:
        if mode not in TIMING_MODES:
            raise UsageError(f"timing mode must be one of {', '.join(TIMING_MODES)}")
        self.timing = mode

    def resize(self, width: int, height: int) -> None:
        self.size = (int(width), int(height))

    def toggle_vsync(self) -> None:
        self.vsync = not self.vsync

    def toggle_ui(self) -> None:
        self.show_ui = not self.show_ui

    def toggle_help(self) -> None:
        self.show_help = not self.show_help

    def request_screenshot(self) -> None:
        self.screenshot_requests += 1

    def request_reload(self) -> None:
        self.reload_requested = True

    def request_camera_reset(self) -> None:
        self.camera_reset_requested = True

    def request_params_reset(self) -> None:
        self.params_reset_requested = True

    def request_quit(self) -> None:
        self.quit_requested = True

    def update_choices(self, choices: SampleChoices, chains: Sequence[str] | None = None) -> None:
        """New scripts were loaded: keep the current names where they still exist."""
        self.choices = choices
        if chains is not None:
            # A chain that is gone stays asked for: its build error says so.
            self.chains = list(chains)
        if choices.techniques and self.technique not in choices.techniques:
            self.technique = choices.techniques[0]
        if choices.filters and self.filter not in choices.filters:
            self.filter = choices.filters[0]
        if self.debug_view is not None and self.debug_view not in choices.debug_views:
            self.debug_view = None
        if not choices.has_modulate:
            self.modulate = False
