#version 330 core
// Test shader: surface 0 = (normal, 1), surface 1 = (-view z, mask, 0, 1);
// writes COMPOSITOR_MRT_MASK so tests can see the define (-1 when absent).
#ifndef COMPOSITOR_MRT_MASK
#define MASK_VALUE -1.0
#else
#define MASK_VALUE float(COMPOSITOR_MRT_MASK)
#endif
in vec3 vPos;
in vec3 vNormal;
layout(location = 0) out vec4 out0;
layout(location = 1) out vec4 out1;
void main() {
    out0 = vec4(normalize(vNormal), 1.0);
    out1 = vec4(-vPos.z, MASK_VALUE, 0.0, 1.0);
}
