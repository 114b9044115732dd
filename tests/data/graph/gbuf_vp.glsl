#version 330 core
// Test shader: a G-buffer vertex stage (view-space position and normal).
uniform mat4 wvp;
uniform mat4 wv;
in vec4 vertex;
in vec3 normal;
out vec3 vPos;
out vec3 vNormal;
void main() {
    gl_Position = wvp * vertex;
    vPos = (wv * vertex).xyz;
    vNormal = mat3(wv) * normal;
}
