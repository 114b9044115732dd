"""The former name of :mod:`compositor.scene.presets` (the built-in scenes of
``samples.cfg``), which earlier READMEs showed: kept so that code importing it
keeps working, with a DeprecationWarning."""
from __future__ import annotations

import warnings

from compositor.scene.presets import (SampleSpec, SamplesConfig, load_sample, parse,  # noqa: F401
                                      sample_names, sample_spec)

warnings.warn("compositor.scene.samples is now compositor.scene.presets", DeprecationWarning,
              stacklevel=2)
