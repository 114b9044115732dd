"""tools/ogre_uv_probe.py's own side: the probe's scripts render here and its
bits decode to the uv0 the rasteriser interpolated, which in OGRE's
convention runs from the top row, as OGRE's window does (the comparison
with OGRE itself needs Debian's OGRE and is the tool's job, not a test's)."""
from __future__ import annotations

import numpy as np
import pytest

from shared_paths import SHARED

pytestmark = pytest.mark.skipif(not (SHARED / "ogre-media").is_dir(),
                                reason="OGRE's media are not in ../shared")


def test_probe_bits_are_uv0_interpolated_from_the_top_row(tmp_path):
    from compositor.gl.context import shared_context
    from tools.ogre_uv_probe import bits, ours, write_scripts
    if not shared_context().raw.has_flip_y:
        pytest.skip("this GL has no GL_MESA_framebuffer_flip_y")
    write_scripts(tmp_path)
    w, h = 40, 30
    images = ours(tmp_path, (w, h))
    v = bits(images[0, 0], images[0, 1])
    u = bits(images[1, 0], images[1, 1])
    f = np.float32
    # the first triangle (top-left, bottom-left, top-right) from its first
    # vertex, the top-left corner: v = fl(fl(1/h) * (y + 1/2)) exactly
    rows = f(1) / f(h) * (np.arange(h, dtype=f) + f(0.5))
    np.testing.assert_array_equal(v[:, 0], rows)
    cols = f(1) / f(w) * (np.arange(w, dtype=f) + f(0.5))
    np.testing.assert_array_equal(u[0, :], cols)
