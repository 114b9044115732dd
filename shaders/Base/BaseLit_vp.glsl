#version 330 core
// Base/Lit_vp: the vertex stage of BaseWhite, the material of meshes that
// name none. Meshes are in world space; the lighting happens in view space.

uniform mat4 worldViewProj;           // worldviewproj_matrix
uniform mat4 worldView;               // worldview_matrix
uniform mat4 invTransWorldView;       // inverse_transpose_worldview_matrix

in vec4 vertex;
in vec3 normal;

out vec3 oViewPos;
out vec3 oViewNormal;

void main()
{
    gl_Position = worldViewProj * vertex;
    oViewPos = (worldView * vertex).xyz;
    oViewNormal = mat3(invTransWorldView) * normal;
}
