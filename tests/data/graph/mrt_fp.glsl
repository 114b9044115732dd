#version 330 core
// Test shader: two surfaces with different content.
in vec2 oUv0;
layout(location = 0) out vec4 out0;
layout(location = 1) out vec4 out1;
void main() {
    out0 = vec4(oUv0, 0.0, 1.0);
    out1 = vec4(1.0 - oUv0.x, 0.5, 1.0 - oUv0.y, 1.0);
}
