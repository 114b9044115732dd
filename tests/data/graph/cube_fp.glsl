#version 330 core
// Test shader: a cube map (unit 0) looked up along one direction.
uniform samplerCube cube;
uniform vec3 dir;
out vec4 fragColour;
void main() { fragColour = texture(cube, dir); }
