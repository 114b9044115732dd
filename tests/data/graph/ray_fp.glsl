#version 330 core
// Test shader: writes the far-corner ray of quad_normals.
in vec3 oRay;
out vec4 fragColour;
void main() { fragColour = vec4(oRay, 1.0); }
