"""Definitions built in Python for the graph and executor tests.

Tests that do not need the script compiler make compositors, materials and
programs directly (the defs model is the contract); each definition gets a
distinct fake script location so error messages can be checked for it.
"""
from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np

from compositor.defs.model import (BlendDef, ClearPassDef, CompositorDef, CompositorTechniqueDef,
                                   CompositorTextureDef, CompositorTextureRef, GpuProgramDef,
                                   MaterialDef, ParamDef, PassDef, ProgramRefDef, QuadInputDef,
                                   RenderQuadPassDef, RenderScenePassDef, TargetDef,
                                   TechniqueDef, TextureRefDef, TextureUnitDef)
from compositor.errors import SourceLoc
from compositor.library import Library
from compositor.scene.camera import Camera
from compositor.scene.model import Mesh, Scene

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "graph"
LOCATIONS = [DATA, ROOT / "shaders" / "Common", ROOT / "shaders" / "Base"]

_lines = itertools.count(1)


def loc(file: str = "test.compositor") -> SourceLoc:
    return SourceLoc(file, next(_lines), 5, "    line text")


def tex(name: str, *formats: str, w: int = 0, h: int = 0, scale: float = 1.0,
        scope: str = "local", depth: str | None = None, depth_pool: int = 1
        ) -> CompositorTextureDef:
    return CompositorTextureDef(name, w, h, scale, scale, tuple(formats or ("PF_FLOAT32_RGBA",)),
                                depth, scope, depth_pool=depth_pool, loc=loc())


def quad(material: str, *inputs: tuple, quad_normals: str = "") -> RenderQuadPassDef:
    return RenderQuadPassDef(material=material,
                             inputs=[QuadInputDef(i[0], i[1], i[2] if len(i) > 2 else 0, loc())
                                     for i in inputs],
                             quad_normals=quad_normals, loc=loc())


def clear(colour=(0.0, 0.0, 0.0, 0.0), buffers=("colour", "depth"), depth=1.0) -> ClearPassDef:
    return ClearPassDef(buffers=frozenset(buffers), colour=tuple(colour), depth=depth, loc=loc())


def scene_pass(scheme: str = "") -> RenderScenePassDef:
    return RenderScenePassDef(material_scheme=scheme, loc=loc())


def target(output: str | None, *passes, input: str = "none", scheme: str = "",
           only_initial: bool = False) -> TargetDef:
    return TargetDef(output, input=input, passes=list(passes), material_scheme=scheme,
                     only_initial=only_initial, loc=loc())


def output(*passes, input: str = "none", scheme: str = "") -> TargetDef:
    return target(None, *passes, input=input, scheme=scheme)


def ref(local: str, compositor: str, texture: str) -> TextureRefDef:
    return TextureRefDef(local, compositor, texture, loc=loc())


def compositor(name: str, *targets: TargetDef, textures=(), refs=()) -> CompositorDef:
    tech = CompositorTechniqueDef(textures=list(textures), texture_refs=list(refs),
                                  targets=list(targets), loc=loc())
    return CompositorDef(name, [tech], loc=loc())


def auto(name: str, auto_name: str, *extra: float) -> ParamDef:
    return ParamDef("named_auto", name, auto=auto_name, extra=tuple(extra), loc=loc("t.program"))


def named(name: str, type_: str, *values: float) -> ParamDef:
    return ParamDef("named", name, type=type_, values=tuple(values), loc=loc("t.material"))


def program(name: str, stage: str, source: str, *params: ParamDef,
            languages=("glsl",)) -> GpuProgramDef:
    return GpuProgramDef(name, stage, tuple(languages), source=source,
                         default_params=list(params), origin="t.program", loc=loc("t.program"))


def unit(texture: str | None = None, *, compositor_ref: tuple | None = None,
         filtering=("point", "point", "none"), address=("clamp", "clamp", "clamp")
         ) -> TextureUnitDef:
    ref_ = None
    content = "named"
    if compositor_ref is not None:
        content = "compositor"
        ref_ = CompositorTextureRef(compositor_ref[0], compositor_ref[1],
                                    compositor_ref[2] if len(compositor_ref) > 2 else 0, loc())
    return TextureUnitDef(texture=texture, content_type=content, compositor_ref=ref_,
                          filtering=tuple(filtering), address_mode=tuple(address),
                          loc=loc("t.material"))


def material(name: str, fp: str, *units: TextureUnitDef, vp: str = "Ogre/Compositor/StdQuad_vp",
             params=(), vparams=(), blend: BlendDef | None = None, depth_check: bool = False,
             depth_write: bool = False, scheme: str = "Default", cull: str = "clockwise",
             extra_techniques=()) -> MaterialDef:
    p = PassDef(depth_check=depth_check, depth_write=depth_write, cull_hardware=cull,
                programs={"vertex": ProgramRefDef("vertex", vp, list(vparams), loc("t.material")),
                          "fragment": ProgramRefDef("fragment", fp, list(params),
                                                    loc("t.material"))},
                texture_units=list(units), scene_blend=blend or BlendDef(), loc=loc("t.material"))
    techs = [TechniqueDef(scheme=scheme, passes=[p], loc=loc("t.material"))]
    techs.extend(extra_techniques)
    return MaterialDef(name, techs, loc=loc("t.material"), origin="t.material")


