#version 330 core
// Test shader: copies unit 0.
uniform sampler2D src;
in vec2 oUv0;
out vec4 fragColour;
void main() { fragColour = texture(src, oUv0); }
