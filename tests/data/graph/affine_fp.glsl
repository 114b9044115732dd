#version 330 core
// Test shader: src * scale + offset.
uniform sampler2D src;
uniform float scale;
uniform vec4 offset;
in vec2 oUv0;
out vec4 fragColour;
void main() { fragColour = texture(src, oUv0) * scale + offset; }
