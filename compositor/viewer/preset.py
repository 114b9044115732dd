"""Presets: uses of the generic browser that compose chains from pickers of their own.

The browser shows any chain or compositor of the resource groups
(:func:`compositor.viewer.chains.browsable_chains`). A preset adds pickers
that build a chain out of parts the scripts hold (the SSAO sample:
technique x filter [x modulate], :class:`compositor.viewer.ssao_preset.SsaoPreset`).
The application and the panel talk to a preset only through this interface,
so neither knows the SSAO sample; the preset's picks (its own type,
:class:`Picks`) are held by the :class:`~compositor.viewer.state.ViewerState`,
which knows nothing of what is in them (the keys reach them through
:meth:`~compositor.viewer.state.ViewerState.pick`).
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from compositor.defs.slider import ParamSpec
    from compositor.frontend.catalog import Catalog
    from compositor.frontend.chain import ChainSpec
    from compositor.viewer.state import ViewerState


class Picks(Protocol):
    """A preset's own picks, held by :attr:`ViewerState.picks`. Its keys and
    pickers call its methods by name through :meth:`ViewerState.pick`."""

    #: A pick was asked for at start (``--technique``): with no preset
    #: chain in the scripts that is an error, not another chain.
    requested: bool
    #: What the scripts lack when the picks are not usable, for the error.
    needs: str

    @property
    def usable(self) -> bool:
        """The scripts hold what the preset composes."""

    @property
    def label(self) -> str:
        """The chain's name as the browser shows it."""

    def key(self) -> tuple:
        """Equal keys: the same chain (the browser rebuilds when it changes)."""


class Preset(Protocol):
    #: What the chain picker lists for it ("(SSAO sample)").
    label: str

    def picks(self, catalog: "Catalog", **wanted: Any) -> Picks:
        """The starting picks in these scripts; ``wanted`` are the command
        line's (``technique=``, ...), checked against the scripts."""

    def refresh(self, picks: Any, catalog: "Catalog") -> None:
        """New scripts were loaded: keep the picks that still exist."""

    def chain(self, catalog: "Catalog", picks: Any) -> "ChainSpec":
        """The chain the picks make."""

    def draw(self, panel: Any, state: "ViewerState") -> None:
        """Its pickers in the panel (``panel.combo``, ``panel.checkbox``)."""

    def annotate(self, uniform: str, spec: "ParamSpec") -> "ParamSpec":
        """The slider of a row, with what the preset knows of it (the OGRE
        sample's name for it, shown in the tooltip); ranges stay the scripts'."""


def default_preset() -> Preset:
    """The browser's preset: the SSAO sample (imported only when a browser opens)."""
    from compositor.viewer.ssao_preset import SsaoPreset

    return SsaoPreset()
