"""Compositor translation: textures, texture_ref, targets, passes, checks."""
from __future__ import annotations

COMP = """
compositor C
{
    technique
    {
        scheme Hi
        compositor_logic Logic
        texture full target_width target_height PF_FLOAT16_RGBA PF_FLOAT16_RGBA PF_DEPTH24_STENCIL8 chain_scope
        texture half target_width_scaled 0.5 target_height_scaled 0.25 PF_BYTE_RGBA pooled no_fsaa gamma
        texture_ref occ Other occlusion
        texture fixed 64 32 PF_R8 depth_pool 3 global_scope

        target full
        {
            input previous
            only_initial on
            visibility_mask 0x0000000F
            lod_bias 2.5
            material_scheme GBuffer
            shadows off
            pass clear
            {
                buffers colour stencil
                colour_value 0.5 0.5 0.5
                depth_value 0.25
                stencil_value 7
            }
            pass render_scene
            {
                first_render_queue 10
                last_render_queue 80
                material_scheme S
            }
        }
        target half
        {
            pass render_quad
            {
                material Quad
                input 0 full 1
                input 1 occ
                identifier 42
                quad_normals camera_far_corners_view_space
            }
            pass compute
            {
                material Cs
                thread_groups 8 8 1
            }
            pass stencil
            {
                check on
                comp_func equal
                ref_value 1
                mask 255
                fail_op keep
                depth_fail_op increment_wrap
                pass_op replace
                two_sided on
            }
        }
        target_output
        {
            pass render_quad { material Final }
        }
    }
}
compositor Other { technique {
    texture occlusion target_width target_height PF_R8 chain_scope
    target occlusion { }
} }
"""


def test_everything_a_compositor_says(compile_script, messages):
    lib = compile_script(COMP + "material Quad {}\nmaterial Cs {}\nmaterial Final {}\n",
                         "c.compositor")
    assert lib.diagnostics == []
    tech = lib.compositors["C"].techniques[0]
    assert (tech.scheme, tech.compositor_logic) == ("Hi", "Logic")
    full, half, fixed = tech.textures
    assert (full.width, full.height, full.width_factor, full.scope) == (0, 0, 1.0, "chain")
    assert full.formats == ("PF_FLOAT16_RGBA", "PF_FLOAT16_RGBA") and full.is_mrt
    assert full.depth_format == "PF_DEPTH24_STENCIL8"
    assert (half.width_factor, half.height_factor, half.pooled, half.fsaa, half.hw_gamma) == \
        (0.5, 0.25, True, False, True)
    assert (fixed.width, fixed.height, fixed.depth_pool, fixed.scope) == (64, 32, 3, "global")
    (ref,) = tech.texture_refs
    assert (ref.name, ref.compositor, ref.texture) == ("occ", "Other", "occlusion")
    assert [full.order, half.order, ref.order, fixed.order] == [0, 1, 2, 3]
    t_full, t_half, t_out = tech.targets
    assert t_out.is_output and tech.output_target is t_out
    assert (t_full.input, t_full.only_initial, t_full.visibility_mask, t_full.lod_bias,
            t_full.material_scheme, t_full.shadows) == ("previous", True, 15, 2.5, "GBuffer", False)
    clear, scene = t_full.passes
    assert clear.buffers == {"colour", "stencil"} and clear.colour == (0.5, 0.5, 0.5, 1.0)
    assert (clear.depth, clear.stencil) == (0.25, 7)
    assert (scene.first_render_queue, scene.last_render_queue, scene.material_scheme) == \
        (10, 80, "S")
    quad, comp, stencil = t_half.passes
    assert (quad.material, quad.identifier, quad.quad_normals) == \
        ("Quad", 42, "camera_far_corners_view_space")
    assert [(i.index, i.name, i.mrt) for i in quad.inputs] == [(0, "full", 1), (1, "occ", 0)]
    assert (comp.material, comp.thread_groups) == ("Cs", (8, 8, 1))
    assert (stencil.check, stencil.comp_func, stencil.ref_value, stencil.mask,
            stencil.depth_fail_op, stencil.pass_op, stencil.two_sided) == \
        (True, "equal", 1, 255, "increment_wrap", "replace", True)


