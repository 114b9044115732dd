#version 330 core
// Test shader: GAIN comes from the program's preprocessor_defines.
out vec4 fragColour;
void main() { fragColour = vec4(float(GAIN)); }
