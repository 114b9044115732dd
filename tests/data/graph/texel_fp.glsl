#version 330 core
// Test shader: writes a vec2 auto constant (inverse_texture_size) out.
uniform sampler2D src;
uniform vec2 texel;
out vec4 fragColour;
void main() { fragColour = vec4(texel, texture(src, vec2(0.5)).r, 1.0); }
