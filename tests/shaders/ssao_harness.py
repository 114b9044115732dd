"""A test-only harness: run one SSAO fragment shader with raw moderngl.

The SSAO sample's shaders live in ``shaders/SSAO/`` and are normally run by the
executor from the material scripts. These tests check the shaders themselves,
without the script compiler or the render graph: a G-buffer is made
analytically in numpy (:mod:`ssao_scenes`), uploaded as float textures, one
full-screen pass runs, and the float32 result comes back as an array.

Conventions match the executor's (see DEVELOPERS.md and docs/ssao.md):

- arrays are ``(H, W, C)`` with row 0 the *top* row, as
  :meth:`compositor.scene.camera.Camera.view_rays` makes them; GL's row 0 is
  the bottom one, so image arrays are flipped on upload and on read-back.
  Kernel textures are uploaded as stored (texel (x, y) = PNG column x, row y),
  as a plain image upload does; they are indexed by ``gl_FragCoord & 3`` only;
- the vertex stage is a stand-in for ``Ogre/Compositor/StdQuad_vp``: a
  full-screen triangle with ``out vec2 oUv0`` (0..1 over the viewport, y up);
- camera auto parameters use the OGRE names the materials bind
  (``cViewportSize``, ``cProjection``, ``cFov``, ``farClipDistance``,
  ``nearClipDistance``);
- sources go through the project's program loader
  (:func:`compositor.gl.programs.load_source`): ``#include`` lines resolved
  by flat name in the resource group, the program's ``preprocessor_defines``
  and the test's defines inserted after ``#version``, exactly as the
  executor compiles them (one include rule for tests and product);
- a texture's addressing is given per :class:`Texture` (``wrap`` as the
  kernel units, ``border``: reads 0 off the texture, as the materials bind
  the G-buffer's depth surface).
"""
from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import moderngl
import numpy as np

from compositor.scene.camera import Camera

REPO = Path(__file__).resolve().parents[2]
SHADER_DIR = REPO / "shaders" / "SSAO"
TEXTURE_DIR = REPO / "media" / "textures"

#: The stand-in for Ogre/Compositor/StdQuad_vp (a tiny test shader).
QUAD_VS = """
#version 330 core
out vec2 oUv0;
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0;
    oUv0 = p * 0.5 + 0.5;
    gl_Position = vec4(p, 0.0, 1.0);
}
"""


def spec_defines(gltypes: Mapping[str, str] | None = None, **values: object) -> dict[str, str]:
    """The defines the executor compiles in for uniforms a shader's ``#pragma
    compositor specialize`` names (:func:`compositor.gl.specialize.defines_for`;
    each ``float`` unless ``gltypes`` says otherwise)."""
    from compositor.gl.specialize import defines_for

    out: dict[str, str] = {}
    for name, value in values.items():
        out.update(defines_for(name, (gltypes or {}).get(name, "float"), value))
    return out


SPEC_PREFIX = "COMPOSITOR_SPEC_"


class ShaderCompileError(AssertionError):
    """A shader of the sample does not compile or link on this GL."""


@functools.lru_cache(maxsize=None)
def _catalog():
    from compositor.api import Resources

    return Resources.from_cfg().catalog


@functools.lru_cache(maxsize=None)
def _program_of(file: str) -> tuple[str, str]:
    """(program name, stage) of the script program whose source is ``file``:
    its ``preprocessor_defines`` come with it. When several programs share a
    source, the one with the fewest defines, then the first by name: a
    variant's program adds defines to the form the tests hold (e.g.
    SSAO/Post/CrossBilateralFilter7_fp's SSAO_CBF_RADIUS=3; a test asks for
    it by passing the define)."""
    catalog = _catalog()
    found = sorted((len(d.defines), name, d.stage) for name, d in catalog.programs.items()
                   if getattr(d, "source", None) == file)
    if not found:
        raise ShaderCompileError(f"no program of the resource group has source {file}")
    return found[0][1:]


def shader_source(file: str, defines: Mapping[str, object] | None = None) -> str:
    """The text the executor compiles for ``shaders/SSAO/<file>``: includes
    expanded and defines inserted by :func:`compositor.gl.programs.load_source`
    (the program's ``preprocessor_defines``, then ``defines``, which win)."""
    from compositor.gl.programs import load_source
    from compositor.frontend.payloads import ResolvedProgram

    catalog = _catalog()
    name, stage = _program_of(file)
    defn = catalog.programs[name]
    rp = ResolvedProgram(stage=stage, defn=defn, ref_name=name, source=defn.source,
                         group=catalog.group_of_program(name))
    return load_source(catalog, rp, {k: str(v) for k, v in (defines or {}).items()}).text