def base_programs() -> list[GpuProgramDef]:
    """The quad vertex program and the test fragment programs."""
    return [
        program("Ogre/Compositor/StdQuad_vp", "vertex", "StdQuad_vp.glsl",
                auto("worldViewProj", "worldviewproj_matrix")),
        program("Compositor/StdQuadRay_vp", "vertex", "StdQuadRay_vp.glsl",
                auto("worldViewProj", "worldviewproj_matrix")),
        program("T/Copy_fp", "fragment", "copy_fp.glsl", named("src", "int", 0)),
        program("T/Fill_fp", "fragment", "fill_fp.glsl"),
        program("T/Gradient_fp", "fragment", "gradient_fp.glsl"),
        program("T/Affine_fp", "fragment", "affine_fp.glsl", named("src", "int", 0),
                named("scale", "float", 1.0), named("offset", "float4", 0, 0, 0, 0)),
        program("T/BlurX_fp", "fragment", "blur_x_fp.glsl", named("src", "int", 0)),
        program("T/Add_fp", "fragment", "add_fp.glsl", named("a", "int", 0), named("b", "int", 1)),
        program("T/Mrt_fp", "fragment", "mrt_fp.glsl"),
        program("T/Viewport_fp", "fragment", "viewport_fp.glsl", auto("vp", "viewport_size"),
                auto("texSize", "texture_size", 0)),
        program("T/GBuf_vp", "vertex", "gbuf_vp.glsl", auto("wvp", "worldviewproj_matrix"),
                auto("wv", "worldview_matrix")),
        program("T/GBuf_fp", "fragment", "gbuf_fp.glsl"),
        program("T/Ray_fp", "fragment", "ray_fp.glsl"),
        program("T/Shift_fp", "fragment", "shift_fp.glsl", named("src", "int", 0),
                named("shift", "float2", 0.0, 0.0)),
        program("T/Fetch_fp", "fragment", "fetch_fp.glsl", named("src", "int", 0)),
        program("T/Matrix_fp", "fragment", "matrix_fp.glsl", auto("proj", "projection_matrix"),
                auto("fov", "fov"), auto("farClip", "far_clip_distance")),
        program("Base/Lit_vp", "vertex", "BaseLit_vp.glsl",
                auto("worldViewProj", "worldviewproj_matrix"),
                auto("worldView", "worldview_matrix"),
                auto("invTransWorldView", "inverse_transpose_worldview_matrix"),
                auto("ambientLight", "ambient_light_colour"),
                auto("lightDiffuse", "light_diffuse_colour", 0),
                auto("lightPosition", "light_position_view_space", 0),
                auto("surfaceAmbient", "surface_ambient_colour"),
                auto("surfaceDiffuse", "surface_diffuse_colour")),
        program("Base/Lit_fp", "fragment", "BaseLit_fp.glsl"),
    ]


def base_materials() -> list[MaterialDef]:
    return [
        material("T/Copy", "T/Copy_fp", unit()),
        material("T/Gradient", "T/Gradient_fp"),
        material("T/Fill", "T/Fill_fp", params=[named("colour", "float4", 0.25, 0.5, 0.75, 1.0)]),
        material("T/Affine", "T/Affine_fp", unit()),
        material("T/BlurX", "T/BlurX_fp", unit()),
        material("T/Add", "T/Add_fp", unit(), unit()),
        material("T/Mrt", "T/Mrt_fp"),
        material("T/Viewport", "T/Viewport_fp", unit()),
        material("T/Ray", "T/Ray_fp", vp="Compositor/StdQuadRay_vp"),
        material("T/Matrix", "T/Matrix_fp"),
        material("BaseWhite", "Base/Lit_fp", vp="Base/Lit_vp", cull="clockwise",
                 depth_check=True, depth_write=True),   # as materials/Builtin
        material("T/GBuffer", "T/GBuf_fp", vp="T/GBuf_vp", depth_check=True, depth_write=True,
                 cull="none", scheme="GBuffer"),
    ]


def library(*defs) -> Library:
    """A library of the base programs and materials plus ``defs``."""
    lib = Library("General")
    for d in list(base_programs()) + list(base_materials()) + list(defs):
        if isinstance(d, GpuProgramDef):
            lib.programs[d.name] = d
        elif isinstance(d, MaterialDef):
            lib.materials[d.name] = d
        elif isinstance(d, CompositorDef):
            lib.compositors[d.name] = d
        else:
            raise TypeError(d)
    return lib


def quad_mesh(z: float = 0.0, size: float = 1.0, material: str = "BaseWhite",
              name: str = "quad") -> Mesh:
    """A square in the plane z (facing +z), CCW."""
    s = size
    v = np.array([[-s, -s, z], [s, -s, z], [s, s, z], [-s, s, z]], np.float32)
    n = np.tile(np.array([0, 0, 1], np.float32), (4, 1))
    f = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)
    return Mesh(name, v, n, f, material=material)


def simple_scene(material: str = "BaseWhite") -> Scene:
    """A square at z = 0 seen from z = 5 filling the middle of the view."""
    cam = Camera(position=(0.0, 0.0, 5.0), target=(0.0, 0.0, 0.0), fovy=45.0, near=0.5, far=50.0)
    return Scene("square", [quad_mesh(material=material)], camera=cam,
                 background=(0.1, 0.2, 0.3, 1.0))
