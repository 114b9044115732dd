#version 330 core
// Cathedral/TexturedLit_vp: BaseWhite's per-vertex lighting (Base/Lit_vp,
// whose comments say why per vertex and how normals are guarded) plus the
// texture coordinate: the lit scene SSAO/Post/Modulate darkens samples a
// texture as a user's scene does, and the fragment stage modulates it by the
// light, as OGRE's fixed-function texture unit (colour_op modulate) does.

#include "VertexLambert.glsl"

uniform mat4 worldViewProj;           // worldviewproj_matrix
uniform mat4 worldView;               // worldview_matrix
uniform mat4 invTransWorldView;       // inverse_transpose_worldview_matrix
uniform vec4 ambientLight;            // ambient_light_colour
uniform vec4 lightDiffuse;            // light_diffuse_colour 0
uniform vec4 lightPosition;           // light_position_view_space 0

in vec4 vertex;
in vec3 normal;
in vec2 uv0;

out vec3 oLight;
out vec2 oUv;

void main()
{
    gl_Position = worldViewProj * vertex;
    oLight = ambientLight.rgb + lightDiffuse.rgb * vertexLambert(vertex, normal, worldView,
                                                                 invTransWorldView, lightPosition);
    oUv = uv0;
}
