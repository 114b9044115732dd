#version 330 core
// Test shader: slice w of a 3D texture (unit 0) at uv, to see 3D textures.
uniform sampler3D vol;
uniform float w;
in vec2 oUv0;
out vec4 fragColour;
void main() { fragColour = texture(vol, vec3(oUv0, w)); }
