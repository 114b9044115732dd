#version 330 core
// Base/Unlit_vp: position only.

uniform mat4 worldViewProj;           // worldviewproj_matrix

in vec4 vertex;

void main()
{
    gl_Position = worldViewProj * vertex;
}