def test_defaults_are_ogres(compile_script):
    lib = compile_script("compositor C { technique {\n"
                         "texture t target_width target_height PF_R8\n"
                         "target t { pass clear {}\n pass render_scene {} }\n} }", "c.compositor")
    tgt = lib.compositors["C"].techniques[0].targets[0]
    assert (tgt.input, tgt.only_initial, tgt.visibility_mask, tgt.lod_bias, tgt.shadows,
            tgt.material_scheme) == ("none", False, 0xFFFFFFFF, 1.0, True, "")
    clear, scene = tgt.passes
    assert clear.buffers == {"colour", "depth"} and clear.colour == (0, 0, 0, 0)
    assert (clear.depth, clear.stencil, clear.automatic_colour) == (1.0, 0, False)
    assert (scene.first_render_queue, scene.last_render_queue) == (0, 95)


def test_compositor_errors(compile_script, messages):
    lib = compile_script("""compositor C
{
    technique
    {
        texture a target_width PF_R8
        texture b target_width target_height PF_NOPE
        texture c target_width_scaled 0 target_height PF_R8
        texture d target_width target_height PF_DXT1
        texture e target_width target_height PF_R8
        texture e target_width target_height PF_R8
        target nothere { }
        target e
        {
            input sideways
            pass render_quad
            {
                material M
                input 0 missing
                input 1 e 2
                buffers colour
            }
            pass blit { }
            pass { }
        }
    }
}
""", "c.compositor")
    assert messages(lib) == [
        "texture 'a' needs a height: 'texture a target_width target_height PF_A8R8G8B8'",
        "'texture' does not take 'PF_NOPE'; expected a size, a pixel format (PF_...) or an "
        "option (pooled, gamma, no_fsaa, depth_pool N, local_scope|chain_scope|global_scope)",
        "'target_width_scaled' factor must be greater than 0, got 0",
        "'PF_DXT1' is a compressed format; a render target needs an uncompressed one",
        "texture 'e' is already declared in this technique at c.compositor:9:17",
        "target 'nothere' does not name a texture of this technique",
        "'input' expects none|previous, got 'sideways'",
        "input 'missing' does not name a texture of this technique",
        "texture 'e' has 1 surface(s); MRT index 2 does not exist",
        "unknown pass type 'blit'; expected clear|render_scene|render_quad|stencil|compute",
        "pass needs a type: clear, render_scene, render_quad, stencil, compute",
    ]
    assert messages(lib, "warning") == [
        "material 'M' (render_quad pass of compositor 'C') is not defined in resource group "
        "'General'",
        "'buffers' has no effect on a render_quad pass (it is for clear passes); ignored"]


def test_unknown_object_in_a_target_or_technique_is_an_error(compile_script, messages):
    # A one-line block reads `input none pass render_quad {...}` as an object
    # 'input': OGRE's compiler rejects it ("not recognized"), and kept as a
    # warning it would cost the target its passes and render black.
    lib = compile_script("""compositor C
{
    technique
    {
        target_output { input none pass render_quad { material M } }
        shadow_thing { }
    }
}
""", "c.compositor")
    assert messages(lib) == [
        "unknown object 'input' in target of compositor 'C': expected a property or 'pass' "
        "(each property on a line of its own)",
        "unknown object 'shadow_thing' in technique of compositor 'C': expected a property or "
        "'target', 'target_output' (each property on a line of its own)"]
    assert (lib.errors[0].line, lib.errors[0].column) == (5, 25)
    assert messages(lib, "warning") == []


def test_a_technique_without_output_has_none(compile_script):
    lib = compile_script("compositor C { technique {\n texture t target_width target_height "
                         "PF_R8\n target t { }\n} }", "c.compositor")
    assert lib.compositors["C"].techniques[0].output_target is None
