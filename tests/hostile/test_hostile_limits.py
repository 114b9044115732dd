"""GL limits, memory and odd files: what used to end in a traceback (an
incomplete framebuffer, ArrayMemoryError, Pillow's DecompressionBombError,
a missing charset_normalizer) is one located line that says what and how much.
"""
from __future__ import annotations

import os
import shutil
import struct
import zlib
from pathlib import Path

import pytest

GRAPH_DATA = Path(__file__).resolve().parents[1] / "data" / "graph"

#: The CLI's address space in these cases: every huge job must be refused
#: before it allocates, so it never comes near this.
MEMORY_MB = 2048


def _copy_compositor(texture_line: str, input_line: str = "input 0 rt") -> str:
    return f"""
compositor L/C
{{
    technique
    {{
        {texture_line}
        target rt
        {{
            input none
            pass render_quad
            {{
                material L/Fill
            }}
        }}
        target_output
        {{
            input none
            pass render_quad
            {{
                material L/Copy
                {input_line}
            }}
        }}
    }}
}}
"""


MATERIALS = """
fragment_program L/Fill_fp glsl
{
    source fill_fp.glsl
}
fragment_program L/Copy_fp glsl
{
    source copy_fp.glsl
}
material L/Fill
{
    technique
    {
        pass
        {
            vertex_program_ref Ogre/Compositor/StdQuad_vp {}
            fragment_program_ref L/Fill_fp
            {
                param_named colour float4 1 1 1 1
            }
        }
    }
}
material L/Copy
{
    technique
    {
        pass
        {
            vertex_program_ref Ogre/Compositor/StdQuad_vp {}
            fragment_program_ref L/Copy_fp {}
            texture_unit
            {
            }
        }
    }
}
"""


def _location(root: Path, compositor: str) -> None:
    loc = root / "mine"
    loc.mkdir()
    for shader in ("fill_fp.glsl", "copy_fp.glsl"):
        shutil.copy(GRAPH_DATA / shader, loc / shader)
    (loc / "l.material").write_text(MATERIALS)
    (loc / "l.compositor").write_text(compositor)


def _render_location(hostile, *extra: str):
    return hostile("render", "--location", "mine", "--chain", "L/C", "--size", "8x8",
                   "-o", "out.npy", *extra, memory_mb=MEMORY_MB)


def test_a_render_too_big_for_memory_says_how_much(hostile):
    r = hostile("render", "--sample", "cornell", "--size", "16384x16384", "-o", "big.npy",
                memory_mb=MEMORY_MB)
    r.assert_clean_error("the render graph at 16384x16384", "GiB of memory;", "is available")


def test_a_compositor_texture_too_big_for_memory_says_how_much(hostile, tmp_path):
    _location(tmp_path, _copy_compositor("texture rt 16384 16384 PF_FLOAT32_RGBA"))
    _render_location(hostile).assert_clean_error("needs about 4.0 GiB of memory")


@pytest.mark.parametrize("fmt, expected", [("PF_DEPTH32F", "is a depth format"),
                                           ("PF_R8_SINT", "is an integer format")])
def test_output_formats_that_cannot_be_the_output(hostile, fmt, expected):
    r = hostile("render", "--sample", "cornell", "--size", "16x12", "--output-format", fmt,
                "-o", "out.npy")
    r.assert_clean_error(f"output format {fmt} {expected}")


