#version 330 core
// Test shader with an error on line 6.
in vec2 oUv0;
out vec4 fragColour;
void main() {
    fragColour = vec4(oUv0, undefined_name, 1.0);
}
