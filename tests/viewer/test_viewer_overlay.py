"""The overlay's numbers and the screenshot files (no window)."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from PIL import Image

from compositor.errors import UsageError
from compositor.viewer.overlay import FrameHistory, overlay_lines
from compositor.viewer.screenshot import (read_metadata, save_png, screenshot_name, unique_path,
                                          view_metadata)


def stats(gpu: dict[str, float], timing: str = "fenced") -> dict:
    return {"timing": timing,
            "passes": {n: {"gpu_ms": ms if timing != "off" else None, "cpu_ms": ms / 10}
                       for n, ms in gpu.items()},
            "textures": {"allocated_bytes": 3 << 20, "declared_bytes": 6 << 20,
                         "physical_textures": 3, "allocated_surfaces": 3,
                         "declared_surfaces": 6}}


def test_frame_rate_and_medians():
    h = FrameHistory(length=4)
    t = 0.0
    for ms in (10.0, 30.0, 20.0, 20.0, 20.0):
        h.push(t, stats({"a": ms, "b": 1.0}))
        t += ms / 1000
    # The first push starts the clock; intervals are the four latest.
    assert h.fps == pytest.approx(4 / 0.08)        # intervals 10, 30, 20, 20 ms
    assert h.frame_ms == pytest.approx(20.0)
    timing, rows, total = h.pass_times()
    assert timing == "fenced"
    assert rows == [("a", 20.0), ("b", 1.0)]            # medians of the kept frames
    assert total == pytest.approx(21.0)


def test_a_new_graph_starts_new_statistics():
    h = FrameHistory()
    h.push(0.0, stats({"old": 5.0}))
    h.clear_stats()
    h.push(0.1, stats({"new": 2.0}))
    assert [n for n, _ in h.pass_times()[1]] == ["new"]
    assert FrameHistory().pass_times() == ("", [], None) and FrameHistory().fps == 0.0


def test_overlay_lines():
    h = FrameHistory()
    h.push(0.0, stats({"SSAO/GBuffer:mrt#0:clear": 1.0}))
    h.push(0.05, stats({"SSAO/GBuffer:mrt#0:clear": 1.0}))
    lines = overlay_lines(h, chain="SSAO/Crytek/NoFilter",
                          compositors=["SSAO/GBuffer", "SSAO/Crytek", "SSAO/Post/NoFilter"],
                          scene="cornell", size=(160, 120), vsync=False, camera="0,5,20,0,5,0",
                          speed=3.5)
    text = "\n".join(lines)
    assert lines[0].split()[:2] == ["20.0", "fps"] and "vsync off" in lines[0]
    assert "chain: SSAO/Crytek/NoFilter" in text
    assert "SSAO/GBuffer > SSAO/Crytek > SSAO/Post/NoFilter" in text
    assert "GPU ms per pass (fenced timing):" in text and "1.00" in text
    assert "textures: 3.00 MiB in 3 (6.00 MiB declared, 3/6 surfaces)" in text
    assert "camera: 0,5,20,0,5,0" in text


def test_untimed_frames_show_cpu_times():
    h = FrameHistory()
    h.push(0.0, stats({"p": 4.0}, timing="off"))
    lines = overlay_lines(h, chain="X", compositors=["X"], scene="s", size=(8, 8), vsync=True,
                          camera="c", speed=1.0)
    assert any(l.startswith("CPU ms per pass (off timing)") for l in lines)
    assert any("0.40" in l for l in lines)


def test_screenshot_png_carries_its_view(tmp_path):
    img = np.zeros((6, 8, 4), np.float32)
    img[..., 0] = np.linspace(0, 1, 8)[None, :]
    img[..., 3] = 1.0
    img[0, 0, 1] = math.nan                              # clamped, not a crash
    meta = view_metadata(chain="SSAO/Crytek/NoFilter", compositors=["SSAO/GBuffer", "SSAO/Crytek"],
                         parameters={"cDirection": (1.0, 0.0), "cLambda": 5.0},
                         camera="0.0,5.0,20.0,0.0,5.0,0.0,45.0,0.1,400.0", scene="cornell",
                         size=(8, 6), renderer="llvmpipe", timing="fenced")
    path = save_png(img, tmp_path / "deep" / "shot.png", meta)
    back = read_metadata(path)
    assert back["chain"] == "SSAO/Crytek/NoFilter" and back["scene"] == "cornell"
    assert json.loads(back["parameters"]) == {"cDirection": [1.0, 0.0], "cLambda": 5.0}
    assert back["size"] == "8x6" and back["Software"] == "ogre-compositor view"
    pixels = np.asarray(Image.open(path))
    assert pixels.shape == (6, 8, 3)                    # RGB: a window has no alpha
    assert pixels[0, 7, 0] == 255 and pixels[0, 0, 0] == 0 and pixels[0, 0, 1] == 0
    with pytest.raises(UsageError, match="must end in .png"):
        save_png(img, tmp_path / "shot.jpg", meta)


def test_screenshot_names():
    name = screenshot_name("cornell", "SSAO/HemisphereMC/CrossBilateralFilter +Modulate",
                           (800, 600), when=0.0)
    assert name.startswith("cornell_HemisphereMC_CrossBilateralFilter_+Modulate_800x600_")
    assert name.endswith(".png") and "/" not in name and " " not in name
    assert screenshot_name("file:/x/a b.glb", "B&W,Blur", (8, 8), when=0.0).startswith(
        "file_x_a_b.glb_B_W_Blur_8x8_")


def test_unique_paths(tmp_path):
    (tmp_path / "a.png").write_bytes(b"")
    (tmp_path / "a-2.png").write_bytes(b"")
    assert unique_path(tmp_path, "a.png") == tmp_path / "a-3.png"
    assert unique_path(tmp_path, "b.png") == tmp_path / "b.png"
