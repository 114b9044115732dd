#version 330 core
// Bench/LitPerFragment_vp (tools/bench_plain.py --pieces): BaseWhite as it was
// before it lit per vertex, to time the difference. The vertex stage of meshes that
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
