#version 330 core
// Test shader: uv as colour, so orientation and texel centres can be checked.
in vec2 oUv0;
out vec4 fragColour;
void main() { fragColour = vec4(oUv0, 0.25, 1.0); }
