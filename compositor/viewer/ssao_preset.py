"""The SSAO sample as a preset of the browser (:mod:`compositor.viewer.preset`):
technique, filter, modulate and G-buffer view pickers that compose the
sample's chain (:func:`compositor.ssao.choices.sample_chain`)."""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

from compositor.frontend.chain import ChainSpec
from dataclasses import replace

from compositor.defs.slider import ParamSpec
from compositor.ssao.choices import SAMPLE_PARAMS, SampleChoices, sample_chain

if TYPE_CHECKING:
    from compositor.frontend.catalog import Catalog
    from compositor.viewer.state import ViewerState


class SsaoPreset:
    label = "(SSAO sample)"

    def choices(self, catalog: "Catalog") -> SampleChoices:
        return SampleChoices.from_catalog(catalog)

    def chain(self, catalog: "Catalog", state: "ViewerState") -> ChainSpec:
        return sample_chain(catalog, state.technique, state.filter, state.modulate,
                            state.debug_view)

    def draw(self, panel: Any, state: "ViewerState") -> None:
        c = state.choices
        if not c.usable:
            return
        s = state
        panel.combo("technique", "technique", c.techniques,
                    s.technique if s.is_sample else None, s.set_technique)
        panel.combo("filter", "filter", c.filters, s.filter if s.is_sample else None,
                    s.set_filter)
        if c.has_modulate:
            panel.checkbox("modulate the lit scene", "modulate", s.modulate, s.toggle_modulate)
        if c.debug_views:
            views = ["(none)", *c.debug_views]
            current = s.debug_view if s.is_sample and s.debug_view else "(none)"
            panel.combo("G-buffer view", "debug_view", views, current,
                        lambda v: s.set_debug_view(None if v == "(none)" else v))

    def annotate(self, uniform: str, spec: ParamSpec) -> ParamSpec:
        meta = SAMPLE_PARAMS.get(uniform)
        if meta is None:
            return spec
        return replace(spec, reference=meta.reference, used_by=meta.used_by, ogre=meta.ogre)
