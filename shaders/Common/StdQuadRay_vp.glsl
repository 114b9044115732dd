#version 330 core
// GL's convention (v = 0 at the bottom row of render targets; see
// compositor.gl.convention.uses_ogre_convention): this project's own quads.
#pragma compositor_convention(gl)
// Compositor/StdQuadRay_vp: StdQuad_vp plus the far-corner ray.
//
// With `quad_normals camera_far_corners_view_space` in the render_quad pass,
// the `normal` attribute is the far-plane point under each vertex in view
// space (with ..._world_space: that point minus the camera position, in world
// space). It interpolates linearly, so oRay is the far-plane point under the
// fragment: a view-space position is oRay * (linear depth / far).

uniform mat4 worldViewProj;

in vec4 vertex;
in vec2 uv0;
in vec3 normal;

out vec2 oUv0;
out vec3 oRay;

void main()
{
    gl_Position = worldViewProj * vertex;
    oUv0 = uv0;
    oRay = normal;
}
