"""Definitions and their translators.

:mod:`.model` holds the typed definitions (the contract with the render graph
and the executor). One translator per object class turns compiled script
objects into them: :mod:`.material` (material, technique, pass,
texture_unit), :mod:`.compositor` (compositor, technique, target, pass),
:mod:`.program` (GPU programs, parameters, shared_params), :mod:`.sampler`,
:mod:`.chain` (our chain class); :mod:`.keywords` is their shared
keyword-table machinery. Which translator a top-level object goes to is the
registry of kinds (:mod:`compositor.library.kinds`).
"""
