#version 330 core
// Bench/TexturedLitPerFragment_vp (tools/bench_plain.py --pieces): Cathedral/Stone
// as it was before it lit per vertex. BaseWhite's vertex stage plus the texture
// coordinate (Base/Lit_vp has none: nothing it draws samples a texture).

uniform mat4 worldViewProj;           // worldviewproj_matrix
uniform mat4 worldView;               // worldview_matrix
uniform mat4 invTransWorldView;       // inverse_transpose_worldview_matrix

in vec4 vertex;
in vec3 normal;
in vec2 uv0;

out vec3 oViewPos;
out vec3 oViewNormal;
out vec2 oUv;

void main()
{
    gl_Position = worldViewProj * vertex;
    oViewPos = (worldView * vertex).xyz;
    oViewNormal = mat3(invTransWorldView) * normal;
    oUv = uv0;
}
