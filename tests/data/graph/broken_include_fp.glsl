#version 330 core
#include "broken_helpers.glsl"
out vec4 fragColour;
void main() { fragColour = vec4(1.0); }
