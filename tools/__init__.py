"""Generators of the project's media: kernels, noise textures and scenes.

Run them from the repository root, e.g. ``python -m tools.make_kernels`` and
``python -m tools.make_scenes``; every generator is seeded and deterministic,
and the tests regenerate its outputs and compare them with the checked-in files.
"""
