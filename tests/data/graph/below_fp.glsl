#version 330 core
// Test shader: a one-sided kernel, unit 0 one texel "down" (v + 1/h).
uniform sampler2D src;
uniform vec2 texel;
in vec2 oUv0;
out vec4 fragColour;
void main() { fragColour = texture(src, oUv0 + vec2(0.0, texel.y)); }
