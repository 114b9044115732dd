#version 330 core
// Test shader: entries of projection_matrix and the fov and far distance.
uniform mat4 proj;
uniform float fov;
uniform float farClip;
out vec4 fragColour;
void main() { fragColour = vec4(proj[1][1], proj[3][2], fov, farClip); }
