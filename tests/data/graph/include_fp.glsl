#version 330 core
// Test shader: includes a helper file (OGRE's #include by resource name).
#include "helpers.glsl"
out vec4 fragColour;
void main() { fragColour = vec4(half_of(0.5), 0.0, 0.0, 1.0); }