def _png_header_only(path: Path, width: int, height: int) -> None:
    """A PNG that declares width x height (greyscale) with one row of data:
    enough for Pillow to refuse it on opening, without 196 MB of pixels."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(
            ">I", zlib.crc32(kind + data))
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr)
                     + chunk(b"IDAT", zlib.compress(b"\x00" * (width + 1)))
                     + chunk(b"IEND", b""))


def test_a_huge_png_texture_names_the_file_and_its_size(hostile, tmp_path):
    # No input on unit 0: the unit reads its own texture, the huge file.
    _location(tmp_path, _copy_compositor("texture rt target_width target_height "
                                         "PF_FLOAT32_RGBA", input_line=""))
    (tmp_path / "mine" / "l.material").write_text(MATERIALS.replace(
        "            texture_unit\n            {\n            }",
        "            texture_unit\n            {\n                texture huge.png\n"
        "            }"))
    _png_header_only(tmp_path / "mine" / "huge.png", 14000, 14000)
    _render_location(hostile).assert_clean_error("huge.png' is 14000x14000 pixels",
                                                 "decompression bombs")


@pytest.mark.parametrize("args", [("--rays", "1000000000", "--size", "16x12"),
                                  ("--size", "16384x16384")])
def test_a_reference_too_big_for_memory_says_how_much(hostile, args):
    r = hostile("reference", "--sample", "cornell", "--radius", "1", "--no-cache", *args,
                "-o", "ref.npy", memory_mb=MEMORY_MB)
    r.assert_clean_error("the reference at", "GiB of memory;", "is available")


@pytest.mark.parametrize("data, expected", [
    (os.urandom(2000) + b"\x00", "not a text .obj file: binary data"),
    (b"v 0 0 0\nv 1 0 0\nv 0 1 0\n# caf\xe9\nf 1 2 3\n", "not a UTF-8 text .obj file: byte 0xe9"),
])
def test_junk_as_an_obj_mesh(hostile, tmp_path, data, expected):
    (tmp_path / "junk.obj").write_bytes(data)
    r = hostile("render", "--mesh", "junk.obj", "--size", "8x8", "-o", "out.npy")
    r.assert_clean_error("mesh 'junk.obj'", expected)
    assert "charset_normalizer" not in r.output


def test_a_negative_mrt_index_is_reported_as_written(hostile, tmp_path):
    _location(tmp_path, _copy_compositor(
        "texture rt target_width target_height PF_FLOAT32_RGBA PF_FLOAT32_RGBA",
        "input 0 rt -1"))
    r = _render_location(hostile)
    r.assert_clean_error("l.compositor:21:28: error: 'input' expects an MRT index >= 0, got -1")
    assert "4294967295" not in r.output


@pytest.mark.parametrize("texture_line, expected", [
    ("texture rt -5 target_height PF_FLOAT32_RGBA",
     "l.compositor:6:20: error: a fixed texture size must be at least 1 pixel, got -5"),
    ("texture rt target_width target_height PF_FLOAT32_RGBX",
     "l.compositor:6:47: error: 'texture' does not take 'PF_FLOAT32_RGBX'"),
])
def test_a_bad_texture_is_reported_first_as_itself(hostile, tmp_path, texture_line, expected):
    _location(tmp_path, _copy_compositor(texture_line))
    r = _render_location(hostile)
    r.assert_clean_error(expected)
    assert r.stderr.startswith(str(tmp_path / "mine" / expected.split(":")[0])), r.stderr
    first = r.stderr.splitlines()[0]
    assert expected in first, first
    assert "is not a texture of compositor" not in r.output


#: With the memory check blinded, GL itself meets the 16384^2 framebuffer it
#: cannot allocate under a 3 GiB address space: its error must still say what.
BLIND_MEMORY_CHECK = """
import resource
resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))
import compositor.memory
compositor.memory.available_bytes = lambda: None
from compositor import Resources
from compositor.errors import GraphError
res = Resources.from_cfg()
try:
    res.compile("", (16384, 16384))
except GraphError as exc:
    print(exc)
"""


def test_an_incomplete_framebuffer_names_the_pass_size_and_memory(tmp_path):
    import subprocess
    import sys
    done = subprocess.run([sys.executable, "-c", BLIND_MEMORY_CHECK], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stdout + done.stderr
    assert "GL cannot render into 16384x16384 PF_FLOAT32_RGBA" in done.stdout, done.stdout
    assert "the output's included, take 5.0 GiB" in done.stdout, done.stdout
