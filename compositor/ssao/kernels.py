"""The constant kernels compiled into the SSAO shaders: ``shaders/SSAO/SSAOKernels.glsl``.

A kernel texture fetch costs as much as a depth fetch on a software
rasteriser, and a kernel indexed per pixel defeats constant folding; so the
default sample count of HemisphereMC and Volumetric reads its 32 samples
from GLSL constants and turns them per pixel of the 4x4 interleaving tile
(``tileRotation`` in ``SSAOCommon.glsl``) instead of reading one of 16
kernels from the texture. The constants are row 0 of the checked-in kernel
textures (``media/textures``, made by ``tools/make_kernels.py``), decoded
exactly as the shaders decode a texel (byte / 255, signed channels
``* 2 - 1``), so the constant path and the texture path (used for other
sample counts) see the same numbers.

    python -m compositor.ssao.kernels            # rewrite SSAOKernels.glsl
    python -m compositor.ssao.kernels --check    # exit 1 if it is stale

``tests/shaders`` checks that the file matches the textures.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from compositor.resource_groups import data_root

HEMISPHERE_TEXTURE = "ssao_hemisphere_kernels_32x16.png"
VOLUMETRIC_TEXTURE = "ssao_volumetric_disk_32x16.png"
KERNEL_SAMPLES = 32


def texture_path(name: str) -> Path:
    return data_root() / "media" / "textures" / name


def include_path() -> Path:
    return data_root() / "shaders" / "SSAO" / "SSAOKernels.glsl"


def read_texels(name: str) -> np.ndarray:
    """The 8-bit RGBA texels of a kernel texture, (rows, columns, 4)."""
    from PIL import Image

    with Image.open(texture_path(name)) as im:
        return np.asarray(im.convert("RGBA"), dtype=np.uint8)


def _f(v: float) -> str:
    # 9 significant digits round-trip a float32 exactly
    text = f"{np.float32(v):.9g}"
    return text if any(c in text for c in ".e") else text + ".0"


def hemisphere_row0() -> np.ndarray:
    """Row 0 of the hemisphere kernel texture: 32 tangent-space unit-ish
    directions (z = along the normal), decoded as the shader decodes them."""
    t = read_texels(HEMISPHERE_TEXTURE)[0, :KERNEL_SAMPLES].astype(np.float32)
    return t[:, :3] / np.float32(255.0) * np.float32(2.0) - np.float32(1.0)


def volumetric_row0() -> np.ndarray:
    """Row 0 of the volumetric disk texture: (x, y, weight / 2) per sample."""
    t = read_texels(VOLUMETRIC_TEXTURE)[0, :KERNEL_SAMPLES].astype(np.float32)
    xy = t[:, :2] / np.float32(255.0) * np.float32(2.0) - np.float32(1.0)
    w = t[:, 3:4] / np.float32(255.0)
    return np.concatenate([xy, w], axis=1)


def _array(name: str, rows: np.ndarray, comment: str) -> list[str]:
    n, k = rows.shape
    lines = [f"// {comment}", f"const vec{k} {name}[{n}] = vec{k}[{n}]("]
    for i, row in enumerate(rows):
        sep = "," if i + 1 < n else ""
        lines.append(f"    vec{k}({', '.join(_f(v) for v in row)}){sep}")
    lines.append(");")
    return lines


def render_include() -> str:
    lines = [
        "// SSAOKernels.glsl: constant kernels of the SSAO techniques (generated: do not edit).",
        "//",
        "// What it holds: row 0 of media/textures/" + HEMISPHERE_TEXTURE + " and of",
        "// media/textures/" + VOLUMETRIC_TEXTURE + ", decoded as a shader decodes",
        "// a texel (byte / 255; signed channels * 2 - 1), written by",
        "// `python -m compositor.ssao.kernels`. The techniques' default sample count",
        "// reads these (constant-folded after unrolling) and turns them per pixel of",
        "// the 4x4 tile; other counts read the textures. See compositor/ssao/kernels.py.",
        "//",
        "// Guards: none needed: constants (tests/shaders checks them against the",
        "// textures).",
        "",
        "#ifndef SSAO_KERNELS_GLSL",
        "#define SSAO_KERNELS_GLSL",
        "",
    ]
    lines += _array("HEMISPHERE_KERNEL", hemisphere_row0(),
                    "HemisphereMC: cosine-distributed directions, tangent space (z = normal)")
    lines.append("")
    lines += _array("VOLUMETRIC_DISK", volumetric_row0(),
                    "Volumetric: k-means disk points (x, y) and Voronoi weight / 2 (z)")
    lines += ["", "#endif", ""]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Write shaders/SSAO/SSAOKernels.glsl from the "
                                             "kernel textures.")
    ap.add_argument("--check", action="store_true", help="only check that the file is current")
    args = ap.parse_args(argv)
    text = render_include()
    path = include_path()
    if args.check:
        current = path.read_text() if path.is_file() else ""
        if current != text:
            print(f"{path} is stale: run python -m compositor.ssao.kernels", file=sys.stderr)
            return 1
        return 0
    path.write_text(text)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
