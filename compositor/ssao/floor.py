"""Fetch-floor passes: a pass's texture fetches with no arithmetic, timed.

:func:`floor_defines` turns a pass's declared fetches
(:mod:`compositor.ssao.fetches`) into the defines of
``shaders/Bench/FetchFloorFP.glsl``; :class:`FloorBench` holds the textures a
floor reads -- the frame's own G-buffer and occlusion, read back and uploaded
again in the same formats, and the sample's kernel images -- and makes one
:class:`FloorPass` per declared pass, rendering into a target of the pass's
own format, timed as the executor's fenced mode times a pass (finish, draw,
finish, wall clock).

Runs on the GL context the graphs use (``Resources.context``) and leaves it
as the executor expects it (samplers cleared, the home framebuffer bound).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import moderngl
import numpy as np

from compositor.bench.clock import finished_ms
from compositor.errors import GraphError
from compositor.resource_groups import data_root
from compositor.ssao.fetches import FORMATS, Fetch, PassFetches

#: Footprint pattern -> FetchFloorFP.glsl's FLOOR<K>_PATTERN.
_PATTERN = {"point": 0, "disk": 1, "diamond": 1, "rays": 2, "line_x": 3, "line_y": 4,
            "box": 5, "quads": 8}
#: Roles of small wrap-addressed images: their "point" fetches are per tile
#: texel (rotation) or per kernel texel (kernel).
_IMAGE_PATTERN = {"rotation": 6, "kernel": 7}
MAX_STREAMS = 6

#: Kernel images the sample binds, by role.
KERNEL_IMAGES = {"kernel": "ssao_hemisphere_kernels_32x16.png",
                 "rotation": "ssao_crytek_planes_4x4.png"}

# OGRE's full-screen quad, at depth 0 (z = -1), from gl_VertexID alone (a
# tiny test-style shader: the floor shader itself is in shaders/Bench)
_QUAD_VS = """#version 330 core
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0;
    gl_Position = vec4(p, -1.0, 1.0);
}
"""

#: Pixel formats a floor pass can read or write: (components, moderngl dtype).
_TARGETS = {"PF_FLOAT32_R": (1, "f4"), "PF_FLOAT32_GR": (2, "f4"), "PF_FLOAT16_GR": (2, "f2"),
            "PF_FLOAT32_RGBA": (4, "f4"), "PF_FLOAT16_RGBA": (4, "f2"),
            "PF_FLOAT16_R": (1, "f2"), "PF_BYTE_RGBA": (4, "f1"), "PF_A8R8G8B8": (4, "f1"),
            "PF_R8G8B8A8": (4, "f1")}


_INCLUDE = re.compile(r'^[ \t]*#include[ \t]+"([^"]+)"[ \t]*$', re.M)


def _with_includes(path: Path, seen: frozenset[str] = frozenset()) -> str:
    """The text of a shader of the sample with its includes (files beside it)
    inlined, as the program loader does: the mask shader reads the depth
    through the G-buffer's decode API, and this context compiles it without
    the loader (no resource group here)."""
    def inline(m: re.Match) -> str:
        name = m.group(1)
        return "" if name in seen else _with_includes(path.parent / name, seen | {name})
    return _INCLUDE.sub(inline, path.read_text())


def shader_path() -> Path:
    return data_root() / "shaders" / "Bench" / "FetchFloorFP.glsl"


def floor_defines(pf: PassFetches) -> dict[str, str]:
    """The FetchFloorFP.glsl defines of a pass's fetches (one stream each)."""
    fetches = [f for f in pf.fetches if f.count > 0]
    if len(fetches) > MAX_STREAMS:
        raise GraphError(f"pass '{pf.material}' declares {len(fetches)} fetch streams; "
                         f"the floor shader has {MAX_STREAMS}")
    out: dict[str, str] = {}
    for k, f in enumerate(fetches):
        pattern = _IMAGE_PATTERN.get(f.role, _PATTERN[f.pattern]) if f.pattern == "point" \
            else _PATTERN[f.pattern]
        out[f"FLOOR{k}_COUNT"] = str(int(f.count))
        out[f"FLOOR{k}_PATTERN"] = str(pattern)
        out[f"FLOOR{k}_SPREAD"] = f"{float(f.spread_px):.6g}"
        out[f"FLOOR{k}_INTERLEAVED"] = "1" if f.interleaved else "0"
        out[f"FLOOR{k}_CHANNELS"] = str(_TARGETS.get(f.format, (4, "f4"))[0])
        if f.gather is not None:
            # a gather returns one channel of four texels: all four summed
            out[f"FLOOR{k}_GATHER"] = str(int(f.gather))
            out["FLOOR_GATHERS"] = "1"
    return out


