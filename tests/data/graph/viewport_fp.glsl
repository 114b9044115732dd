#version 330 core
// Test shader: writes the viewport_size auto constant and the texel size.
uniform vec4 vp;
uniform vec4 texSize;
out vec4 fragColour;
void main() { fragColour = vec4(vp.x, vp.y, texSize.x, texSize.y); }