def with_loader_defines(text: str, now: str) -> str:
    """A revision's shader ``text`` (includes expanded) given the ``#define``
    lines today's loader inserts after ``#version`` in ``now`` (the shader
    as :func:`shader_source` builds it), less those the revision defines
    itself: benchmarks time an old shader as the executor would compile it."""
    head = now[:now.index("\n") + 1]
    inserted = []
    for line in now.splitlines()[1:]:
        if not line.startswith("#define "):
            break                   # the shader's own defines follow
        inserted.append(line)
    defines = "".join(line + "\n" for line in inserted if line.split()[1] not in text)
    return head + defines + text[text.index("\n") + 1:]


def cpu_ms(ctx: moderngl.Context, fn) -> float:
    """The process's CPU time around ``fn`` and a finish, in ms (with
    ``LP_NUM_THREADS=0`` llvmpipe's work runs on this thread)."""
    ctx.finish()
    t0 = time.process_time()
    fn()
    ctx.finish()
    return (time.process_time() - t0) * 1e3


def expand_includes(text: str, name: str = "<test shader>") -> str:
    """A test's own shader text (a tiny probe written in the test) with its
    ``#include`` lines expanded by the program loader's expander, from the
    resource group, as :func:`shader_source` does for the sample's files
    (one include rule)."""
    from compositor.defs.model import GpuProgramDef
    from compositor.frontend.sources import _Includes
    from compositor.frontend.payloads import ResolvedProgram

    catalog = _catalog()
    group = catalog.default_group
    defn = GpuProgramDef(name, "fragment", ("glsl",), source=name)
    rp = ResolvedProgram(stage="fragment", defn=defn, ref_name=name, source=name, group=group)
    lines, _ = _Includes(catalog, rp).expand(name, text, 0, (name,))
    return "\n".join(line for line, _, _ in lines) + "\n"


def camera_uniforms(camera: Camera, width: int, height: int) -> dict[str, object]:
    """The auto parameters the sample's materials bind, for one camera and viewport."""
    proj = camera.projection_matrix(width / height)
    return {
        "cViewportSize": (float(width), float(height), 1.0 / width, 1.0 / height),
        # GL matrices are column-major: the transpose of the row-major array
        "cProjection": tuple(float(v) for v in proj.T.reshape(-1)),
        "cFov": math.radians(camera.fovy),
        "farClipDistance": float(camera.far),
        "nearClipDistance": float(camera.near),
    }


def _gl_dtype(array: np.ndarray) -> str:
    if array.dtype == np.float32:
        return "f4"
    if array.dtype == np.float16:
        return "f2"
    if array.dtype == np.uint8:
        return "f1"
    raise TypeError(f"unsupported texture dtype {array.dtype}")


@dataclass
class Texture:
    """An array to bind, with how to upload it.

    ``flip``: the array is an image with row 0 at the top (G-buffers, results);
    False for kernel textures, uploaded row by row as stored.
    ``address``: ``wrap``, ``clamp`` or ``border`` (border colour 0).
    """

    data: np.ndarray
    flip: bool = True
    address: str = "wrap"


def as_texture(tex: "Texture | np.ndarray") -> "Texture":
    return tex if isinstance(tex, Texture) else Texture(tex)


def depth_texture(depth: np.ndarray) -> Texture:
    """G-buffer surface 2 as the materials bind it: border addressing, border 0."""
    return Texture(depth, address="border")


def normal_texture(normals: np.ndarray) -> Texture:
    """G-buffer surface 0 as GBufferFP.glsl writes it and the materials bind
    it (clamp): the normals of ``normals[..., :3]`` octahedron-encoded
    (compositor.ssao.gbuffer) in half floats. A zero or non-finite normal,
    which the layout cannot hold, becomes the NaN pair that gbufferNormal
    reads as the zero vector: the broken normal every reader guards."""
    from compositor.ssao.gbuffer import encode_normals

    n = np.asarray(normals, dtype=np.float64)[..., :3]
    with np.errstate(invalid="ignore", over="ignore"):
        n2 = np.sum(n * n, axis=-1, keepdims=True)
    broken = ~(np.isfinite(n2) & (n2 > 0.0))
    with np.errstate(invalid="ignore"):
        e = np.where(broken, np.nan, encode_normals(np.where(broken, 0.0, n)))
    return Texture(np.ascontiguousarray(e.astype(np.float16)), address="clamp")