def floor_source(defines: Mapping[str, str]) -> str:
    """FetchFloorFP.glsl with ``defines`` inserted after its #version line."""
    lines = shader_path().read_text().splitlines()
    block = [f"#define {k} {v}" for k, v in sorted(defines.items())]
    return "\n".join(lines[:1] + block + lines[1:]) + "\n"


@dataclass
class _Image:
    texture: moderngl.Texture
    address: str                       # "clamp" | "border" | "wrap"


class FloorPass:
    """One floor pass, ready to run: program, bound images, target."""

    def __init__(self, bench: "FloorBench", pf: PassFetches, target_format: str) -> None:
        ctx = bench.ctx
        self.bench = bench
        self.material = pf.material
        self.fetches = pf.total
        self.defines = floor_defines(pf)
        try:
            self.program = ctx.program(vertex_shader=_QUAD_VS,
                                       fragment_shader=floor_source(self.defines))
        except moderngl.Error as exc:
            raise GraphError(f"fetch floor of '{pf.material}' does not compile: {exc}") from None
        comps, dtype = _TARGETS.get(target_format, (4, "f4"))
        self.target = ctx.texture(bench.size, comps, dtype=dtype)
        # a masked pass runs on geometry only, as the pass it stands for
        self.masked = pf.masked
        self.fbo = ctx.framebuffer([self.target], bench.mask_depth() if pf.masked else None)
        self.vao = ctx.vertex_array(self.program, [])
        if "cViewportSize" in self.program:
            w, h = bench.size
            self.program["cViewportSize"].value = (float(w), float(h), 1.0 / w, 1.0 / h)
        self.samplers: list[tuple[int, moderngl.Sampler]] = []
        for k, f in enumerate(x for x in pf.fetches if x.count > 0):
            name = f"sFloor{k}"
            if name not in self.program:
                continue
            self.program[name].value = k
            self.samplers.append((k, bench.sampler(f)))
        bench.ctx_home()

    def run(self) -> None:
        ctx = self.bench.ctx
        self.fbo.use()
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
        if self.masked:
            ctx.enable(moderngl.DEPTH_TEST)
            ctx.depth_func = "<"
            self.fbo.depth_mask = False
        for unit, s in self.samplers:
            s.use(unit)
        self.vao.render(moderngl.TRIANGLES, vertices=3)
        if self.masked:
            ctx.disable(moderngl.DEPTH_TEST)
            ctx.depth_func = "<="

    def time_ms(self) -> float:
        """One fenced run: wall clock from a finished GL to the pass finished."""
        ms = finished_ms(self.bench.ctx, self.run)
        self.bench.ctx_home()
        return ms

    def release(self) -> None:
        for obj in (self.vao, self.fbo, self.target, self.program):
            obj.release()
        for _, s in self.samplers:
            s.release()
        self.samplers = []


