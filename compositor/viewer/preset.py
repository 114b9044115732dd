"""Presets: uses of the generic browser that compose chains from pickers of their own.

The browser shows any chain or compositor of the resource groups
(:func:`compositor.viewer.chains.browsable_chains`). A preset adds pickers
that build a chain out of parts the scripts hold (the SSAO sample:
technique x filter [x modulate], :class:`compositor.viewer.ssao_preset.SsaoPreset`).
The application and the panel talk to a preset only through this interface,
so neither knows the SSAO sample; the preset's choices and picks live in the
:class:`~compositor.viewer.state.ViewerState` (the keys cycle them).
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from compositor.defs.slider import ParamSpec
    from compositor.frontend.catalog import Catalog
    from compositor.frontend.chain import ChainSpec
    from compositor.viewer.state import ViewerState


class Preset(Protocol):
    #: What the chain picker lists for it ("(SSAO sample)").
    label: str

    def choices(self, catalog: "Catalog") -> Any:
        """What the preset can pick from in these scripts (kept in the state)."""

    def chain(self, catalog: "Catalog", state: "ViewerState") -> "ChainSpec":
        """The chain the state's picks make."""

    def draw(self, panel: Any, state: "ViewerState") -> None:
        """Its pickers in the panel (``panel.combo``, ``panel.checkbox``)."""

    def annotate(self, uniform: str, spec: "ParamSpec") -> "ParamSpec":
        """The slider of a row, with what the preset knows of it (the OGRE
        sample's name for it, shown in the tooltip); ranges stay the scripts'."""


def default_preset() -> Preset:
    """The browser's preset: the SSAO sample (imported only when a browser opens)."""
    from compositor.viewer.ssao_preset import SsaoPreset

    return SsaoPreset()