class ShaderRunner:
    """Compiles the sample's fragment shaders and runs them on arrays."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._programs: dict[tuple, moderngl.Program] = {}
        # moderngl rebinds the current framebuffer after creating objects;
        # a released one would then raise GL_INVALID_OPERATION, so every run
        # ends on this persistent one before releasing its own
        self._idle = ctx.simple_framebuffer((1, 1))

    # -- programs ----------------------------------------------------------
    def program(self, fragment: str, defines: Mapping[str, object] | None = None,
                vertex: str | None = None) -> moderngl.Program:
        """The linked program of ``shaders/SSAO/<fragment>`` (cached).

        ``vertex`` is a file of shaders/SSAO/ (default: the quad stand-in).
        A ``fragment`` of several lines is a tiny test shader's text (its
        includes expanded, no defines).
        """
        key = (fragment, tuple(sorted((defines or {}).items())), vertex)
        prog = self._programs.get(key)
        if prog is None:
            fs = expand_includes(fragment) if "\n" in fragment else \
                shader_source(fragment, defines)
            vs = QUAD_VS if vertex is None else shader_source(vertex, defines)
            try:
                prog = self.ctx.program(vertex_shader=vs, fragment_shader=fs)
            except moderngl.Error as exc:
                raise ShaderCompileError(f"{fragment}: {exc}") from None
            self._programs[key] = prog
        return prog

    # -- textures ----------------------------------------------------------
    def texture(self, tex: Texture | np.ndarray) -> moderngl.Texture:
        tex = as_texture(tex)
        data = np.asarray(tex.data)
        if data.ndim == 2:
            data = data[..., None]
        if tex.flip:
            data = data[::-1]
        data = np.ascontiguousarray(data)
        h, w, c = data.shape
        t = self.ctx.texture((w, h), c, data.tobytes(), dtype=_gl_dtype(data))
        t.filter = (moderngl.NEAREST, moderngl.NEAREST)
        t.repeat_x = t.repeat_y = tex.address == "wrap"
        return t

    def sampler(self, tex: Texture | np.ndarray, texture: moderngl.Texture) -> moderngl.Sampler:
        """A sampler with the texture's addressing (border: colour 0)."""
        tex = as_texture(tex)
        s = self.ctx.sampler(repeat_x=tex.address == "wrap", repeat_y=tex.address == "wrap",
                             filter=(moderngl.NEAREST, moderngl.NEAREST), texture=texture)
        if tex.address == "border":
            s.border_color = (0.0, 0.0, 0.0, 0.0)
        return s

    # -- passes ------------------------------------------------------------
    def run(self, fragment: str, size: tuple[int, int],
            textures: Mapping[str, Texture | np.ndarray] | None = None,
            uniforms: Mapping[str, object] | None = None,
            defines: Mapping[str, object] | None = None,
            outputs: int = 1) -> np.ndarray | list[np.ndarray]:
        """Run ``fragment`` over a ``size = (W, H)`` viewport.

        Samplers named in ``textures`` get units 0, 1, ... in order. Every
        uniform given must exist in the linked program (a typo or a uniform
        the compiler removed fails the test), except the camera auto
        parameters, which a shader may not use. Returns the float32 RGBA
        result, ``(H, W, 4)`` with row 0 at the top (a list for MRT).
        """
        width, height = size
        prog = self.program(fragment, defines)
        gl_textures = []
        samplers = []
        for unit, (name, tex) in enumerate((textures or {}).items()):
            if name not in prog:
                raise KeyError(f"{fragment}: no sampler '{name}' in the linked program")
            prog[name].value = unit
            t = self.texture(tex)
            smp = self.sampler(tex, t)
            smp.use(location=unit)
            gl_textures.append(t)
            samplers.append(smp)
        optional = {"cViewportSize", "cProjection", "cFov", "farClipDistance", "nearClipDistance"}
        # a uniform whose value is compiled in may be gone, as the executor allows
        optional |= {k[len(SPEC_PREFIX):] for k in (defines or {}) if k.startswith(SPEC_PREFIX)}
        for name, value in (uniforms or {}).items():
            if name not in prog:
                if name in optional:
                    continue
                raise KeyError(f"{fragment}: no uniform '{name}' in the linked program")
            prog[name].value = value
        targets = [self.ctx.texture((width, height), 4, dtype="f4") for _ in range(outputs)]
        fbo = self.ctx.framebuffer(color_attachments=targets)
        vao = self.ctx.vertex_array(prog, [])
        try:
            fbo.use()
            self.ctx.viewport = (0, 0, width, height)
            self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
            vao.render(moderngl.TRIANGLES, vertices=3)
            results = []
            for i in range(outputs):
                raw = fbo.read(components=4, attachment=i, dtype="f4")
                results.append(np.frombuffer(raw, dtype=np.float32)
                               .reshape(height, width, 4)[::-1].copy())
            err = self.ctx.error
            if err != "GL_NO_ERROR":
                raise AssertionError(f"{fragment}: GL error {err}")
        finally:
            self._idle.use()
            vao.release()
            fbo.release()
            for unit, smp in enumerate(samplers):
                smp.clear(location=unit)
                smp.release()
            for t in targets + gl_textures:
                t.release()
        return results[0] if outputs == 1 else results


