#version 330 core
// Test shader: samples unit 0 at uv + shift (to see addressing and filtering).
uniform sampler2D src;
uniform vec2 shift;
in vec2 oUv0;
out vec4 fragColour;
void main() { fragColour = texture(src, oUv0 + shift); }
