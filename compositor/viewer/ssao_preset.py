"""The SSAO sample as a preset of the browser (:mod:`compositor.viewer.preset`):
technique, filter, modulate and G-buffer view pickers that compose the
sample's chain (:func:`compositor.ssao.choices.sample_chain`).

The picks live here (:class:`SsaoPicks`), not in the generic
:class:`~compositor.viewer.state.ViewerState`, which holds them opaquely: the
browser knows chains, parameters, the camera and view options, and a preset
of its own (a user's sample) needs no field of the SSAO one.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, Sequence

from compositor.defs.slider import ParamSpec
from compositor.errors import UsageError
from compositor.frontend.chain import ChainSpec
from compositor.ssao.choices import (DEFAULT_FILTER, DEFAULT_TECHNIQUE, SAMPLE_PARAMS,
                                     SampleChoices, chain_name, sample_chain)
from compositor.viewer.state import cycle

if TYPE_CHECKING:
    from compositor.frontend.catalog import Catalog
    from compositor.viewer.state import ViewerState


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
class SsaoPicks:
    """What the SSAO sample's keys and pickers choose: technique x filter
    [x modulate], or a G-buffer debug view, among what the scripts have."""

    choices: SampleChoices
    technique: str = DEFAULT_TECHNIQUE
    filter: str = DEFAULT_FILTER
    modulate: bool = False
    debug_view: str | None = None
    #: A pick was asked for at start (``--technique`` ...): without the
    #: sample in the scripts that is an error, not a silent other chain.
    requested: bool = False
    #: What the scripts lack when the picks are not usable (the state's error).
    needs = "SSAO sample (SSAO/GBuffer, an SSAO technique and an SSAO/Post filter)"

    @classmethod
    def initial(cls, choices: SampleChoices, *, technique: str | None = None,
                filter: str | None = None, modulate: bool = False,
                debug_view: str | None = None) -> "SsaoPicks":
        """The starting picks; the names must be the scripts' (where the
        scripts hold the sample at all)."""
        if choices.usable:
            t = _pick(choices.techniques, technique, DEFAULT_TECHNIQUE, "technique")
            f = _pick(choices.filters, filter, DEFAULT_FILTER, "filter")
        else:
            t = technique or (choices.techniques[0] if choices.techniques else DEFAULT_TECHNIQUE)
            f = filter or (choices.filters[0] if choices.filters else DEFAULT_FILTER)
        if debug_view is not None and debug_view not in choices.debug_views:
            raise UsageError(f"unknown debug view '{debug_view}'; the scripts have: "
                             f"{', '.join(choices.debug_views) or '(none)'}")
        requested = technique is not None or filter is not None or debug_view is not None
        return cls(choices, t, f, modulate, debug_view, requested)

    @property
    def usable(self) -> bool:
        return self.choices.usable

    def key(self) -> tuple:
        """Equal keys: the same chain."""
        if self.debug_view:
            return ("debug", self.debug_view)
        return ("sample", self.technique, self.filter, self.modulate)

    @property
    def label(self) -> str:
        return chain_name(self.technique, self.filter, self.modulate, self.debug_view)

    # -- what the keys and pickers do (ViewerState.pick calls them by name) ----
    def cycle_technique(self, step: int = 1) -> None:
        self.debug_view = None
        self.technique = cycle(self.choices.techniques, self.technique, step)

    def cycle_filter(self, step: int = 1) -> None:
        self.debug_view = None
        self.filter = cycle(self.choices.filters, self.filter, step)

    def set_technique(self, name: str) -> None:
        if name in self.choices.techniques:
            self.debug_view, self.technique = None, name

    def set_filter(self, name: str) -> None:
        if name in self.choices.filters:
            self.debug_view, self.filter = None, name

    def toggle_modulate(self) -> None:
        if self.choices.has_modulate:
            self.debug_view = None
            self.modulate = not self.modulate

    def cycle_debug_view(self, step: int = 1) -> None:
        """Off -> each G-buffer view -> off."""
        order: list[str | None] = [None, *self.choices.debug_views]
        self.debug_view = cycle(order, self.debug_view, step)

    def set_debug_view(self, name: str | None) -> None:
        if name is None or name in self.choices.debug_views:
            self.debug_view = name

    def update(self, choices: SampleChoices) -> None:
        """New scripts were loaded: keep the current names where they still exist."""
        self.choices = choices
        if choices.techniques and self.technique not in choices.techniques:
            self.technique = choices.techniques[0]
        if choices.filters and self.filter not in choices.filters:
            self.filter = choices.filters[0]
        if self.debug_view is not None and self.debug_view not in choices.debug_views:
            self.debug_view = None
        if not choices.has_modulate:
            self.modulate = False


class SsaoPreset:
    label = "(SSAO sample)"

    def picks(self, catalog: "Catalog", *, technique: str | None = None,
              filter: str | None = None, modulate: bool = False,
              debug_view: str | None = None) -> SsaoPicks:
        return SsaoPicks.initial(SampleChoices.from_catalog(catalog), technique=technique,
                                 filter=filter, modulate=modulate, debug_view=debug_view)

    def refresh(self, picks: SsaoPicks, catalog: "Catalog") -> None:
        picks.update(SampleChoices.from_catalog(catalog))

    def chain(self, catalog: "Catalog", picks: SsaoPicks) -> ChainSpec:
        return sample_chain(catalog, picks.technique, picks.filter, picks.modulate,
                            picks.debug_view)

    def draw(self, panel: Any, state: "ViewerState") -> None:
        p = state.picks
        if not isinstance(p, SsaoPicks) or not p.usable:
            return
        c = p.choices
        mine = state.is_preset
        panel.combo("technique", "technique", c.techniques, p.technique if mine else None,
                    lambda v: state.pick("set_technique", v))
        panel.combo("filter", "filter", c.filters, p.filter if mine else None,
                    lambda v: state.pick("set_filter", v))
        if c.has_modulate:
            panel.checkbox("modulate the lit scene", "modulate", p.modulate,
                           lambda: state.pick("toggle_modulate"))
        if c.debug_views:
            views = ["(none)", *c.debug_views]
            current = p.debug_view if mine and p.debug_view else "(none)"
            panel.combo("G-buffer view", "debug_view", views, current,
                        lambda v: state.pick("set_debug_view", None if v == "(none)" else v))

    def annotate(self, uniform: str, spec: ParamSpec) -> ParamSpec:
        meta = SAMPLE_PARAMS.get(uniform)
        if meta is None:
            return spec
        return replace(spec, reference=meta.reference, used_by=meta.used_by, ogre=meta.ogre)