# --------------------------------------------------------------------------
# Kernel textures (media/textures, made by tools/make_kernels.py)
# --------------------------------------------------------------------------

#: The kernel texture each technique binds (its material's texture_unit).
KERNEL_FILES = {
    "Crytek": "ssao_crytek_planes_4x4.png",
    "HorizonBased": "ssao_hbao_rotation_jitter_4x4.png",
    "HemisphereMC": "ssao_hemisphere_kernels_32x16.png",
    "Volumetric": "ssao_volumetric_disk_32x16.png",
}


def kernel_texture(name: str) -> Texture:
    """A checked-in kernel texture as an 8-bit RGBA array (uploaded unflipped)."""
    from PIL import Image

    path = TEXTURE_DIR / name
    if not path.is_file():
        raise FileNotFoundError(f"kernel texture {path} is missing "
                                f"(made by python -m tools.make_kernels)")
    with Image.open(path) as im:
        data = np.asarray(im.convert("RGBA"), dtype=np.uint8)
    return Texture(data, flip=False)


# --------------------------------------------------------------------------
# The G-buffer pass itself (GBufferVP/FP.glsl) on real triangles
# --------------------------------------------------------------------------

def rasterise_gbuffer(runner: ShaderRunner, camera: Camera, size: tuple[int, int],
                      meshes: list[tuple[np.ndarray, np.ndarray, np.ndarray]],
                      defines: Mapping[str, object] | None = None,
                      clear_depth: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Draw ``meshes`` ((vertices, normals, faces) in world space) with the
    G-buffer programs, both faces, depth-tested, into the three surfaces of
    SSAO/GBuffer's formats, cleared to 0. Returns surface 0 (the encoded
    normal, (H, W, 2); compositor.ssao.gbuffer.decode_normals reads it),
    surface 1 (H, W, 4) and surface 2 (the view depth) as (H, W), float32,
    row 0 at the top.

    The auto parameters are computed as the executor does: world = identity,
    so worldview = the camera's view matrix, worldviewproj = proj * view,
    inverse transpose of worldview for the normals.
    """
    ctx = runner.ctx
    width, height = size
    prog = runner.program("GBufferFP.glsl", defines, vertex="GBufferVP.glsl")
    view = camera.view_matrix()
    proj = camera.projection_matrix(width / height)
    autos = {
        "cWorldViewProj": proj @ view,
        "cWorldView": view,
        "cInvTransWorldView": np.linalg.inv(view).T,
    }
    for name, m in autos.items():
        if name not in prog:          # the normal's matrix goes when surface 0 is masked out
            continue
        # GL matrices are column-major: upload the transpose of the row-major array
        prog[name].write(np.ascontiguousarray(m.T, dtype=np.float32).tobytes())
    # SSAO/GBuffer's PF_FLOAT16_GR, PF_FLOAT32_RGBA, PF_FLOAT32_R
    layout = ((2, "f2"), (4, "f4"), (1, "f4"))
    targets = [ctx.texture((width, height), comps, dtype=dt) for comps, dt in layout]
    depth = ctx.depth_renderbuffer((width, height))
    fbo = ctx.framebuffer(color_attachments=targets, depth_attachment=depth)
    vaos, buffers = [], []
    try:
        fbo.use()
        ctx.viewport = (0, 0, width, height)
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        for vertices, normals, faces in meshes:
            vbo = ctx.buffer(np.asarray(vertices, dtype=np.float32).tobytes())
            nbo = ctx.buffer(np.asarray(normals, dtype=np.float32).tobytes())
            ibo = ctx.buffer(np.asarray(faces, dtype=np.uint32).tobytes())
            content = [(vbo, "3f", "vertex")]
            if "normal" in prog:
                content.append((nbo, "3f", "normal"))
            vao = ctx.vertex_array(prog, content, index_buffer=ibo, index_element_size=4)
            vao.render(moderngl.TRIANGLES)
            vaos.append(vao)
            buffers += [vbo, nbo, ibo]
        out = []
        for i, (comps, dt) in enumerate(layout):
            raw = fbo.read(components=comps, attachment=i, dtype=dt)
            img = np.frombuffer(raw, dtype=np.float16 if dt == "f2" else np.float32)
            img = img.reshape(height, width, comps)[::-1].astype(np.float32)
            out.append(img if comps > 1 else img[..., 0].copy())
        err = ctx.error
        if err != "GL_NO_ERROR":
            raise AssertionError(f"G-buffer pass: GL error {err}")
    finally:
        ctx.disable(moderngl.DEPTH_TEST)
        runner._idle.use()
        for obj in vaos + buffers + [fbo, depth] + targets:
            obj.release()
    return out[0], out[1], out[2]
