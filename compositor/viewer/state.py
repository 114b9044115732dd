"""What the browser shows, as plain data: the state machine behind the window.

Input handlers (keys, mouse, the parameter panel) only change a
:class:`ViewerState`; the application compares what the state asks for with
what is running (the chain, the scene, the size, vsync) and does the GL work.
So every transition is testable without a window, and the window loop stays
a loop: poll events, apply the state, render, draw the UI.

The view is any chain of the resource groups (``--chain`` or the chain
picker: :func:`compositor.viewer.chains.browsable_chains`), or, when the
scripts hold it, the chain a preset's picks make (the SSAO sample:
technique x filter [x modulate], or a G-buffer debug view). The state
holds the picks opaquely (:attr:`ViewerState.picks`, the preset's own
type); a preset's key or picker (:meth:`ViewerState.pick`) switches a chosen
chain back to the preset's. Without the preset's chain and without
``--chain`` the browser starts on the first chain the scripts have.
Parameters are kept by uniform name and shared by every chain that has the
uniform, as the OGRE sample's sliders are.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

from compositor.errors import UsageError
from compositor.gl.timing import MODES as TIMING_MODES
from compositor.viewer.preset import Picks


def cycle(items: Sequence[Any], current: Any, step: int) -> Any:
    """The item ``step`` places after ``current`` in ``items``, wrapping; from
    an item not in the list, the first (or, backwards, the last)."""
    if not items:
        return current
    try:
        i = list(items).index(current)
    except ValueError:
        return items[0] if step >= 0 else items[-1]
    return items[(i + step) % len(items)]


@dataclass
class ViewerState:
    #: The preset's own picks (the SSAO sample's technique, filter, ...:
    #: :class:`compositor.viewer.ssao_preset.SsaoPicks`); None: no preset.
    picks: Picks | None
    scenes: list[str]
    scene: str
    #: ``--chain`` text or the picked chain; None: the preset's chain.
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
    def initial(cls, picks: Picks | None, scenes: list[str], scene: str, *,
                custom_chain: str | None = None, chains: Sequence[str] = (),
                **kw: Any) -> "ViewerState":
        """The starting state: the preset's chain where the scripts hold it,
        else ``custom_chain``, else the first of ``chains``."""
        usable = picks is not None and picks.usable
        if custom_chain is None and not usable and chains \
                and not (picks is not None and picks.requested):
            custom_chain = chains[0]
        if custom_chain is None and not usable:
            what = picks.needs if picks is not None else "preset"
            raise UsageError(f"the resource group has no {what} and no chain or compositor; "
                             f"give a chain with --chain")
        if scene not in scenes:
            raise UsageError(f"unknown scene '{scene}'; known: {', '.join(scenes)}")
        return cls(picks=picks, scenes=list(scenes), scene=scene, custom_chain=custom_chain,
                   chains=list(chains), **kw)

    # -- what is shown -----------------------------------------------------------
    @property
    def is_preset(self) -> bool:
        """The preset's chain is shown (not a picked or ``--chain`` one)."""
        return self.custom_chain is None

    def chain_key(self) -> tuple:
        """Equal keys: the same chain (the app rebuilds when it changes)."""
        if self.custom_chain is not None or self.picks is None:
            return ("custom", self.custom_chain)
        return self.picks.key()

    @property
    def chain_label(self) -> str:
        if self.custom_chain is not None or self.picks is None:
            return self.custom_chain or ""
        return self.picks.label

    # -- transitions -------------------------------------------------------------
    def to_preset(self) -> bool:
        """Leave a custom chain for the preset's; False if the scripts hold no
        preset chain."""
        if self.custom_chain is not None:
            if self.picks is None or not self.picks.usable:
                return False
            self.custom_chain = None
        return True

    def pick(self, action: str, *args: Any) -> None:
        """A preset's key or picker (``pick("cycle_technique", 1)``): back to
        the preset's chain, then the picks' method of that name. A preset
        without that pick, or scripts without the preset's chain, ignore it."""
        method = getattr(self.picks, action, None)
        if method is not None and self.to_preset():
            method(*args)

    def set_chain(self, name: str) -> None:
        """The chain picker: show ``name`` (a chain or compositor of the groups)."""
        if name in self.chains:
            self.custom_chain = name

    def cycle_chain(self, step: int = 1) -> None:
        """The next chain of the picker's list (from the sample: the first)."""
        if self.chains:
            self.custom_chain = cycle(self.chains, self.custom_chain, step)

    def cycle_scene(self, step: int = 1) -> None:
        self.scene = cycle(self.scenes, self.scene, step)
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

    def update_chains(self, chains: Sequence[str]) -> None:
        """New scripts were loaded (the preset refreshes its picks itself)."""
        # A chain that is gone stays asked for: its build error says so.
        self.chains = list(chains)
