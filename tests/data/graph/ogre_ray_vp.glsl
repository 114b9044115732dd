#version 330 core
// Test shader in the way of OGRE's quad programs (no uv0): passes the quad's
// far-corner ray (quad_normals) on.
uniform mat4 worldViewProj;
in vec4 vertex;
in vec3 normal;
out vec3 oRay;
void main() { gl_Position = worldViewProj * vertex; oRay = normal; }