class FloorBench:
    """The textures fetch floors read, on one GL context.

    ``images`` maps roles to arrays (H x W or H x W x C float32, row 0 at
    the top, as a frame's read-back gives them); roles missing here are
    filled: ``blur`` from ``depth`` (same format), ``kernel`` and
    ``rotation`` from the sample's kernel images, ``scene`` with grey.
    """

    def __init__(self, glctx, size: tuple[int, int], images: Mapping[str, np.ndarray]) -> None:
        self.glctx = glctx
        self.ctx: moderngl.Context = glctx.ctx
        self.size = (int(size[0]), int(size[1]))
        self._images: dict[str, _Image] = {}
        self._passes: list[FloorPass] = []
        self._mask: moderngl.Texture | None = None
        w, h = self.size
        arrays = dict(images)
        if "blur" not in arrays and "depth" in arrays:
            arrays["blur"] = arrays["depth"]
        for role, a in arrays.items():
            a = np.asarray(a, dtype=np.float32)
            if a.ndim == 2:
                a = a[..., None]
            if a.shape[:2] != (h, w):
                raise GraphError(f"floor image '{role}' is {a.shape[1]}x{a.shape[0]}, "
                                 f"not {w}x{h}")
            # in the role's own format: a fetch of RG16F costs about 0.6x one of
            # RGBA32F here, so a floor in another format is another floor
            comps, dtype = _TARGETS.get(FORMATS.get(role, ""), (a.shape[2], "f4"))
            if a.shape[2] < comps:
                a = np.concatenate([a, np.zeros((h, w, comps - a.shape[2]), np.float32)], axis=2)
            a = a[..., :comps]
            data = np.ascontiguousarray(a[::-1].astype(np.float16 if dtype == "f2" else np.float32))
            tex = self.ctx.texture((w, h), comps, data.tobytes(), dtype=dtype)
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._images[role] = _Image(tex, "border" if role == "depth" else "clamp")
        for role, file in KERNEL_IMAGES.items():
            if role not in self._images:
                self._images[role] = _Image(self._kernel_image(file), "wrap")
        if "scene" not in self._images:
            grey = np.full((h, w, 4), 128, dtype=np.uint8)
            tex = self.ctx.texture((w, h), 4, grey.tobytes())
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._images["scene"] = _Image(tex, "clamp")
        self.ctx_home()

    def _kernel_image(self, file: str) -> moderngl.Texture:
        from PIL import Image

        path = data_root() / "media" / "textures" / file
        with Image.open(path) as im:
            data = np.asarray(im.convert("RGBA"), dtype=np.uint8)
        tex = self.ctx.texture((data.shape[1], data.shape[0]), 4,
                               np.ascontiguousarray(data).tobytes())
        tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        return tex

    def mask_depth(self) -> moderngl.Texture:
        """The background mask as the sample's passes see it: depth 1 on
        geometry, 0 on background, drawn by shaders/SSAO/BackgroundMaskFP.glsl
        from the depth image (made once)."""
        if self._mask is not None:
            return self._mask
        if "depth" not in self._images:
            raise GraphError("a masked floor needs the frame's depth image")
        ctx = self.ctx
        self._mask = ctx.depth_texture(self.size)
        colour = ctx.texture(self.size, 1, dtype="f4")
        fbo = ctx.framebuffer([colour], self._mask)
        src = _with_includes(data_root() / "shaders" / "SSAO" / "BackgroundMaskFP.glsl")
        prog = ctx.program(vertex_shader=_QUAD_VS, fragment_shader=src)
        prog["sDepth"].value = 0
        w, h = self.size
        prog["cViewportSize"].value = (float(w), float(h), 1.0 / w, 1.0 / h)
        vao = ctx.vertex_array(prog, [])
        sampler = self.sampler(Fetch("depth", 1))
        try:
            fbo.use()
            ctx.enable(moderngl.DEPTH_TEST)
            ctx.depth_func = "1"              # always: write the mask everywhere
            sampler.use(0)
            vao.render(moderngl.TRIANGLES, vertices=3)
            ctx.depth_func = "<="
            ctx.disable(moderngl.DEPTH_TEST)
        finally:
            self.ctx_home()
            for obj in (vao, prog, fbo, colour, sampler):
                obj.release()
        return self._mask

    def sampler(self, f: Fetch) -> moderngl.Sampler:
        img = self._images.get(f.role)
        if img is None:
            raise GraphError(f"no image for fetch role '{f.role}'")
        s = self.ctx.sampler(repeat_x=img.address == "wrap", repeat_y=img.address == "wrap",
                             filter=(moderngl.NEAREST, moderngl.NEAREST), texture=img.texture)
        if img.address == "border":
            s.border_color = (0.0, 0.0, 0.0, 0.0)
        return s

    def ctx_home(self) -> None:
        self.ctx.clear_samplers(0, MAX_STREAMS)
        self.glctx.go_home()

    def floor(self, pf: PassFetches, target_format: str = "PF_FLOAT32_R") -> FloorPass:
        fp = FloorPass(self, pf, target_format)
        self._passes.append(fp)
        return fp

    def release(self) -> None:
        for fp in self._passes:
            fp.release()
        self._passes = []
        for img in self._images.values():
            img.texture.release()
        self._images = {}
        if self._mask is not None:
            self._mask.release()
            self._mask = None
        self.ctx_home()

    def __enter__(self) -> "FloorBench":
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()
