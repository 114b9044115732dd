#version 330 core
// Test shader: unit 0 + unit 1.
uniform sampler2D a;
uniform sampler2D b;
in vec2 oUv0;
out vec4 fragColour;
void main() { fragColour = texture(a, oUv0) + texture(b, oUv0); }
