#version 330 core
// Test shader: a constant colour (set by param_named / set_param).
uniform vec4 colour;
out vec4 fragColour;
void main() { fragColour = colour; }
