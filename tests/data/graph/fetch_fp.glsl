#version 330 core
// Test shader: texel (x, y) of unit 0 at fragment (x, y), no filtering.
uniform sampler2D src;
out vec4 fragColour;
void main() { fragColour = texelFetch(src, ivec2(gl_FragCoord.xy), 0); }
