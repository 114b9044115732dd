"""Fixtures of the generator tests: the textures are built once per session
(the Volumetric k-means takes a few seconds)."""
from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def built_textures():
    from tools.make_kernels import build_all

    return {t.file: t for t in build_all()}
